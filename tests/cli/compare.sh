#!/bin/sh
# rvdsim compare on a short run: one run folder per law, the tables and the
# plots and report.html, the per-phase columns of compare.csv; a final-approach law goes on
# the docking leg only; an unknown law is a configuration error (exit 2).
set -eu
rvdsim=$1
root=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The logs beside the comparison's folder, not in it: compare refuses to
# clear a folder holding anything but its own outputs.
RVDSIM_TOOLS_DIR="$root/tools" "$rvdsim" compare "$root/config/nominal.yaml" --laws lqr,modified_zemzev \
  --errors off -o "$out/c" --set sim.duration_s=200 >"$out/log.txt"
for f in compare.md compare.csv compare.json compare_trajectory.png compare_approach.png compare_force.png \
         compare_propellant.png lqr/summary.json modified_zemzev/summary.json report.html \
         lqr/report.html modified_zemzev/report.html; do
  test -s "$out/c/$f" || { echo "missing $f"; exit 1; }
done
grep -q '^lqr,0,timeout,' "$out/c/compare.csv" || { cat "$out/c/compare.csv"; exit 1; }
# Four columns per phase of the plan after the totals and contact conditions
# (10 columns): 6 phases, 34 columns; the run ends in the free drift, which
# has its delta-V (0) and propellant but no end point accuracy; the phases
# not reached are empty.
head -1 "$out/c/compare.csv" | grep -q ',free_drift_delta_v_mps,free_drift_propellant_kg,free_drift_end_error_m,free_drift_end_speed_mps,orbit_raising_delta_v_mps,' \
  || { head -1 "$out/c/compare.csv"; exit 1; }
head -1 "$out/c/compare.csv" | grep -q ',final_approach_end_speed_mps$' || { head -1 "$out/c/compare.csv"; exit 1; }
test "$(awk -F, 'NR == 1 { print NF }' "$out/c/compare.csv")" -eq 34
grep -q '^lqr,0,timeout,[^,]*,[^,]*,,,,,,0.000000,0.000000,,,,,,,' "$out/c/compare.csv" \
  || { cat "$out/c/compare.csv"; exit 1; }
# Final-approach laws: the docking leg flies them, the transfers keep theirs.
"$rvdsim" compare "$root/config/nominal.yaml" --laws apn,glideslope --errors off --no-plot \
  -o "$out/approach" --set sim.duration_s=50 >"$out/log2.txt"
grep -q '^apn,0,timeout,' "$out/approach/compare.csv" || { cat "$out/approach/compare.csv"; exit 1; }
grep -q 'guidance: glideslope' "$out/approach/glideslope/scenario.yaml"
test "$(grep -c 'guidance: continuous_lambert' "$out/approach/glideslope/scenario.yaml")" -eq 4
set +e
"$rvdsim" compare "$root/config/nominal.yaml" --laws nope --no-plot -o "$out/x" 2>"$out/err.txt"
rc=$?
set -e
test $rc -eq 2 || { echo "exit $rc"; exit 1; }
grep -q "unknown law 'nope'" "$out/err.txt"
# Flown again into the same folder: cleared first, so a law compared before
# and not now leaves no folder; a file of someone else's is refused (exit 2).
"$rvdsim" compare "$root/config/nominal.yaml" --laws lqr --errors off --no-plot -o "$out/c" \
  --set sim.duration_s=20 >/dev/null
test ! -e "$out/c/modified_zemzev" || { echo "the old law folder stayed"; exit 1; }
test ! -e "$out/c/compare_force.png" || { echo "the old plot stayed"; exit 1; }
test ! -e "$out/c/report.html" || { echo "the old report stayed"; exit 1; }
echo mine >"$out/c/notes.txt"
set +e
"$rvdsim" compare "$root/config/nominal.yaml" --laws lqr --no-plot -o "$out/c" 2>"$out/err2.txt"
rc=$?
set -e
test $rc -eq 2 || { echo "exit $rc"; exit 1; }
grep -q "'notes.txt' is not an rvdsim output" "$out/err2.txt"
