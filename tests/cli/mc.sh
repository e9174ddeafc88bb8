#!/usr/bin/env bash
# rvdsim mc on a tiny campaign (100 s runs): two threads, one run re-run
# alone gives the same files, a second invocation flies nothing.
#   mc.sh RVDSIM CAMPAIGN
set -eu
rvdsim=$1
campaign=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
short=(--set sim.duration_s=100 --quiet --no-plot)
timeout 120 "$rvdsim" mc "$campaign" --runs 3 --jobs 2 -o "$dir/all" "${short[@]}" >"$dir/out1"
grep -q "3 runs flown, 0 already finished" "$dir/out1"
timeout 120 "$rvdsim" mc "$campaign" --runs 3 --run 1 -o "$dir/one" "${short[@]}" >/dev/null
for f in dispersions.json scenario.yaml trajectory.csv; do
  cmp "$dir/all/runs/000001/$f" "$dir/one/runs/000001/$f"
done
diff <(grep -v wall_time_s "$dir/all/runs/000001/summary.json") \
     <(grep -v wall_time_s "$dir/one/runs/000001/summary.json")
# The last one with the plots.
timeout 120 "$rvdsim" mc "$campaign" --runs 3 --jobs 2 -o "$dir/all" --set sim.duration_s=100 \
  --quiet >"$dir/out2"
test -s "$dir/all/propellant.png"
test -s "$dir/all/contact.png"
grep -q "0 runs flown, 3 already finished" "$dir/out2"
test -s "$dir/all/campaign.json"
test -s "$dir/all/report.md"
# campaign.h5 (built with libhdf5) reads with h5py: 3 runs, 11 samples of 100 s each.
if [ -e "$dir/all/campaign.h5" ] && /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  /usr/bin/python3 - "$dir/all/campaign.h5" <<'PY'
import sys
import h5py
with h5py.File(sys.argv[1], "r") as f:
    assert list(f["runs/run"][:]) == [0, 1, 2]
    assert f["trajectories/000002/r_CT_H_m"].shape == (11, 3)
    assert f["trajectories/000002/time_s"][-1] == 100.0
    assert f.attrs["runs_planned"] == 3
PY
fi
echo "ok: mc runs, re-run alone, resume"
