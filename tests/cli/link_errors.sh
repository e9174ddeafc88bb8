#!/usr/bin/env bash
# Both programs stop with exit code 1, one line on stderr and complete logs:
# a scenario mismatch, nobody to connect to, nobody connecting, and a peer
# killed in the middle of the run.
set -eu
expect=$1 rvdsim=$2 rvdgnc=$3 nominal=$4
here=$(dirname "$0")
. "$here/link_common.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

one_line() {  # one_line CODE REGEX FILE  (the exit code given, one stderr line matching)
  local code=$1 pattern=$2 file=$3
  [ "$(wc -l <"$file")" -eq 1 ] || { echo "expected one line in $file: $(cat "$file")"; exit 1; }
  grep -Eq -- "$pattern" "$file" || { echo "$file does not match /$pattern/: $(cat "$file")"; exit 1; }
  [ "$code" -eq "$4" ] || { echo "exit code $4, expected $code ($(cat "$file"))"; exit 1; }
}

# Another seed on the flight-software side: both refuse the handshake.
start_serve "$dir/s1.out" "$dir/s1.err" "$rvdsim" serve "$nominal" -o "$dir/m" --port 0 \
  --timeout 2 --set sim.duration_s=5
rc=0
timeout 30 "$rvdgnc" --connect "127.0.0.1:$port" "$nominal" -o "$dir/m" --timeout 2 \
  --set sim.duration_s=5 --set sim.seed=2 >/dev/null 2>"$dir/g1.err" || rc=$?
one_line 1 "^rvdgnc: error: handshake: flight software has scenario 'nominal' 0x[0-9a-f]{16}, simulator 'nominal' 0x" "$dir/g1.err" $rc
rc=0
wait "$serve_pid" || rc=$?
one_line 1 "^rvdsim: error: handshake: flight software has scenario" "$dir/s1.err" $rc

# Nothing listens / nothing connects.
"$expect" 1 "^rvdgnc: error: link tcp: could not connect to 127.0.0.1:1 within 300 ms" -- \
  "$rvdgnc" --connect 127.0.0.1:1 "$nominal" --connect-timeout 0.3 -o "$dir/n"
"$expect" 1 "^rvdsim: error: link tcp: no client connected to 127.0.0.1:[0-9]+ within 300 ms$" -- \
  "$rvdsim" serve "$nominal" --port 0 --connect-timeout 0.3 -o "$dir/n"
"$expect" 2 "^rvdgnc: --connect nowhere: expected HOST:PORT" -- \
  "$rvdgnc" --connect nowhere "$nominal"

# The flight software killed in the middle: the simulator stops at once
# with complete logs.
start_serve "$dir/s2.out" "$dir/s2.err" "$rvdsim" serve "$nominal" -o "$dir/k" --port 0 \
  --timeout 5 --set sim.duration_s=20000
# timeout -s KILL: the flight software itself is killed after 1 s.
rc=0
# (bash reports the kill on stderr; that is expected)
timeout -s KILL 1 "$rvdgnc" --connect "127.0.0.1:$port" "$nominal" -o "$dir/k" --timeout 5 \
  --set sim.duration_s=20000 >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 137 ] || { echo "rvdgnc was not killed (exit $rc)"; exit 1; }
rc=0
wait "$serve_pid" || rc=$?
one_line 1 "^rvdsim: error: link tcp: (127\.0\.0\.1:[0-9]+ closed the connection while we waited for the answer for tick [0-9]+|connection to 127\.0\.0\.1:[0-9]+ lost while (waiting for the answer for tick [0-9]+|sending sensor messages) \(.*\))" "$dir/s2.err" $rc
for f in truth.csv sensors.csv; do check_csv "$dir/k/$f"; done
# The summary says why the run did not complete (the result so far).
grep -q '"end_reason": "error",' "$dir/k/summary.json" || { echo "no error summary"; exit 1; }

# The simulator killed in the middle: the flight software stops with a
# complete gnc.csv, and no summary.json claims anything (SIGKILL cannot be
# caught; the folder was cleared when the run started).
start_serve "$dir/s3.out" "$dir/s3.err" timeout -s KILL 1 "$rvdsim" serve "$nominal" -o "$dir/j" \
  --port 0 --timeout 5 --set sim.duration_s=20000
rc=0
timeout 60 "$rvdgnc" --connect "127.0.0.1:$port" "$nominal" -o "$dir/j" --timeout 5 \
  --set sim.duration_s=20000 >/dev/null 2>"$dir/g3.err" || rc=$?
wait "$serve_pid" || true
one_line 1 "^rvdgnc: error: link tcp: (127\.0\.0\.1:[0-9]+ closed the connection while we waited for the next step|connection to .* lost while)" "$dir/g3.err" $rc
check_csv "$dir/j/gnc.csv"
[ ! -e "$dir/j/summary.json" ] || { echo "summary.json after SIGKILL"; exit 1; }
echo "ok: link errors end both programs cleanly"
