#!/usr/bin/env bash
# Byte identity of a change that must not move numbers: runs the reference
# cases with one build and compares every run folder with the folders made
# by another build (or kept from before the change).
#
#   tools/same_outputs.sh make BUILD_DIR OUT_DIR   run the cases into OUT_DIR
#   tools/same_outputs.sh diff OLD_DIR NEW_DIR     compare two such folders
#
# The cases: the nominal mission; the CW case (CW truth, rectilinear
# guidance); the R-bar fly-around plan; a compare of the guidance laws; a
# 20-run Monte Carlo campaign; the nominal mission over TCP and as two
# processes (serve + rvdgnc). Only wall-clock fields may differ
# (wall_time_s and the like in JSON files; the campaign's progress output is
# not compared).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")

case "${1:-}" in
make)
  mkdir -p "$3"
  build=$(cd "$2" && pwd) out=$(cd "$3" && pwd)
  rvdsim=$build/rvdsim rvdgnc=$build/rvdgnc
  # The scenario paths are recorded in the run folders: the same relative
  # paths from every checkout.
  cd "$root"
  "$rvdsim" run "config/nominal.yaml" --no-plot -o "$out/nominal" >/dev/null
  "$rvdsim" run "config/nominal.yaml" --no-plot -o "$out/cw" \
    --set sim.truth=cw --set gnc.guidance_frame=rectilinear >/dev/null
  "$rvdsim" run "config/rbar_flyaround.yaml" --no-plot -o "$out/rbar" >/dev/null
  "$rvdsim" compare "config/nominal.yaml" --no-plot -o "$out/compare" >/dev/null
  "$rvdsim" mc "config/montecarlo.yaml" --runs 20 -j 2 --quiet --no-plot -o "$out/mc" >/dev/null
  "$rvdsim" run "config/nominal.yaml" --no-plot -o "$out/tcp" --link tcp >/dev/null
  # Two processes: the simulator serves on a free port, rvdgnc connects.
  "$rvdsim" serve "config/nominal.yaml" -o "$out/two" --port 0 --timeout 10 \
    >"$out/serve.out" 2>&1 &
  serve_pid=$!
  port=
  for _ in $(seq 100); do
    port=$(sed -n "s/^rvdsim serve: listening on 127\\.0\\.0\\.1:\([0-9][0-9]*\)$/\\1/p" "$out/serve.out")
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || { echo "serve did not start"; cat "$out/serve.out"; exit 1; }
  "$rvdgnc" --connect "127.0.0.1:$port" "config/nominal.yaml" -o "$out/two" --timeout 10 >/dev/null
  wait "$serve_pid"
  rm -f "$out/serve.out"
  echo "made $out"
  ;;
diff)
  exec /usr/bin/python3 "$here/same_outputs.py" "$2" "$3"
  ;;
*)
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
  ;;
esac
