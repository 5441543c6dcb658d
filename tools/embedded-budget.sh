#!/bin/sh
# Prints what each part of an arm-none-eabi link takes (tools/embedded-size.sh)
# and fails when the link breaks a budget of the embedded build: the core's
# .text above TEXT_MAX bytes (0: not checked), malloc linked, or any
# double-precision arithmetic linked (__aeabi_dadd, __aeabi_f2d, ...).
#   usage: tools/embedded-budget.sh NM MAP ELF TEXT_MAX
set -e
nm=$1 map=$2 elf=$3 max=$4
sizes=$(sh tools/embedded-size.sh "$map" libscanlit_core.a)
echo "$sizes"
status=0
text=$(echo "$sizes" | awk '$1 == "core" && $2 == "total" { print $3 }')
if [ "$max" -gt 0 ]; then
    if [ "${text:-0}" -gt "$max" ]; then
        echo "embedded: the core's .text is $text bytes, over the budget of $max" >&2; status=1
    else
        echo "core .text: $text bytes, within the budget of $max"
    fi
fi
if echo "$sizes" | grep -q '^heap: malloc is linked'; then
    echo "embedded: $elf links malloc" >&2; status=1
fi
if "$nm" "$elf" | grep -E ' __aeabi_(d[a-z]+|f2d|[il]2d|ui2d|ul2d)$' >&2; then
    echo "embedded: $elf links double-precision arithmetic" >&2; status=1
else
    echo "double precision: none linked"
fi
exit $status
