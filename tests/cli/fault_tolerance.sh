#!/usr/bin/env bash
# Fault tolerance: every hostile or unlucky input of issue 14 (a full disk,
# Ctrl-C, SIGTERM and SIGKILL at seeded random points of a run, a campaign
# and a served link, a reused -o folder, a path that is a shell command,
# YAML that crashes or hangs, numbers that pass validation and fail later,
# errors that do not say where, a flight software sending NaN) is tried
# against the programs, and fault_check.py checks each try: no crash, the
# documented exit code, whole CSV lines that parse, events.log no later than
# summary.json, a summary.json that parses with a documented end_reason, and
# no summary.json after SIGKILL. Every try's verdict is printed as a table
# (input | expected | got | verdict); the script fails when any try fails.
#
#   fault_tolerance.sh RVDSIM RVDGNC SOURCE_DIR [SEED]
#
# SEED (default 14, or $FAULT_SEED) fixes the kill times; it is printed
# first, so a failing try reproduces with the same seed. $FAULT_KEEP=1 keeps
# the work folder (printed) for a look at the run folders.
set -u
# Job control: a program started in the background gets SIGINT as from a
# Ctrl-C. Without it, bash starts background programs with SIGINT ignored.
set -m
# Absolute paths: the tries run in a scratch folder.
rvdsim=$(realpath "$1") rvdgnc=$(realpath "$2") src=$(realpath "$3")
seed=${4:-${FAULT_SEED:-14}}
here=$src/tests/cli
nominal=$src/config/nominal.yaml
campaign=$src/config/montecarlo.yaml
work=$(mktemp -d)
if [ "${FAULT_KEEP:-0}" = 1 ]; then
  echo "fault_tolerance: work folder $work (kept)"
else
  # Only this shell cleans up: a subshell signalled right after its fork can
  # still run the inherited trap, and must not remove the folder mid-run.
  main_shell=$BASHPID
  trap '[ "$BASHPID" = "$main_shell" ] && rm -rf "$work"' EXIT
fi
mkdir -p "$work/cwd"
results=$work/results.jsonl
check=(/usr/bin/python3 "$here/fault_check.py" try "$results" --base "$work")
started=$(date +%s)
echo "fault_tolerance: seed $seed (reproduce: $0 RVDSIM RVDGNC SOURCE_DIR $seed)"
RANDOM=$seed

# A kill time in [lo_ms, hi_ms), from the seeded stream, as seconds.
delay() {
  local lo=$1 hi=$2 ms
  ms=$((lo + RANDOM % (hi - lo)))
  printf '%d.%03d' $((ms / 1000)) $((ms % 1000))
}

# An expected exit code for a signal's name.
signal_code() {
  case $1 in INT) echo 130 ;; TERM) echo 143 ;; HUP) echo 129 ;; KILL) echo 137 ;; esac
}

# plain NAME INPUT EXPECT BOUND_S [CHECK_OPTION]... -- COMMAND...
# Runs COMMAND in the scratch folder $work/cwd, bounded by BOUND_S seconds
# (a time-out is a hang), and checks it.
plain() {
  local name=$1 input=$2 expect=$3 bound=$4
  shift 4
  local opts=()
  while [ "$1" != "--" ]; do opts+=("$1"); shift; done
  shift
  local code=0 t0=$EPOCHREALTIME
  # (bash's own "Segmentation fault" notice is dropped: the table says it)
  { (cd "$work/cwd" && exec timeout -k 2 "$bound" "$@") >"$work/$name.out" 2>"$work/$name.err" \
    </dev/null; } 2>/dev/null || code=$?
  "${check[@]}" --name "$name" --input "$input" --expect "$expect" --code "$code" \
    --stderr "$work/$name.err" --seconds "$(elapsed "$t0")" "${opts[@]}"
}

elapsed() {  # elapsed T0: seconds since T0 ($EPOCHREALTIME), to 0.1 s
  local now=${EPOCHREALTIME/[.,]/} t0=${1/[.,]/}
  local us=$((now - t0))
  printf '%d.%d' $((us / 1000000)) $((us / 100000 % 10))
}

# Bounds for the YAML tries, whose failures were hangs growing 120 MB/s.
limited=(prlimit --as=3000000000 --)

