#!/usr/bin/env bash
# The nominal scenario, shortened, three ways: in process, over TCP in one
# process (--link tcp) and as two processes (rvdsim serve + rvdgnc). The run
# folders must have the same bytes (summary.json but for its wall time).
set -eu
rvdsim=$1 rvdgnc=$2 nominal=$3
here=$(dirname "$0")
. "$here/link_common.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
set_args=(--set sim.duration_s=300)

timeout 120 "$rvdsim" run "$nominal" --no-plot -o "$dir/inproc" "${set_args[@]}" >/dev/null
timeout 120 "$rvdsim" run "$nominal" --no-plot -o "$dir/tcp" --link tcp "${set_args[@]}" >/dev/null
start_serve "$dir/serve.out" "$dir/serve.err" "$rvdsim" serve "$nominal" -o "$dir/two" --port 0 \
  --timeout 5 "${set_args[@]}"
timeout 120 "$rvdgnc" --connect "127.0.0.1:$port" "$nominal" -o "$dir/two" --timeout 5 \
  "${set_args[@]}" >/dev/null
wait "$serve_pid"

for run in tcp two; do
  for f in truth.csv gnc.csv sensors.csv nav.csv events.log scenario.yaml; do
    cmp "$dir/inproc/$f" "$dir/$run/$f" || { echo "$run: $f differs"; exit 1; }
  done
  diff <(grep -v wall_time_s "$dir/inproc/summary.json") <(grep -v wall_time_s "$dir/$run/summary.json") ||
    { echo "$run: summary.json differs"; exit 1; }
done
echo "ok: in process, --link tcp and serve + rvdgnc give the same run folder"
