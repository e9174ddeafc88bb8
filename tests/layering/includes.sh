#!/bin/sh
# The include rule as the build holds it (docs/architecture.md): with the
# include directories a library exposes (its own and those of what it links),
# its own headers compile and a header across the rule is not found.
#   includes.sh CXX BUILD_DIR LIBRARY CASE...   CASE: ok:HEADER or no:HEADER
# BUILD_DIR/layering/LIBRARY.includes lists the directories, one a line.
set -u
export LC_ALL=C
cxx=$1 dir=$2 lib=$3
shift 3
flags=""
while IFS= read -r d; do
  [ -n "$d" ] && flags="$flags -I$d"
done < "$dir/layering/$lib.includes"
status=0
for case in "$@"; do
  want=${case%%:*} header=${case#*:}
  src="$dir/layering/$lib.$(echo "$header" | tr '/.' '__').cpp"
  printf '#include "%s"\n' "$header" > "$src"
  # shellcheck disable=SC2086  # one word per directory
  if out=$(timeout 120 "$cxx" -std=c++20 -fsyntax-only $flags "$src" 2>&1); then got=ok; else got=no; fi
  if [ "$got" != "$want" ]; then
    echo "FAIL: $lib including \"$header\": expected ${want}, got ${got}"
    echo "$out" | head -5
    status=1
  elif [ "$want" = no ] && ! echo "$out" | grep -q "$header: No such file"; then
    echo "FAIL: $lib including \"$header\" failed, but not for a header not found:"
    echo "$out" | head -5
    status=1
  else
    echo "ok: $lib including \"$header\": $got"
  fi
done
exit $status