# Starts COMMAND in the background with its output in $work/NAME.{out,err};
# sets pid. A watchdog SIGKILLs it after 30 s (the try then fails on its
# exit code: it did not stop on the signal).
start() {
  local name=$1
  shift
  "$@" >"$work/$name.out" 2>"$work/$name.err" </dev/null &
  pid=$!
}
watch() {  # watch PID: sets watchdog
  (trap - EXIT && sleep 30 && kill -KILL "$1" 2>/dev/null) >/dev/null 2>&1 &
  watchdog=$!
}
# The watchdog and its sleep: its own process group (job control).
unwatch() { kill -- -"$watchdog" 2>/dev/null; wait "$watchdog" 2>/dev/null; }
# Waits for a background program; sets code. (Redirected: bash's job
# notices, "Interrupt" or "Killed", would clutter the table's output.)
reap() {
  code=0
  wait "$1" 2>/dev/null || code=$?
}

# Sends SIG to pid after a seeded delay; sets finished_first when the
# program had ended already (then exit 0 is right) and code.
signal_after() {
  local sig=$1 at=$2 t0=$EPOCHREALTIME
  sleep "$at"
  finished_first=()
  if kill -0 "$pid" 2>/dev/null; then
    kill -s "$sig" "$pid"
  else
    finished_first=(--finished-first)
  fi
  watch "$pid"
  reap "$pid"
  unwatch
  seconds=$(elapsed "$t0")
}

