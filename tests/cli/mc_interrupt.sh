#!/usr/bin/env bash
# SIGINT in the middle of a campaign: exit 130, no new run dispatched, the
# runs in flight not stored; the same command then flies only the missing
# runs, and the result is the uninterrupted campaign's, byte for byte.
#   mc_interrupt.sh RVDSIM CAMPAIGN
set -eu
rvdsim=$1 campaign=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
args=(--runs 6 --jobs 2 --quiet --no-plot --set sim.duration_s=1500)

"$rvdsim" mc "$campaign" -o "$dir/cut" "${args[@]}" >/dev/null 2>"$dir/cut.err" &
pid=$!
for _ in $(seq 400); do
  ls "$dir/cut/runs" 2>/dev/null | grep -q '^000' && break
  sleep 0.02
done
kill -INT "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 130 ] || fail "exit $rc: $(cat "$dir/cut.err")"
grep -Eq '^rvdsim: interrupted by SIGINT after [0-9]+ runs of this session' "$dir/cut.err" ||
  fail "stderr: $(cat "$dir/cut.err")"
[ ! -e "$dir/cut/campaign.json" ] || fail "an aggregate of an interrupted campaign"
stored=$(ls "$dir/cut/runs" | grep -c '^000' || true)
[ "$stored" -lt 6 ] || fail "all 6 runs stored: the signal came too late to test anything"
for r in "$dir/cut/runs"/000*; do
  grep -q '"end_reason": "interrupted"' "$r/summary.json" && fail "$r: an interrupted run stored"
done

"$rvdsim" mc "$campaign" -o "$dir/cut" "${args[@]}" >"$dir/resume.out"
grep -q "$((6 - stored)) runs flown, $stored already finished" "$dir/resume.out" ||
  fail "resume: $(cat "$dir/resume.out")"
"$rvdsim" mc "$campaign" -o "$dir/whole" "${args[@]}" >/dev/null
for r in "$dir/whole/runs"/000*; do
  n=$(basename "$r")
  for f in dispersions.json scenario.yaml trajectory.csv; do
    cmp "$r/$f" "$dir/cut/runs/$n/$f" || fail "run $n: $f differs"
  done
  diff <(grep -v wall_time_s "$r/summary.json") <(grep -v wall_time_s "$dir/cut/runs/$n/summary.json") ||
    fail "run $n: summary.json differs"
done
diff <(grep -v wall_time "$dir/whole/campaign.json") <(grep -v wall_time "$dir/cut/campaign.json") ||
  fail "campaign.json differs"
echo "ok: an interrupted campaign resumes to the uninterrupted one ($stored of 6 stored at the signal)"
