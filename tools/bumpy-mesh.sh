#!/bin/sh
# bumpy-mesh.sh N > FILE.obj — a closed, bumpy sphere as an OBJ of
# 4N(N-1) triangles (N stacks x 2N slices, radius 1 + 0.08 sin 7u sin 5v),
# no normals (scanlit computes them from the faces, crease 60): a large
# real-looking mesh for the bench (N 128: 65 024 triangles).
set -eu
n=${1:-128}
awk -v n="$n" 'BEGIN {
    pi = 3.14159265358979;
    print "# bumpy sphere, " n " stacks";
    print "v 0 1 0";
    for (i = 1; i < n; i++)
        for (j = 0; j < 2 * n; j++) {
            t = pi * i / n; p = 2 * pi * j / (2 * n);
            r = 1 + 0.08 * sin(7 * p) * sin(5 * t);
            printf "v %.6f %.6f %.6f\n", r * sin(t) * cos(p), r * cos(t), -r * sin(t) * sin(p);
        }
    print "v 0 -1 0";
    m = 2 * n; last = 2 + (n - 1) * m;
    for (j = 0; j < m; j++)
        printf "f 1 %d %d\n", 2 + j, 2 + (j + 1) % m;
    for (i = 0; i < n - 2; i++)
        for (j = 0; j < m; j++) {
            a = 2 + i * m + j; b = 2 + i * m + (j + 1) % m;
            printf "f %d %d %d\nf %d %d %d\n", a, a + m, b + m, a, b + m, b;
        }
    for (j = 0; j < m; j++)
        printf "f %d %d %d\n", last, 2 + (n - 2) * m + (j + 1) % m, 2 + (n - 2) * m + j;
}'
