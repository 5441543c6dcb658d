#!/bin/sh
# check-options.sh [BUILD_ROOT [OPTION...]] — the build-time options of
# README.md ("Build-time options") against the sources, and each one built.
#
# 1. Every configuration macro the library's sources test (#ifndef SL_X,
#    #ifdef SL_X, defined(SL_X) under src/ and include/) has a row in the
#    README's table, and every row names a macro the sources test.
# 2. For each row (or only the OPTIONs named), the library is compiled at
#    -O0 in BUILD_ROOT/<option> (default out/test-tmp/options) with the
#    row's last column: -D flags go to CFLAGS, anything else (NO_PNG=1) to
#    make.  Prints one line an option; fails when any does not compile.
set -u
root=${1:-out/test-tmp/options}
[ $# -gt 0 ] && shift
readme=README.md
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
# The table's rows: "| `SL_X` | default | values | cost | `how it is built` |"
sed -n '/^## Build-time options/,/^## /p' "$readme" | grep -E '^\| `SL_[A-Z0-9_]+`' > "$t/rows"
sed -E 's/^\| `(SL_[A-Z0-9_]+)`.*/\1/' "$t/rows" | sort -u > "$t/listed"
# Directives only (a GLSL string's "#ifdef SL_FACE" is not one), and not
# SL_GL_WANT_OSMESA, which osmesa.c defines to ask gl_headers.h for the
# context API.
grep -rhE '^[[:space:]]*#[[:space:]]*(ifn?def|if|elif)[[:space:]]' src include |
    grep -oE '(ifn?def[[:space:]]+|defined[[:space:]]*\(?[[:space:]]*)SL_[A-Z0-9_]+' |
    grep -oE 'SL_[A-Z0-9_]+' | grep -vx 'SL_GL_WANT_OSMESA' | sort -u > "$t/used"
status=0
missing=$(comm -23 "$t/used" "$t/listed")
extra=$(comm -13 "$t/used" "$t/listed")
if [ -n "$missing" ]; then
    echo "configuration macros the sources test but README.md does not list:"; echo "$missing"; status=1
fi
if [ -n "$extra" ]; then
    echo "README.md lists options the sources never test:"; echo "$extra"; status=1
fi
while IFS= read -r row; do
    name=$(printf '%s\n' "$row" | sed -E 's/^\| `(SL_[A-Z0-9_]+)`.*/\1/')
    if [ $# -gt 0 ]; then
        case " $* " in *" $name "*) ;; *) continue ;; esac
    fi
    how=$(printf '%s\n' "$row" | sed -E 's/.*\| *`([^`]*)` *\| *$/\1/')
    cflags="-O0"; args=""
    for w in $how; do
        case $w in -D*) cflags="$cflags $w" ;; *) args="$args $w" ;; esac
    done
    dir=$root/$name
    rm -rf "$dir"
    # shellcheck disable=SC2086
    if make --no-print-directory -j2 BUILD="$dir" CFLAGS="$cflags" $args lib >"$t/log" 2>&1; then
        echo "$name: $how: the library builds"
        rm -rf "$dir"
    else
        echo "$name: $how: the library does not build:"; grep -m 5 -E 'error:|Error [0-9]' "$t/log"
        status=1
    fi
done < "$t/rows"
exit $status
