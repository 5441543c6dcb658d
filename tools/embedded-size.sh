#!/bin/sh
# Prints the .text/.data/.bss that each part of an arm-none-eabi link takes,
# read from its linker map (-Wl,-Map), after --gc-sections dropped what is
# unused: each object of the scanlit core archive, then the demo object and
# the toolchain libraries (libm, libc, libgcc) the core pulls in.  .text
# counts code and read-only data (.text*, .rodata*, .ARM.exidx, veneers),
# as arm-none-eabi-size's "text" column does.  Last, whether malloc was
# linked, and the chain of references that brought it in.
#   usage: tools/embedded-size.sh MAP CORE_ARCHIVE_NAME
set -e
map=$1
core=${2:-libscanlit_core.a}
awk -v core="$core" '
function hex(s,   i, c, v) {
    v = 0
    s = tolower(substr(s, 3))
    for (i = 1; i <= length(s); i++) {
        c = index("0123456789abcdef", substr(s, i, 1)) - 1
        v = v * 16 + c
    }
    return v
}
function kind(sec) {
    if (sec ~ /^\.(text|rodata|ARM\.exidx|ARM\.extab|glue_7|glue_7t|vfp11_veneer|v4_bx|iplt|rel\.iplt)/)
        return "text"
    if (sec ~ /^\.(data|igot\.plt)/)
        return "data"
    if (sec ~ /^\.bss/ || sec == "COMMON")
        return "bss"
    return ""
}
function group(f,   g) {
    if (index(f, core "(")) {
        g = f; sub(/.*\(/, "", g); sub(/\)$/, "", g)
        return "core " g
    }
    if (f ~ /libm\.a\(/) return "libm"
    if (f ~ /libc(_nano)?\.a\(/) return "libc"
    if (f ~ /libgcc\.a\(/) return "libgcc"
    if (f ~ /libnosys\.a\(/) return "libnosys"
    g = f; sub(/.*\//, "", g)
    return g
}
# "Archive member included to satisfy reference by file (symbol)": a member
# on one line, what referenced it (and the symbol) on the next.
/^Archive member included/ { a = 1; next }
a && /^Discarded input sections/ { a = 0 }
a && /^[^ ]/ { member = $1; next }
a && /^ +[^ ]/ && member != "" {
    by[member] = $1
    if ($2 ~ /^\((_malloc_r|malloc)\)$/) heap = member
    member = ""
    next
}
/^Linker script and memory map/ { m = 1; next }
!m || /^[^ ]/ { next }
{
    if ($1 ~ /^\./ || $1 == "COMMON") {
        sec = $1
        if (NF < 4 || $2 !~ /^0x/ || $3 !~ /^0x/) next
        size = $3; file = $4
    } else if ($1 ~ /^0x/ && $2 ~ /^0x/ && NF >= 3) {
        size = $2; file = $3
    } else {
        next
    }
    k = kind(sec)
    if (k == "") next
    g = group(file)
    if (!(g in seen)) { seen[g] = 1; order[++n] = g }
    sum[g, k] += hex(size)
}
END {
    printf "%-22s %7s %7s %7s\n", "part", ".text", ".data", ".bss"
    for (i = 1; i <= n; i++) {
        g = order[i]
        if (g !~ /^core /) continue
        printf "  %-20s %7d %7d %7d\n", substr(g, 6), sum[g, "text"], sum[g, "data"], sum[g, "bss"]
        ct += sum[g, "text"]; cd += sum[g, "data"]; cb += sum[g, "bss"]
    }
    printf "%-22s %7d %7d %7d   (%.1f KiB of .text)\n", "core total", ct, cd, cb, ct / 1024
    for (i = 1; i <= n; i++) {
        g = order[i]
        if (g ~ /^core /) continue
        if (sum[g, "text"] + sum[g, "data"] + sum[g, "bss"] == 0) continue
        printf "%-22s %7d %7d %7d\n", g, sum[g, "text"], sum[g, "data"], sum[g, "bss"]
    }
    if (heap == "") {
        print "heap: none linked"
    } else {
        chain = short(heap)
        for (f = by[heap]; f != ""; f = by[f]) {
            chain = chain " <- " short(f)
            if (!(f in by)) break
        }
        print "heap: malloc is linked: " chain
    }
}
function short(f) { sub(/.*\//, "", f); return f }
' "$map"
