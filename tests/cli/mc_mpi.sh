#!/usr/bin/env bash
# rvdsim mc under mpirun (2 ranks, one thread each) gives the same campaign
# as one process on one thread.
#   mc_mpi.sh MPIEXEC RVDSIM CAMPAIGN
set -eu
mpiexec=$1
rvdsim=$2
campaign=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
short=(--runs 5 --set sim.duration_s=100 --quiet --no-plot)
timeout 120 "$rvdsim" mc "$campaign" -o "$dir/local" "${short[@]}" >/dev/null
timeout 120 "$mpiexec" --allow-run-as-root --oversubscribe -np 2 \
  "$rvdsim" mc "$campaign" -o "$dir/mpi" "${short[@]}" >"$dir/out"
grep -q "5 runs flown" "$dir/out"
test "$(grep -c "runs flown" "$dir/out")" -eq 1   # rank 0 reports, alone
cmp "$dir/local/campaign.json" "$dir/mpi/campaign.json"
cmp "$dir/local/report.md" "$dir/mpi/report.md"
if [ -e "$dir/local/campaign.h5" ]; then cmp "$dir/local/campaign.h5" "$dir/mpi/campaign.h5"; fi
for r in "$dir"/local/runs/*; do
  n=$(basename "$r")
  cmp "$r/dispersions.json" "$dir/mpi/runs/$n/dispersions.json"
  cmp "$r/scenario.yaml" "$dir/mpi/runs/$n/scenario.yaml"
  cmp "$r/trajectory.csv" "$dir/mpi/runs/$n/trajectory.csv"
  diff <(grep -v wall_time_s "$r/summary.json") <(grep -v wall_time_s "$dir/mpi/runs/$n/summary.json")
done
echo "ok: mpirun -np 2 gives the local campaign"
