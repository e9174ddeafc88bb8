#!/usr/bin/env bash
# The simulator does not fly a command it cannot trust (docs/link.md,
# "Command validation"): a client written from docs/link.md
# (hostile_client.py) sends, at tick 50, a NaN or infinite wheel torque, a
# torque beyond the wheel's limit, or too many wheels. `rvdsim serve` must
# stop at that tick with exit code 1, one stderr line naming the field and
# the tick, complete logs, and no summary.json claiming a finished run.
set -eu
rvdsim=$1 nominal=$2
here=$(dirname "$0")
. "$here/link_common.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

refused() {  # refused NAME REGEX CLIENT_ARGS...
  local name=$1 pattern=$2
  shift 2
  start_serve "$dir/$name.out" "$dir/$name.err" "$rvdsim" serve "$nominal" -o "$dir/$name" \
    --port 0 --timeout 5 --connect-timeout 20 --set sim.duration_s=30
  local client=0 code=0
  timeout 60 /usr/bin/python3 "$here/hostile_client.py" --connect "127.0.0.1:$port" --timeout 5 \
    --at 50 "$@" >"$dir/$name.client" 2>&1 || client=$?
  wait "$serve_pid" || code=$?
  local err
  err=$(cat "$dir/$name.err")
  [ "$code" -eq 1 ] || { echo "$name: rvdsim serve exit $code, expected 1: $err"; exit 1; }
  [ "$(wc -l <"$dir/$name.err")" -eq 1 ] || { echo "$name: expected one stderr line: $err"; exit 1; }
  grep -Eq -- "$pattern" <<<"$err" || { echo "$name: stderr does not match /$pattern/: $err"; exit 1; }
  [ "$client" -eq 0 ] || { echo "$name: the simulator flew on: $(cat "$dir/$name.client")"; exit 1; }
  for f in truth.csv sensors.csv; do check_csv "$dir/$name/$f"; done
  [ "$(tail -c 1 "$dir/$name/events.log" | od -An -c | tr -d ' ')" = '\n' ] ||
    { echo "$name: events.log does not end with a whole line"; exit 1; }
  # No summary (the run did not finish), or one that says it ended on an error.
  if [ -e "$dir/$name/summary.json" ]; then
    /usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["end_reason"] == "error", s["end_reason"]' \
      "$dir/$name/summary.json" || { echo "$name: summary.json claims another end"; exit 1; }
  fi
  echo "ok: $name: $err"
}

refused nan_torque \
  '^rvdsim: error: command answer payload for tick 50: wheel_torque_Nm\[0\] nan at byte offset 9 is not finite$' \
  --torque 0=nan
refused infinite_torque_in_an_unused_slot \
  '^rvdsim: error: command answer payload for tick 50: wheel_torque_Nm\[5\] -inf at byte offset 49 is not finite$' \
  --torque 5=-inf
refused torque_beyond_the_limit \
  "^rvdsim: error: flight software command for tick 50: wheel_torque_Nm\[1\] 1e\+300 N m exceeds \+-2 N m, 10 times the wheel's limit actuators\.wheels\.max_torque_Nm = 0\.2 N m \(a command up to that saturates at the limit\)$" \
  --torque 1=1e300
refused more_wheels_than_the_vehicle \
  "^rvdsim: error: flight software command for tick 50: wheel_count 4 exceeds the scenario's 3 wheels$" \
  --torque 0=0 --wheel-count 4
refused more_wheels_than_the_link \
  '^rvdsim: error: command answer payload for tick 50: wheel count 9 at byte offset 8 exceeds the 8-wheel maximum$' \
  --torque 0=0 --wheel-count 9
echo "ok: every bad command was refused at its tick"
