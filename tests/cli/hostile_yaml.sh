#!/usr/bin/env bash
# Hostile YAML through the command line (docs/scenario.md, "Limits, anchors
# and aliases"): each input that crashed, hung or ran out of memory must now
# end quickly with exit 2 and one located line; an override through an alias
# changes that key alone, for `run` and for a campaign dispersion.
#   hostile_yaml.sh EXPECT RVDSIM NOMINAL
# Each try is bounded by `timeout`, and must end within LIMIT_S seconds
# (generous for a loaded machine: the measured time is printed, typically
# a few milliseconds).
set -eu
expect=$1 rvdsim=$2 nominal=$3
LIMIT_S=${LIMIT_S:-3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"

# try NAME CODE REGEX -- COMMAND...: expect.sh, timed.
try() {
  local name=$1
  shift
  local start end ms
  start=$(date +%s%N)
  if ! "$expect" "$@" >"$dir/try.out"; then
    echo "FAIL $name: $(cat "$dir/try.out")"
    exit 1
  fi
  end=$(date +%s%N)
  ms=$(((end - start) / 1000000))
  echo "ok $name (${ms} ms): $(cut -c1-160 "$dir/try.out")"
  if [ "$ms" -gt $((LIMIT_S * 1000)) ]; then
    echo "FAIL $name took ${ms} ms (limit ${LIMIT_S} s)"
    exit 1
  fi
}

run=("$rvdsim" run --no-plot -o "$dir/out")

# A recursive alias: segfaulted (the duplicate check recursed for ever).
printf 'a: &x [*x]\n' >rec.yaml
try recursive_alias 2 "rec.yaml:1:8: \*x is an alias inside the node it names \(a recursive alias\)" -- \
  "${run[@]:0:2}" rec.yaml "${run[@]:2}"
try recursive_alias_set 2 "^rvdsim: --set chaser.mass_kg=&x \[\*x\]: \*x is an alias inside" -- \
  "${run[@]:0:2}" "$nominal" "${run[@]:2}" --set 'chaser.mass_kg=&x [*x]'
# ... in a campaign file, and in the scenario a campaign names.
printf 'campaign:\n  scenario: %s\n  seed: 1\n  runs: 2\ndispersions: &d\n  orbital: [*d]\n' \
  "$nominal" >rec_campaign.yaml
try recursive_alias_campaign 2 "rec_campaign.yaml:6:13: \*d is an alias inside" -- \
  "$rvdsim" mc rec_campaign.yaml -o "$dir/mc" --quiet --no-plot
printf 'campaign:\n  scenario: rec.yaml\n  seed: 1\n  runs: 2\ndispersions: {}\n' >rec_scenario_campaign.yaml
try recursive_alias_campaign_scenario 2 "rec.yaml:1:8: \*x is an alias inside" -- \
  "$rvdsim" mc rec_scenario_campaign.yaml -o "$dir/mc" --quiet --no-plot

# A lone ',' (alone or before a valid scenario): yaml-cpp's LoadAll never
# returned, memory growing at about 120 MB/s.
printf ',' >comma.yaml
try lone_comma 2 "comma.yaml:1:1: YAML syntax error: unexpected ','" -- \
  "${run[@]:0:2}" comma.yaml "${run[@]:2}"
{ printf ',\n'; cat "$nominal"; } >comma_first.yaml
try comma_before_scenario 2 "comma_first.yaml:1:1: YAML syntax error: unexpected ','" -- \
  "${run[@]:0:2}" comma_first.yaml "${run[@]:2}"
{ cat "$nominal"; printf -- '---\nsim: {}\n'; } >two_documents.yaml
try second_document 2 "two_documents.yaml:[0-9]+:1: only one YAML document is allowed$" -- \
  "${run[@]:0:2}" two_documents.yaml "${run[@]:2}"

# Billion laughs: 9^9 values from 342 bytes, over 100 s before.
{
  printf 'a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n'
  prev=a
  for level in b c d e f g h i; do
    printf '%s: &%s [*%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s]\n' \
      $level $level $prev $prev $prev $prev $prev $prev $prev $prev $prev
    prev=$level
  done
} >laughs.yaml
try billion_laughs 2 "laughs.yaml:5:[0-9]+: the document holds more than 50000 values once its aliases are expanded" -- \
  "${run[@]:0:2}" laughs.yaml "${run[@]:2}"

# 50 MB (87 s and 5 GB before), and a file without end.
{
  cat "$nominal"
  head -c 50000000 /dev/zero | tr '\0' '#'
  echo
} >big.yaml
try fifty_megabytes 2 "big.yaml: is larger than 524288 bytes \(512 KiB\)" -- \
  "${run[@]:0:2}" big.yaml "${run[@]:2}"
try dev_zero 2 "/dev/zero: is larger than 524288 bytes \(512 KiB\)" -- \
  "${run[@]:0:2}" /dev/zero "${run[@]:2}"

# 100 000 nested lists (yaml-cpp's own guard: "bad file" after a second).
{
  printf 'a: '
  head -c 100000 /dev/zero | tr '\0' '['
  head -c 100000 /dev/zero | tr '\0' ']'
  echo
} >deep.yaml
try deep_nesting 2 "deep.yaml:1:35: the document nests mappings and lists more than 32 levels deep" -- \
  "${run[@]:0:2}" deep.yaml "${run[@]:2}"

# A 60 000-level --set key path: 95 s, 14 GB and a 120 KB message before.
long=$(printf 'a.%.0s' $(seq 1 59999))a
try long_key_path 2 "^rvdsim: --set a\.a\.a.{0,200}: the key path is 119999 characters long; at most 256$" -- \
  "${run[@]:0:2}" "$nominal" "${run[@]:2}" --set "$long=1"

# A merge key, refused by name.
sed 's/^chaser:$/chaser:\n  <<: {mass_kg: 1}/' "$nominal" >merge.yaml
line=$(grep -n '<<:' merge.yaml | cut -d: -f1)
try merge_key 2 "merge.yaml:$line:3: chaser.<< is a merge key, which rvdsim does not support" -- \
  "${run[@]:0:2}" merge.yaml "${run[@]:2}"

# An override of a key reached through an alias changes that key alone
# (before, --set target.drag_coefficient also changed the chaser's).
# The chaser's drag_coefficient (the first) becomes the anchor, the target's an alias.
awk '/^  drag_coefficient: 2.2/ && n++ == 0 { sub(/2.2/, "\\&cd 2.2") }
     /^  drag_coefficient: 2.2/ && n == 2 { sub(/2.2/, "*cd") } { print }' "$nominal" >aliased.yaml
test "$(grep -c '&cd' aliased.yaml)" = 1 && test "$(grep -c '[*]cd' aliased.yaml)" = 1
timeout 60 "$rvdsim" run aliased.yaml --no-plot -o "$dir/aliased" --set sim.duration_s=1 \
  --set target.drag_coefficient=3.5 >/dev/null
/usr/bin/python3 - "$dir/aliased/scenario.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
chaser = re.search(r"^chaser:\n(?:  .*\n)*?  drag_coefficient: (\S+)", text, re.M).group(1)
target = re.search(r"^target:\n(?:  .*\n)*?  drag_coefficient: (\S+)", text, re.M).group(1)
assert (chaser, target) == ("2.2", "3.5"), (chaser, target)
PY
echo "ok alias_override: chaser.drag_coefficient 2.2, target.drag_coefficient 3.5"
# The same through a campaign dispersion (an override per run).
cat >aliased_campaign.yaml <<EOF
campaign:
  scenario: aliased.yaml
  seed: 1
  runs: 1
  set: ["sim.duration_s=1"]
dispersions:
  configuration:
    - path: target.drag_coefficient
      distribution: uniform
      min: 3.0
      max: 4.0
      apply: set
EOF
timeout 120 "$rvdsim" mc aliased_campaign.yaml -o "$dir/aliased_mc" --quiet --no-plot >/dev/null
/usr/bin/python3 - "$dir/aliased_mc/runs/000000/scenario.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
chaser = re.search(r"^chaser:\n(?:  .*\n)*?  drag_coefficient: (\S+)", text, re.M).group(1)
target = re.search(r"^target:\n(?:  .*\n)*?  drag_coefficient: (\S+)", text, re.M).group(1)
assert chaser == "2.2" and 3.0 <= float(target) <= 4.0, (chaser, target)
PY
echo "ok alias_dispersion: chaser.drag_coefficient stays 2.2"
echo "ok: hostile YAML"
