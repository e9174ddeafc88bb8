# Helpers for the link tests (sourced): start `rvdsim serve` in the
# background and read its port from the line it prints.
#   start_serve OUT ERR ARGS...   sets serve_pid and port
start_serve() {
  local out=$1 err=$2
  shift 2
  timeout 120 "$@" >"$out" 2>"$err" &
  serve_pid=$!
  port=
  for _ in $(seq 200); do
    port=$(sed -n 's/^rvdsim serve: listening on 127\.0\.0\.1:\([0-9][0-9]*\)$/\1/p' "$out")
    [ -n "$port" ] && return 0
    kill -0 "$serve_pid" 2>/dev/null || break
    sleep 0.05
  done
  echo "rvdsim serve printed no port: $(cat "$out" "$err")"
  exit 1
}

# A CSV is complete: ends with a newline, every row has the header's fields.
check_csv() {
  /usr/bin/python3 - "$1" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
assert data.endswith(b"\n"), sys.argv[1] + ": last line incomplete"
lines = data.decode().splitlines()
n = lines[0].count(",")
bad = [i for i, l in enumerate(lines) if l.count(",") != n]
assert not bad, "%s: row %d has the wrong field count" % (sys.argv[1], bad[0])
PY
}
