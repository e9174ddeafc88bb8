#!/usr/bin/env bash
# The Python example client (examples/station_keeping_client.py, standard
# library only, written from docs/link.md) flies a short run against
# `rvdsim serve`: starting 2 m off the hold point it must come to it and
# stay there.
set -eu
rvdsim=$1 source_dir=$2 nominal=$3
here=$(dirname "$0")
. "$here/link_common.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
set_args=(--set sim.duration_s=250 --set "chaser.initial.r_CT_H_m=[-502, 0, 1]")
start_serve "$dir/serve.out" "$dir/serve.err" "$rvdsim" serve "$nominal" -o "$dir/run" --port 0 \
  --timeout 5 "${set_args[@]}"
timeout 120 /usr/bin/python3 "$source_dir/examples/station_keeping_client.py" \
  --connect "127.0.0.1:$port" --hold -500 0 0 --timeout 5
wait "$serve_pid"
/usr/bin/python3 - "$dir/run/truth.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def dist(r):
    return math.dist((float(r["r_CT_H_x_m"]), float(r["r_CT_H_y_m"]), float(r["r_CT_H_z_m"])),
                     (-500.0, 0.0, 0.0))
start, worst_late = dist(rows[0]), max(dist(r) for r in rows if float(r["time_s"]) >= 150)
final = dist(rows[-1])
print("distance to the hold point: start %.2f m, worst after 150 s %.3f m, final %.3f m"
      % (start, worst_late, final))
assert max(dist(r) for r in rows) < start + 0.5, "drifted away"
assert worst_late < 0.5 and final < 0.3, "did not hold the point"
PY
echo "ok: the example client held the chaser at the point"
