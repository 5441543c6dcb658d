#!/bin/sh
# pipeline-counts.sh [SCANLIT] — callgrind instructions of one frame,
# counted from sl_scene_render, one thread: the canonical sphere with
# specular halfway / viewer infinite (Gouraud at 8, 32, 64 and 128 stacks,
# exact Phong and flat at 128), the scene's own Phong at 128, and the
# teapot's Gouraud frame; then Gouraud and Phong at 128 stacks on two
# threads, both threads' instructions and each one's.  SCANLIT_SIMD in the
# environment picks the loops.
set -eu
S=${1:-build/scanlit}
command -v valgrind >/dev/null || { echo "needs valgrind (apt-get install valgrind)"; exit 2; }
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
sed -e 's/^specular .*/specular halfway/' -e 's/^viewer .*/viewer infinite/' models/sphere.scene > "$t/hi.scene"
count() { # label, then the render's arguments
    l=$1; shift
    valgrind --tool=callgrind -q --toggle-collect=sl_scene_render --callgrind-out-file="$t/cg" \
        "$S" render "$@" --threads 1 -o "$t/x.ppm" >/dev/null 2>&1
    callgrind_annotate "$t/cg" 2>/dev/null | awk -v l="$l" '/PROGRAM TOTALS/ { gsub(",", "", $1); printf "%-28s %7.2f M\n", l, $1 / 1e6; exit }'
}
for n in 8 32 64 128; do count "gouraud, $n stacks" "$t/hi.scene" --shading gouraud --tess $n; done
count "phong, 128 stacks" "$t/hi.scene" --shading phong --tess 128
count "flat, 128 stacks" "$t/hi.scene" --shading flat --tess 128
count "phong reflect/local, 128" models/sphere.scene --shading phong --tess 128
count "teapot gouraud" models/teapot.scene --shading gouraud
# two threads: each thread's share (the caller's counted from
# sl_scene_render, the pool's from its worker loop, its waits included)
both() { # label, then the render's arguments
    l=$1; shift
    rm -f "$t"/cgs.*
    valgrind --tool=callgrind -q --separate-threads=yes --fair-sched=yes --toggle-collect=sl_scene_render \
        --toggle-collect=worker --callgrind-out-file="$t/cgs.%p" "$S" render "$@" --threads 2 -o "$t/x.ppm" >/dev/null 2>&1
    for f in "$t"/cgs.*-*; do
        callgrind_annotate "$f" 2>/dev/null | awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1; exit }'
    done | awk -v l="$l" '{ s += $1; p = p sprintf(" %.2f", $1 / 1e6) } END { printf "%-28s %7.2f M (threads:%s)\n", l, s / 1e6, p }'
}
both "gouraud, 128, 2 threads" "$t/hi.scene" --shading gouraud --tess 128
both "phong, 128, 2 threads" "$t/hi.scene" --shading phong --tess 128
