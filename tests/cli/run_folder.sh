#!/usr/bin/env bash
# The run folder as a transaction (README, "The run folder"; docs/scenario.md):
# a file-size limit and a full file system are exit 4 with whole logs, SIGINT
# and SIGTERM end a run with a summary that says so, a reused folder holds
# only the new run, a folder of someone else's is refused, and a path is
# never read by a shell.
#   run_folder.sh EXPECT RVDSIM NOMINAL
set -eu
expect=$1 rvdsim=$2 nominal=$3
here=$(dirname "$0")
. "$here/link_common.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

fail() { echo "FAIL: $*"; exit 1; }
json() {  # json FILE KEY: the value of a top-level key
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"
}
# Every CSV whole, events.log ends with a whole line that is the end, and
# no event is later than the summary's sim_time_s.
check_folder() {
  local run=$1 reason=$2
  for f in "$run"/*.csv; do check_csv "$f"; done
  [ "$(tail -c 1 "$run/events.log" | od -An -c | tr -d ' ')" = '\n' ] || fail "$run/events.log: last line incomplete"
  tail -n 1 "$run/events.log" | grep -q " end: $reason" || fail "$run/events.log ends with: $(tail -n 1 "$run/events.log")"
  local last sim
  last=$(tail -n 1 "$run/events.log" | awk '{print $1}')
  sim=$(json "$run/summary.json" sim_time_s)
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$last') <= float('$sim') else 1)" ||
    fail "last event at $last s, summary sim_time_s $sim"
}

# 1. A file-size limit (SIGXFSZ ignored, as a batch system sets it): the
#    first write past it fails, exit 4, the summary says io_error.
rc=0
(trap '' XFSZ; ulimit -f 300; exec "$rvdsim" run "$nominal" -o "$dir/limit" --no-plot \
  --set sim.duration_s=3000 >/dev/null 2>"$dir/limit.err") || rc=$?
[ "$rc" -eq 4 ] || fail "file-size limit: exit $rc: $(cat "$dir/limit.err")"
[ "$(wc -l <"$dir/limit.err")" -eq 1 ] || fail "file-size limit: stderr $(cat "$dir/limit.err")"
grep -Eq '^rvdsim: error: .*/limit/[a-z]+\.csv: cannot write \(File too large\)$' "$dir/limit.err" ||
  fail "file-size limit: $(cat "$dir/limit.err")"
[ "$(json "$dir/limit/summary.json" end_reason)" = io_error ] || fail "file-size limit: end_reason"
check_folder "$dir/limit" io_error

# 2. A full file system, where a private mount namespace allows a 1 MB tmpfs:
#    exit 4, whole lines; the summary says io_error, or, when even it does
#    not fit, the one stderr line says so.
if unshare -m true 2>/dev/null; then
  mkdir -p "$dir/full"
  rc=0
  unshare -m sh -c 'mount -t tmpfs -o size=1m tmpfs "$1" && "$2" run "$3" -o "$1/run" --no-plot \
      --set sim.duration_s=3000 >/dev/null 2>"$4"; rc=$?; cp -r "$1/run" "$5"; exit $rc' \
    sh "$dir/full" "$rvdsim" "$nominal" "$dir/full.err" "$dir/full-copy" || rc=$?
  [ "$rc" -eq 4 ] || fail "full disk: exit $rc: $(cat "$dir/full.err")"
  [ "$(wc -l <"$dir/full.err")" -eq 1 ] || fail "full disk: stderr $(cat "$dir/full.err")"
  grep -q 'cannot write (No space left on device)' "$dir/full.err" || fail "full disk: $(cat "$dir/full.err")"
  for f in "$dir/full-copy"/*.csv; do check_csv "$f"; done
  if [ -e "$dir/full-copy/summary.json" ]; then
    [ "$(json "$dir/full-copy/summary.json" end_reason)" = io_error ] || fail "full disk: end_reason"
  else
    grep -q 'no summary.json written' "$dir/full.err" || fail "full disk: no summary, not said"
  fi
else
  echo "(no private mount namespace here: the full-disk case runs with the file-size limit only)"
fi

# 3. SIGINT and SIGTERM in the middle of a run: exit 128 + N, whole logs,
#    events up to the moment, summary end_reason "interrupted".
for sig in INT TERM; do
  run="$dir/sig$sig"
  "$rvdsim" run "$nominal" -o "$run" --no-plot --set sim.duration_s=20000 \
    >/dev/null 2>"$run.err" &
  pid=$!
  for _ in $(seq 200); do
    [ -s "$run/events.log" ] && grep -q "sensor gps" "$run/events.log" && break
    sleep 0.05
  done
  kill -s "$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  [ "$rc" -eq "$want" ] || fail "SIG$sig: exit $rc, expected $want: $(cat "$run.err")"
  grep -Eq "^rvdsim: interrupted by SIG$sig at t = [0-9]+\.[0-9]{2} s$" "$run.err" ||
    fail "SIG$sig: stderr $(cat "$run.err")"
  [ "$(json "$run/summary.json" end_reason)" = interrupted ] || fail "SIG$sig: end_reason"
  json "$run/summary.json" error | grep -q "^interrupted by SIG$sig at t = " || fail "SIG$sig: error"
  check_folder "$run" interrupted
done

# 4. A reused folder: the filter run's nav.csv and an old plot are gone
#    after an ideal-navigation run (which writes no nav.csv).
"$rvdsim" run "$nominal" -o "$dir/reuse" --no-plot --set sim.duration_s=3 >/dev/null
[ -s "$dir/reuse/nav.csv" ] || fail "reuse: no nav.csv from the filter run"
echo old >"$dir/reuse/mission.png"
"$rvdsim" run "$nominal" -o "$dir/reuse" --no-plot --set sim.duration_s=3 \
  --set gnc.navigation=ideal >/dev/null
[ ! -e "$dir/reuse/nav.csv" ] || fail "reuse: the old nav.csv is still there"
[ ! -e "$dir/reuse/mission.png" ] || fail "reuse: the old mission.png is still there"
# A file that is not an rvdsim output: refused (exit 2), nothing removed.
echo mine >"$dir/reuse/notes.txt"
"$expect" 2 "^rvdsim: .*/reuse: 'notes.txt' is not an rvdsim output; .*give another -o folder" -- \
  "$rvdsim" run "$nominal" -o "$dir/reuse" --no-plot --set sim.duration_s=3
[ -s "$dir/reuse/summary.json" ] || fail "refused folder: summary.json removed"

# 5. A path with quotes and a shell command in it: a folder of that name,
#    the plotting tools and the report get it as one argument, and no command runs. (Tools
#    that only record their argument: matplotlib is tested by
#    cli.short_run_with_plots.)
mkdir -p "$dir/inject" "$dir/tools"
for t in plot_run.py plot_sensors.py plot_nav.py report_html.py; do
  printf 'import os, sys\nopen(os.path.join(sys.argv[1], "%s.ran"), "w").write(sys.argv[1])\n' "$t" \
    >"$dir/tools/$t"
done
(cd "$dir/inject" && RVDSIM_TOOLS_DIR="$dir/tools" "$rvdsim" run "$nominal" -o "x';touch PWNED;'" \
  --set sim.duration_s=2 >/dev/null) || fail "apostrophe path: exit $?"
[ ! -e "$dir/inject/PWNED" ] || fail "the path ran a shell command"
for t in plot_run.py plot_sensors.py plot_nav.py report_html.py; do
  [ "$(cat "$dir/inject/x';touch PWNED;'/$t.ran")" = "x';touch PWNED;'" ] ||
    fail "apostrophe path: $t did not get the path"
done
# A tool that fails is exit 3, the run folder complete.
printf 'import sys\nsys.exit(1)\n' >"$dir/tools/plot_run.py"
rc=0
RVDSIM_TOOLS_DIR="$dir/tools" "$rvdsim" run "$nominal" -o "$dir/plotfail" --set sim.duration_s=2 \
  >/dev/null 2>"$dir/plotfail.err" || rc=$?
[ "$rc" -eq 3 ] || fail "failing plot tool: exit $rc"
grep -q '^rvdsim: plotting failed (/usr/bin/python3 .*plot_run.py .*: exit code 1); the run folder is complete otherwise$' \
  "$dir/plotfail.err" || fail "failing plot tool: $(cat "$dir/plotfail.err")"
[ -s "$dir/plotfail/summary.json" ] || fail "failing plot tool: no summary"
echo "ok: run folders whole and truthful on a full disk, a signal, reuse, a hostile path"
