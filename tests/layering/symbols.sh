#!/bin/sh
# rvdgnc, the flight software's process, holds no code of the simulator: no
# symbol it defines is one that only the simulator library (librvd_sim.a)
# defines. Symbols the simulator shares with the flight software's own
# libraries or objects (inline functions and template instantiations of
# common types, emitted weak in every object that uses them) are not the
# simulator's and are left out.
#   symbols.sh NM RVDGNC LIBSIM OTHER...   OTHER: libraries and objects rvdgnc is built from
set -u
export LC_ALL=C
nm=$1 exe=$2 sim=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
globals() { "$nm" --defined-only -P "$@" 2>/dev/null | awk 'NF >= 2 && $2 ~ /^[ABDGRSTVWiu]$/ {print $1}'; }
globals "$sim" | sort -u > "$tmp/sim"
globals "$@" | sort -u > "$tmp/others"
"$nm" --defined-only -P "$exe" | awk 'NF >= 2 {print $1}' | sort -u > "$tmp/exe"
[ -s "$tmp/sim" ] || { echo "FAIL: no symbols in $sim"; exit 1; }
grep -qx main "$tmp/exe" || { echo "FAIL: $exe has no symbol table (stripped?)"; exit 1; }
comm -23 "$tmp/sim" "$tmp/others" > "$tmp/sim_only"
comm -12 "$tmp/sim_only" "$tmp/exe" > "$tmp/leaked"
n=$(wc -l < "$tmp/leaked")
echo "$(wc -l < "$tmp/sim_only") symbols defined by the simulator library alone; $n of them in rvdgnc"
if [ "$n" -ne 0 ]; then
  echo "FAIL: rvdgnc contains simulator code, e.g.:"
  head -20 "$tmp/leaked" | c++filt
  exit 1
fi
echo "ok: rvdgnc contains no simulator code"
