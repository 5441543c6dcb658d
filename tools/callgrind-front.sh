#!/bin/sh
# callgrind-front.sh CLI SCENE DIR "TESS..." "METHODS..." — the speed front
# against llvmpipe in instructions per frame instead of milliseconds
# (make bench-callgrind-front; docs/bench.md).
#
# Each point is one frame under valgrind's callgrind, counted from its
# entry function: scanlit's sl_scene_render (clear and draws), OpenGL's
# sl_gl_probe_frame (clear, draw, glFinish, after two warm-up frames that
# compile llvmpipe's shaders), with LP_NUM_THREADS=0 so that llvmpipe
# rasterizes in the thread callgrind counts.  The RMSE against the analytic
# truth comes from the same probe.  Then, for each llvmpipe point, the
# scanlit point with the fewest instructions at the same or lower RMSE, and
# the least of those ratios.  Counts, unlike times, are the same on every
# run of the same binaries.
# callgrind-front.sh --front POINTS prints the front of a points file
# ("tess renderer method Ir rmse" lines) and measures nothing.
set -eu

front() {
awk '
$2 == "scanlit" { n++; ir[n] = $4; e[n] = $5; what[n] = $3 " tess " $1 }
$2 != "scanlit" { g++; gir[g] = $4; ge[g] = $5; r = $2; sub(/^osmesa-/, "", r); gwhat[g] = r " " $3 " tess " $1 }
END {
    least = 0
    for (i = 1; i <= g; i++) {
        best = 0
        for (k = 1; k <= n; k++)
            if (e[k] <= ge[i] && (best == 0 || ir[k] < ir[best]))
                best = k
        if (best == 0) {
            printf "front: %s: rmse %s; no scanlit point is as accurate\n", gwhat[i], ge[i]
            continue
        }
        r = gir[i] / ir[best]
        printf "front: %s: %.2f M instructions, rmse %s; scanlit %s: %.2f M, rmse %s; %.2fx\n",
               gwhat[i], gir[i] / 1e6, ge[i], what[best], ir[best] / 1e6, e[best], r
        if (least == 0 || r < least) { least = r; at = gwhat[i] }
    }
    if (least > 0)
        printf "front: the least instruction ratio at the same or lower RMSE is %.2fx (%s)\n", least, at
}' "$1"
}

if [ "$1" = "--front" ]; then
    front "$2"
    exit 0
fi
cli=$1 scene=$2 dir=$3 tess=$4 methods=$5
command -v valgrind >/dev/null 2>&1 || { echo "needs valgrind (apt-get install valgrind)" >&2; exit 1; }
mkdir -p "$dir"
points=$dir/points.txt
: > "$points"

probe() { # probe NAME TOGGLE TESS -> "tess renderer method Ir rmse" into $points
    f=$dir/$1-$3
    LP_NUM_THREADS=0 valgrind --tool=callgrind -q --toggle-collect="$2" \
        --callgrind-out-file="$f.out" "$cli" bench --callgrind-probe "$1" "$scene" --tess "$3" \
        > "$f.stats"
    ir=$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$f.out")
    r=$(sed -n 's/^renderer=//p' "$f.stats")
    m=$(sed -n 's/^method=//p' "$f.stats")
    e=$(sed -n 's/^rmse=//p' "$f.stats")
    [ -n "$ir" ] && [ -n "$e" ] || { echo "callgrind-front: no count or no rmse for $1 at $3 (see $f.stats)" >&2; exit 1; }
    echo "$3 $r $m $ir $e" >> "$points"
    printf '%5s %-16s %-14s %14s %9s\n' "$3" "$r" "$m" "$ir" "$e"
}

printf '%5s %-16s %-14s %14s %9s\n' tess renderer method Ir/frame rmse
for t in $tess; do
    for m in $methods; do
        probe "$m" sl_scene_render "$t"
    done
    probe gl-gouraud sl_gl_probe_frame "$t"
    probe gl-phong sl_gl_probe_frame "$t"
done

front "$points"
