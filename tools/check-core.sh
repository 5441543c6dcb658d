#!/bin/sh
# check-core.sh NM OBJECT... — the render core stands alone: every sl_
# symbol its objects use is defined by one of them.  Prints the ones that
# are not (a call from src/core up into scene, I/O, reference or CLI code)
# and fails; the C library and libm are the only other things it may use.
set -eu
nm=$1; shift
def=$(mktemp); und=$(mktemp); trap 'rm -f "$def" "$und"' EXIT
"$nm" --defined-only "$@" | awk 'NF == 3 { print $3 }' | sort -u > "$def"
"$nm" -u "$@" | awk 'NF >= 2 { print $2 }' | sort -u > "$und"
bad=$(comm -23 "$und" "$def" | grep -E '^(sl_|SL_|cli_|bench_)' || true)
if [ -n "$bad" ]; then
    echo "src/core uses symbols defined outside it:"; echo "$bad"; exit 1
fi
echo "src/core: $(echo "$@" | wc -w) objects, no symbol from outside the core"
