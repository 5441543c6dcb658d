#!/bin/sh
# Checks the emulated run of the test firmware against the host's build of
# the same source and prints what each case cost on the target.
#   usage: HOST_BUILD | tools/embedded-table.sh RUN_OUTPUT STACK_MAX
# The run's case and band lines (the pixels, in hex) must equal the host's
# byte for byte.  Then one row a case: instructions for the frame (every
# band: clearing, setup, drawing; not sending), the pixel centres shaded
# (sl_render_stats.fragments_tested) and instructions per shaded pixel, the
# frames a second a 168 MHz Cortex-M4 would reach if every instruction took
# one cycle (an upper bound: most take 1 to 3), and the stack's high-water
# mark.  Fails when the pixels differ, the run did not finish, or a case's
# stack went past STACK_MAX bytes.
set -e
run=$1 max=$2
host=$(mktemp); trap 'rm -f "$host"' EXIT
cat > "$host"
if ! grep -q '^end ' "$run"; then
    echo "embedded-run: the firmware did not finish; its last lines:" >&2
    tail -n 3 "$run" | cut -c 1-200 >&2
    exit 1
fi
if ! grep -v -e '^cost ' -e '^calib ' "$run" | cmp -s - "$host"; then
    echo "embedded-run: the firmware's pixels differ from the host's" >&2
    exit 1
fi
awk -v max="$max" '
$1 == "calib" { calib = $2 }
$1 == "case" { name[$2] = sprintf("%-7s %-8s %-8s %-6s %4d", $3, $4, $5, $6, $7) }
$1 == "cost" {
    per = $4 > 0 ? $3 / $4 : 0
    printf "%s %12d %6d %9.0f %8.1f %6d\n", name[$2], $3, $4, per, 168e6 / $3, $5
    if ($5 > max) over = over " " $2
    if ($5 > deepest) deepest = $5
    n++
}
BEGIN {
    printf "%-7s %-8s %-8s %-6s %4s %12s %6s %9s %8s %6s\n", "scene", "method", "lighting",
           "format", "rows", "instr/frame", "pixels", "instr/px", "fps@168", "stack"
}
END {
    printf "%d cases, pixels byte-identical to the host build; ", n
    printf "%.2f instructions a SysTick tick (QEMU -icount shift=0: instructions, not cycles)\n",
           calib / 1000
    printf "stack high-water mark: %d bytes (budget %d)\n", deepest, max
    if (over != "") { print "embedded-run: stack over budget in case" over > "/dev/stderr"; exit 1 }
}' "$run"
