#!/usr/bin/env bash
# A short run with plots: the run folder must hold every output, plot and
# report.html; --no-report leaves the report out, the plots in.
set -eu
rvdsim=$1
source_dir=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
RVDSIM_TOOLS_DIR="$source_dir/tools" timeout 300 "$rvdsim" run "$source_dir/config/nominal.yaml" \
  -o "$dir/run" --set sim.duration_s=300 >/dev/null
for f in truth.csv gnc.csv sensors.csv nav.csv events.log summary.json scenario.yaml trajectory.png \
    mission.png sensors.png nav_trajectory.png nav_errors.png report.html; do
  [ -s "$dir/run/$f" ] || { echo "missing $f"; exit 1; }
done
RVDSIM_TOOLS_DIR="$source_dir/tools" timeout 300 "$rvdsim" run "$source_dir/config/nominal.yaml" \
  -o "$dir/run" --set sim.duration_s=30 --no-report >/dev/null
[ -s "$dir/run/mission.png" ] || { echo "--no-report: missing mission.png"; exit 1; }
[ ! -e "$dir/run/report.html" ] || { echo "--no-report: report.html made (or the old one kept)"; exit 1; }
echo "ok: run folder complete"