# Reads the port rvdsim serve prints; needs serve's pid in pid.
read_port() {
  port=
  for _ in $(seq 400); do
    port=$(sed -n 's/^rvdsim serve: listening on 127\.0\.0\.1:\([0-9][0-9]*\)$/\1/p' "$1")
    [ -n "$port" ] && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

short=(--no-plot --set sim.duration_s=50)

# --- good input, the control --------------------------------------------------
plain control "good input: nominal, 50 s" 0 60 --folder "$work/control" -- \
  "$rvdsim" run "$nominal" -o "$work/control" "${short[@]}"

# --- 1. full disk (a file-size limit, SIGXFSZ ignored) ----------------------------
# fsize KIB COMMAND...: the command with writes failing past KIB KiB (the
# file-size limit; SIGXFSZ ignored, so a write past it fails with EFBIG).
fsize=(bash -c 'trap "" XFSZ; ulimit -f "$0"; exec "$@"')
plain disk_run "full disk: run, 64 KiB file-size limit" 4 60 --folder "$work/disk_run" -- \
  "${fsize[@]}" 64 "$rvdsim" run "$nominal" -o "$work/disk_run" --no-plot --set sim.duration_s=3000
plain disk_mc "full disk: mc (2 runs), 16 KiB file-size limit" 4 60 --folder "$work/disk_mc" -- \
  "${fsize[@]}" 16 "$rvdsim" mc "$campaign" --runs 2 --jobs 2 -o "$work/disk_mc" --quiet \
  --no-plot --set sim.duration_s=1000

# --- 2. signals at seeded random points -------------------------------------------
# A run, into a folder holding a finished run (also item 3: the old
# summary.json must not survive).
for sig in INT TERM HUP KILL; do
  name=signal_run_$sig
  cp -r "$work/control" "$work/$name"
  at=$(delay 300 2000)
  start "$name" "$rvdsim" run "$nominal" -o "$work/$name" --no-plot
  signal_after "$sig" "$at"
  killed=()
  [ "$sig" = KILL ] && killed=(--killed)
  expect=$(signal_code "$sig")
  [ ${#finished_first[@]} -gt 0 ] && expect=0
  "${check[@]}" --name "$name" --input "SIG$sig at ${at} s of a run (reused -o folder)" \
    --expect "$expect" --code "$code" --stderr "$work/$name.err" --folder "$work/$name" \
    --seconds "$seconds" "${killed[@]}" "${finished_first[@]}"
done

# A campaign (6 runs of 3000 s, 2 threads); after SIGINT and after SIGKILL
# the same command resumes it: every run is then there, none of them
# interrupted (an interrupted run must be flown again, not kept).
mc_args=(--runs 6 --jobs 2 --quiet --no-plot --set sim.duration_s=3000)
for sig in INT TERM KILL; do
  name=signal_mc_$sig
  at=$(delay 300 2000)
  start "$name" "$rvdsim" mc "$campaign" -o "$work/$name" "${mc_args[@]}"
  signal_after "$sig" "$at"
  killed=()
  [ "$sig" = KILL ] && killed=(--killed)
  expect=$(signal_code "$sig")
  [ ${#finished_first[@]} -gt 0 ] && expect=0
  "${check[@]}" --name "$name" --input "SIG$sig at ${at} s of a campaign" \
    --expect "$expect" --code "$code" --stderr "$work/$name.err" --folder "$work/$name" \
    --seconds "$seconds" "${killed[@]}" "${finished_first[@]}"
done
for sig in INT KILL; do
  plain "resume_mc_$sig" "the SIG$sig campaign run again" 0 60 --folder "$work/signal_mc_$sig" \
    --present "$work/signal_mc_$sig/runs/000005/summary.json" --normal-runs -- \
    "$rvdsim" mc "$campaign" -o "$work/signal_mc_$sig" "${mc_args[@]}"
done

# A served link: rvdsim serve and rvdgnc into one folder, the simulator
# signalled; the flight software must stop with exit 1 and a whole gnc.csv.
for sig in INT TERM KILL; do
  name=signal_link_$sig
  at=$(delay 500 2000)
  start "$name" "$rvdsim" serve "$nominal" -o "$work/$name" --port 0 --timeout 5
  serve_pid=$pid
  if ! read_port "$work/$name.out"; then
    echo "FAIL rvdsim serve printed no port: $(cat "$work/$name.err")"
    kill -KILL "$serve_pid" 2>/dev/null
    continue
  fi
  start "$name.gnc" "$rvdgnc" --connect "127.0.0.1:$port" "$nominal" -o "$work/$name" --timeout 5
  gnc_pid=$pid
  pid=$serve_pid
  signal_after "$sig" "$at"
  serve_code=$code
  pid=$gnc_pid
  watch "$gnc_pid"
  reap "$gnc_pid"
  gnc_code=$code
  unwatch
  killed=()
  [ "$sig" = KILL ] && killed=(--killed)
  expect=$(signal_code "$sig")
  [ ${#finished_first[@]} -gt 0 ] && expect=0
  "${check[@]}" --name "$name" --input "SIG$sig at ${at} s of rvdsim serve (with rvdgnc)" \
    --expect "$expect" --code "$serve_code" --stderr "$work/$name.err" --folder "$work/$name" \
    --seconds "$seconds" "${killed[@]}" "${finished_first[@]}"
  gnc_expect=1
  [ ${#finished_first[@]} -gt 0 ] && gnc_expect=0
  "${check[@]}" --name "$name.gnc" --input "... its rvdgnc" --expect "$gnc_expect" \
    --code "$gnc_code" --stderr "$work/$name.gnc.err" --csv "$work/$name/gnc.csv"
done

# --- 3. a reused -o folder --------------------------------------------------------
cp -r "$work/control" "$work/reuse_ideal"
plain reuse_ideal "reused -o: an ideal-navigation run into a filter run's folder" 0 60 \
  --folder "$work/reuse_ideal" --absent "$work/reuse_ideal/nav.csv" -- \
  "$rvdsim" run "$nominal" -o "$work/reuse_ideal" "${short[@]}" --set gnc.navigation=ideal
mkdir -p "$work/reuse_foreign"
echo "my notes" >"$work/reuse_foreign/notes.txt"
plain reuse_foreign "reused -o: a folder holding a file rvdsim did not write" 2 60 \
  --folder "$work/reuse_foreign" --present "$work/reuse_foreign/notes.txt" \
  --stderr-has notes.txt -- \
  "$rvdsim" run "$nominal" -o "$work/reuse_foreign" "${short[@]}"

# --- 4. a path that is a shell command (plots on) ---------------------------------
injected="x';touch PWNED;'"
plain shell_path "-o \"$injected\" with plots" 0 120 --folder "$work/cwd/$injected" \
  --absent "$work/cwd/PWNED" --present "$work/cwd/$injected/trajectory.png" -- \
  "$rvdsim" run "$nominal" -o "$injected" --set sim.duration_s=50

# --- 5. YAML that crashes or hangs (bounded: 5 s, 3 GB of address space) -----------
y=$work/yaml
mkdir -p "$y"
echo 'a: &x [*x]' >"$y/recursive.yaml"
plain yaml_recursive "YAML file a: &x [*x]" 2 5 -- \
  "${limited[@]}" "$rvdsim" run "$y/recursive.yaml" --no-plot -o "$work/yaml_recursive"
plain yaml_recursive_set "--set 'sim.seed=&x [*x]'" 2 5 -- \
  "${limited[@]}" "$rvdsim" run "$nominal" --set 'sim.seed=&x [*x]' -o "$work/yaml_recursive_set" \
  --no-plot
printf 'campaign:\n  name: c\n  scenario: %s\n  seed: 1\n  runs: 1\n  extra: &x [*x]\n' \
  "$nominal" >"$y/recursive_campaign.yaml"
plain yaml_recursive_mc "campaign file with a: &x [*x]" 2 5 -- \
  "${limited[@]}" "$rvdsim" mc "$y/recursive_campaign.yaml" -o "$work/yaml_recursive_mc" --quiet \
  --no-plot
echo ',' >"$y/comma.yaml"
plain yaml_comma "YAML file holding a single ','" 2 5 -- \
  "${limited[@]}" "$rvdsim" run "$y/comma.yaml" --no-plot -o "$work/yaml_comma"
{ echo ','; cat "$nominal"; } >"$y/comma_then_scenario.yaml"
plain yaml_comma_first "',' before a valid scenario" 2 5 -- \
  "${limited[@]}" "$rvdsim" run "$y/comma_then_scenario.yaml" --no-plot -o "$work/yaml_comma_first"
/usr/bin/python3 - "$y/laughs.yaml" <<'PY'
import sys
# 9 levels of 9 aliases each: 9^9 = 387 million leaves from a 511-byte file.
lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
for i in range(1, 9):
    lines.append("a%d: &a%d [%s]" % (i, i, ",".join(["*a%d" % (i - 1)] * 9)))
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
plain yaml_laughs "'billion laughs' aliases ($(wc -c <"$y/laughs.yaml") bytes)" 2 5 -- \
  "${limited[@]}" "$rvdsim" run "$y/laughs.yaml" --no-plot -o "$work/yaml_laughs"
/usr/bin/python3 - "$nominal" "$y/big.yaml" <<'PY'
import sys
text = open(sys.argv[1]).read()
with open(sys.argv[2], "w") as out:
    out.write(text)
    out.write("padding: [" + "0, " * (50 * 1000 * 1000 // 3) + "0]\n")
PY
plain yaml_big "a 50 MB scenario file" 2 10 -- \
  "${limited[@]}" "$rvdsim" run "$y/big.yaml" --no-plot -o "$work/yaml_big"
rm -f "$y/big.yaml"
deep=$(/usr/bin/python3 -c 'print(".".join(["a"] * 60000))')
plain yaml_deep "--set with a 60 000-level path" 2 5 --max-stderr 1000 -- \
  "${limited[@]}" "$rvdsim" run "$nominal" --set "$deep=1" --no-plot -o "$work/yaml_deep"
sed -e 's/^\(    inertia_kgm2:\) 0\.2$/\1 \&wheel 0.2/' \
  -e 's/^\(    max_torque_Nm:\) 0\.2$/\1 *wheel/' "$nominal" >"$y/alias.yaml"
plain yaml_alias_set "--set on a key that is an alias (max_torque_Nm: *wheel)" 0,2 5 \
  --expect-text "0 with inertia_kgm2 still 0.2, or 2 (aliases refused)" \
  --grep "$work/yaml_alias_set/scenario.yaml" '^ *inertia_kgm2: (&[^ ]+ )?0\.2$' -- \
  "${limited[@]}" "$rvdsim" run "$y/alias.yaml" -o "$work/yaml_alias_set" --no-plot \
  --set sim.duration_s=10 --set actuators.wheels.max_torque_Nm=0.3

# --- 6. numbers that pass validation and fail later ---------------------------------
number() {  # number NAME KEY=VALUE [MORE --set]...
  local name=$1 setting=$2 key=${2%%=*}
  shift 2
  plain "$name" "--set $setting" 2 30 --folder "$work/$name" --stderr-has "$key" -- \
    "$rvdsim" run "$nominal" -o "$work/$name" --no-plot --set "$setting" "$@"
}
number num_duration_huge sim.duration_s=1e308
number num_duration_inf sim.duration_s=.inf
number num_mass_inf chaser.mass_kg=.inf --set sim.duration_s=100
number num_q_weight_inf gnc.attitude.q_weight=.inf --set sim.duration_s=100
number num_radius_huge orbit.radius_m=1e308 --set sim.duration_s=100
number num_position_huge 'chaser.initial.r_CT_H_m=[1e308, 0, 0]' --set sim.duration_s=100
plain num_seed_huge "--set sim.seed=1e20" 2 30 --folder "$work/num_seed_huge" \
  --stderr-has sim.seed --stderr-lacks "must be >= 0" -- \
  "$rvdsim" run "$nominal" -o "$work/num_seed_huge" --no-plot --set sim.seed=1e20 \
  --set sim.duration_s=100
plain num_connect_timeout_1e16 "rvdgnc --connect-timeout 1e16" 2 10 \
  --stderr-has connect-timeout --stderr-lacks -9223372036854775808 -- \
  "$rvdgnc" --connect 127.0.0.1:1 "$nominal" --connect-timeout 1e16 -o "$work/num_ct16"
plain num_connect_timeout_1e10 "rvdgnc --connect-timeout 1e10 (nothing listens)" 2,124 3 \
  --expect-text "2 (beyond a stated limit), or still waiting after 3 s (124)" -- \
  "$rvdgnc" --connect 127.0.0.1:1 "$nominal" --connect-timeout 1e10 -o "$work/num_ct10"

# --- 7. errors that say where ------------------------------------------------------
number where_step sim.step_s=0.02
number where_log_rate sim.log_rate_hz=1e-300
plain where_no_command "rvdsim with no subcommand" 2 10 -- "$rvdsim"
plain where_unknown_option "rvdsim run --bogus" 2 10 -- "$rvdsim" run "$nominal" --bogus
plain where_mc_runs_0 "rvdsim mc --runs 0" 2 10 --max-stderr 300 -- \
  "$rvdsim" mc "$campaign" --runs 0 -o "$work/where_mc_runs_0" --quiet --no-plot
timeout 60 "$rvdsim" mc "$campaign" --runs 1 -o "$work/where_mc_json" --quiet --no-plot \
  --set sim.duration_s=50 >/dev/null 2>&1
echo '[]' >"$work/where_mc_json/runs/000000/summary.json"
plain where_mc_json "campaign run folder whose summary.json is a JSON array" 1,2 30 \
  --expect-text "1 or 2, naming the file" --stderr-has runs/000000/summary.json -- \
  "$rvdsim" mc "$campaign" --runs 1 -o "$work/where_mc_json" --quiet --no-plot \
  --set sim.duration_s=50

# --- 8. a flight software sending numbers the simulator cannot fly ----------------
for bad in 0=nan 1=1e300; do
  name=link_torque_${bad/=/_}
  start "$name" "$rvdsim" serve "$nominal" -o "$work/$name" --port 0 --timeout 5 \
    --set sim.duration_s=30
  if ! read_port "$work/$name.out"; then
    echo "FAIL rvdsim serve printed no port: $(cat "$work/$name.err")"
    kill -KILL "$pid" 2>/dev/null
    continue
  fi
  serve_pid=$pid
  timeout 60 /usr/bin/python3 "$here/hostile_client.py" --connect "127.0.0.1:$port" --at 50 \
    --torque "$bad" --timeout 5 >"$work/$name.client" 2>&1
  client=$?
  watch "$serve_pid"
  reap "$serve_pid"
  unwatch
  slot=${bad%%=*}
  "${check[@]}" --name "$name" --input "client sends wheel_torque_Nm[$slot] = ${bad#*=} at tick 50" \
    --expect 1 --code "$code" --stderr "$work/$name.err" --folder "$work/$name" \
    --stderr-has "wheel_torque_Nm[$slot]" --stderr-has "tick 50" \
    --note "client: $(tail -n 1 "$work/$name.client")"
done

echo "fault_tolerance: $(($(date +%s) - started)) s, seed $seed"
/usr/bin/python3 "$here/fault_check.py" table "$results"
