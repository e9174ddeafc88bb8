#!/usr/bin/env bash
# A stop signal over the link: SIGINT to `rvdsim serve` ends the run as
# interrupted (exit 130) and the flight software on the abort bye (exit 1);
# SIGTERM to rvdgnc ends it (exit 143) and the simulator on the closed link
# (exit 1, summary end_reason "error"). Both leave whole logs.
#   link_signals.sh RVDSIM RVDGNC NOMINAL
set -eu
rvdsim=$1 rvdgnc=$2 nominal=$3
here=$(dirname "$0")
. "$here/link_common.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
json() {
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"
}
long=(--set sim.duration_s=20000 --timeout 5)

for who in serve rvdgnc; do
  run="$dir/$who"
  start_serve "$run.sout" "$run.serr" "$rvdsim" serve "$nominal" -o "$run" --port 0 "${long[@]}"
  "$rvdgnc" --connect "127.0.0.1:$port" "$nominal" -o "$run" "${long[@]}" >/dev/null 2>"$run.gerr" &
  gnc_pid=$!
  for _ in $(seq 200); do
    [ -s "$run/events.log" ] && grep -q "sensor gps" "$run/events.log" && break
    sleep 0.05
  done
  # start_serve runs serve under `timeout`, which passes the signal on.
  if [ "$who" = serve ]; then kill -INT "$serve_pid"; else kill -TERM "$gnc_pid"; fi
  src=0; wait "$serve_pid" || src=$?
  grc=0; wait "$gnc_pid" || grc=$?
  if [ "$who" = serve ]; then
    [ "$src" -eq 130 ] || fail "serve: exit $src: $(cat "$run.serr")"
    grep -Eq '^rvdsim: interrupted by SIGINT at t = ' "$run.serr" || fail "serve: $(cat "$run.serr")"
    [ "$grc" -eq 1 ] || fail "rvdgnc after the serve's SIGINT: exit $grc: $(cat "$run.gerr")"
    grep -q '^rvdgnc: error: the simulator aborted the run at tick ' "$run.gerr" ||
      fail "rvdgnc: $(cat "$run.gerr")"
    [ "$(json "$run/summary.json" end_reason)" = interrupted ] || fail "serve: end_reason"
  else
    [ "$grc" -eq 143 ] || fail "rvdgnc: exit $grc: $(cat "$run.gerr")"
    grep -Eq '^rvdgnc: interrupted by SIGTERM after tick [0-9]+' "$run.gerr" ||
      fail "rvdgnc: $(cat "$run.gerr")"
    [ "$src" -eq 1 ] || fail "serve after rvdgnc's SIGTERM: exit $src: $(cat "$run.serr")"
    grep -q '^rvdsim: error: link tcp: .*closed the connection' "$run.serr" ||
      fail "serve: $(cat "$run.serr")"
    [ "$(json "$run/summary.json" end_reason)" = error ] || fail "serve: end_reason"
  fi
  for f in truth.csv sensors.csv gnc.csv nav.csv; do check_csv "$run/$f"; done
  [ "$(wc -l <"$run.serr")" -eq 1 ] && [ "$(wc -l <"$run.gerr")" -eq 1 ] || fail "not one line each"
done
echo "ok: a signal to either side ends both cleanly"
