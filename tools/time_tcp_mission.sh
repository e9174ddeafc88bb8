#!/usr/bin/env bash
# Wall time of the whole nominal mission (2.12 million 10 ms steps) with the
# flight software in process, over loopback TCP in one process (pipelined
# and --lockstep), and as two processes (rvdsim serve + rvdgnc).
#   tools/time_tcp_mission.sh [BUILD_DIR] [--set k=v ...]     (make bench-tcp)
set -eu
build=${1:-build}
shift || true
source_dir=$(cd "$(dirname "$0")/.." && pwd)
scenario=$source_dir/config/nominal.yaml
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

seconds() { /usr/bin/python3 -c 'import time; print("%.3f" % time.monotonic())'; }
run() {  # run LABEL COMMAND...
  local label=$1
  shift
  local t0 t1
  t0=$(seconds)
  "$@" >/dev/null
  t1=$(seconds)
  printf '%-34s %8.1f s\n' "$label" "$(/usr/bin/python3 -c "print($t1 - $t0)")"
}

run "in process" "$build/rvdsim" run "$scenario" --no-plot -o "$dir/inproc" "$@"
run "--link tcp (pipelined)" "$build/rvdsim" run "$scenario" --no-plot -o "$dir/tcp" --link tcp "$@"
run "--link tcp --lockstep" "$build/rvdsim" run "$scenario" --no-plot -o "$dir/lock" --link tcp \
  --lockstep "$@"

t0=$(seconds)
"$build/rvdsim" serve "$scenario" -o "$dir/two" --port 0 "$@" >"$dir/serve.out" &
serve_pid=$!
port=
for _ in $(seq 200); do
  port=$(sed -n 's/^rvdsim serve: listening on 127\.0\.0\.1:\([0-9][0-9]*\)$/\1/p' "$dir/serve.out")
  [ -n "$port" ] && break
  sleep 0.05
done
"$build/rvdgnc" --connect "127.0.0.1:$port" "$scenario" -o "$dir/two" "$@" >/dev/null
wait "$serve_pid"
t1=$(seconds)
printf '%-34s %8.1f s\n' "serve + rvdgnc (two processes)" "$(/usr/bin/python3 -c "print($t1 - $t0)")"

for run in tcp lock two; do
  for f in truth.csv gnc.csv sensors.csv nav.csv events.log; do
    cmp -s "$dir/inproc/$f" "$dir/$run/$f" || { echo "$run: $f differs from in process"; exit 1; }
  done
done
echo "run folders identical (truth.csv, gnc.csv, sensors.csv, nav.csv, events.log)"
