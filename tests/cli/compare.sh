#!/bin/sh
# rvdsim compare on a short run: one run folder per law, the tables and the
# plots; an unknown law is a configuration error (exit 2).
set -eu
rvdsim=$1
root=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
RVDSIM_TOOLS_DIR="$root/tools" "$rvdsim" compare "$root/config/nominal.yaml" --laws lqr,modified_zemzev \
  --errors off -o "$out" --set sim.duration_s=200 >"$out/log.txt"
for f in compare.md compare.csv compare.json compare_trajectory.png compare_force.png \
         compare_propellant.png lqr/summary.json modified_zemzev/summary.json; do
  test -s "$out/$f" || { echo "missing $f"; exit 1; }
done
grep -q '^lqr,0,timeout,' "$out/compare.csv" || { cat "$out/compare.csv"; exit 1; }
set +e
"$rvdsim" compare "$root/config/nominal.yaml" --laws nope --no-plot -o "$out/x" 2>"$out/err.txt"
rc=$?
set -e
test $rc -eq 2 || { echo "exit $rc"; exit 1; }
grep -q "unknown law 'nope'" "$out/err.txt"
