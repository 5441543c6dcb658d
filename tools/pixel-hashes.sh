#!/bin/sh
# pixel-hashes.sh [SCANLIT] — one line per render: scene, options, and the
# md5 of the image's bytes.  Two builds drew the same pixels when their
# outputs are equal (diff them); refactors use it:
#   sh tools/pixel-hashes.sh old/scanlit > a; sh tools/pixel-hashes.sh > b; diff a b
# Covers the canonical scene, the torus, the teapot, the OpenGL feature
# scenes and every stress scene (the gallery's), under every shading method,
# both lighting models, affine interpolation, a band-sensitive odd size,
# two-sided, separate specular and no culling.
set -u
S=${1:-build/scanlit}
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
methods=$("$S" bench --list-methods)
one() { # scene, then options
    sc=$1; shift
    if "$S" render "$sc" "$@" -o "$t/x.ppm" >/dev/null 2>"$t/err"; then
        h=$(md5sum < "$t/x.ppm" | cut -c1-32)
    else
        h="failed: $(head -c 120 "$t/err")"
    fi
    echo "$sc $* $h"
}
for sc in models/sphere.scene models/torus.scene models/teapot.scene models/three-lights.scene \
          models/gl/*.scene models/stress/*.scene; do
    for m in $methods; do
        one "$sc" --shading "$m" --size 160x120
        one "$sc" --shading "$m" --size 160x120 --lighting gl
    done
done
for m in $methods; do
    one models/sphere.scene --shading "$m" --tess 128
    one models/sphere.scene --shading "$m" --tess 24 --specular halfway --viewer infinite --size 97x61
    one models/sphere.scene --shading "$m" --tess 12 --interp affine --cull none --two-sided on
    one models/torus.scene --shading "$m" --separate-specular on --lighting gl --size 131x77
done
