#!/bin/sh
# Runs each cmocka test binary given, then prints one closing line
# "tests: N passed, N failed" counting test cases across all binaries.
# Exits non-zero if any test failed or any binary crashed.
passed=0; failed=0; status=0
log=$(mktemp)
for t in "$@"; do
    echo "== $t"
    "$t" >"$log" 2>&1; rc=$?
    cat "$log"
    p=$(sed -n 's/^\[  PASSED  \] \([0-9][0-9]*\) test.*/\1/p' "$log" | tail -n 1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9][0-9]*\) test.*/\1/p' "$log" | tail -n 1)
    passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
    if [ "$rc" -ne 0 ]; then
        status=1
        [ -z "$f" ] && { echo "$t exited with status $rc"; failed=$((failed + 1)); }
    fi
done
rm -f "$log"
echo "tests: $passed passed, $failed failed"
exit $status
