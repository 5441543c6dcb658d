/* test_obj.c — the OBJ loader (src/io/obj.c, src/io/obj_build.c) on good input:
 * every statement and corner form, negative indices, fan triangulation,
 * generated normals (smoothing groups, crease angle, angle weighting),
 * vertex sharing, usemtl, and the shipped models.  Bad input:
 * tests/test_obj_errors.c; the MTL reader: tests/test_mtl.c.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "scanlit/mesh.h"
#include "obj_fixture.h"

static const char cube_v[] =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
    "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
static const char cube_f[] =
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

static void test_triangle(void **state)
{
    sl_mesh m;
    (void)state;
    load_ok(&m, "tri.obj", "v 0 0 0\nv 2 0 0\nv 0 3 0\nf 1 2 3\n", 30.0f);
    assert_int_equal(m.nverts, 3);
    assert_int_equal(m.ntris, 1);
    assert_true(m.owned);
    assert_null(m.tri_material); /* no usemtl: the draw call's material */
    assert_null(m.materials);
    assert_true(near3(tpos(&m, 0, 1), sl_v3(2, 0, 0), 0.0f + 1e-7f));
    assert_true(near3(tpos(&m, 0, 2), sl_v3(0, 3, 0), 1e-7f));
    assert_true(near3(tnrm(&m, 0, 0), sl_v3(0, 0, 1), 1e-6f));
    assert_true(near3(tnrm(&m, 0, 2), sl_v3(0, 0, 1), 1e-6f));
    sl_mesh_release(&m);
}

static void test_corner_forms(void **state)
{
    sl_mesh m;
    (void)state;
    load_ok(&m, "forms.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
            "vt 0 0\nvt 1 0\nvt 1 1 0\nvt 0.5\n"
            "vn 0 0 2\nvn 3 0 0\n"
            "f 1/1 2/2 3/3\n"          /* v/vt: generated normal */
            "f 1//2 3//2 4//2\n"       /* v//vn: given, normalized */
            "f 1/4/1 2/1/1 4/2/1\n",   /* v/vt/vn */
            30.0f);
    assert_int_equal(m.ntris, 3);
    assert_true(near3(tnrm(&m, 0, 1), sl_v3(0, 0, 1), 1e-6f));
    assert_true(near3(tnrm(&m, 1, 0), sl_v3(1, 0, 0), 1e-7f)); /* (3,0,0) normalized */
    assert_true(near3(tnrm(&m, 2, 2), sl_v3(0, 0, 1), 1e-7f));
    assert_true(near3(tpos(&m, 1, 2), sl_v3(0, 1, 0), 1e-7f));
    assert_true(near3(tpos(&m, 2, 2), sl_v3(0, 1, 0), 1e-7f));
    /* face 1: p1 p2 p3 with +z; face 2: p1 p3 p4 with +x; face 3 reuses
     * (p1,+z) and (p2,+z), the given vn equal to the generated normal: no
     * material has a map, so vt splits no vertex and uv is not kept */
    assert_int_equal(m.nverts, 7);
    assert_null(m.uv);
    sl_mesh_release(&m);
}

/* With a texture map the same file keeps its vt: face 3's corners have
 * other vt than face 1's, so they are vertices of their own. */
static void test_corner_uv_with_a_map(void **state)
{
    static const char px[] = "P6\n1 1\n255\n\x80\x80\x80";
    sl_mesh m;
    (void)state;
    write_bytes("t.ppm", px, sizeof px - 1);
    write_text("uv.mtl", "newmtl t\nmap_Kd t.ppm\n");
    load_ok(&m, "uv.obj",
            "mtllib uv.mtl\nusemtl t\n"
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
            "vt 0 0\nvt 1 0\nvt 1 1 0\nvt 0.5\n"
            "vn 0 0 2\nvn 3 0 0\n"
            "f 1/1 2/2 3/3\n"
            "f 1//2 3//2 4//2\n"
            "f 1/4/1 2/1/1 4/2/1\n",
            30.0f);
    assert_int_equal(m.nverts, 9);
    assert_non_null(m.uv);
    assert_int_equal(m.ntextures, 1);
    assert_true(m.uv[2 * m.tri[2]] == 1.0f && m.uv[2 * m.tri[2] + 1] == 1.0f); /* vt 1 1 0 */
    assert_true(m.uv[2 * m.tri[6]] == 0.5f && m.uv[2 * m.tri[6] + 1] == 0.0f); /* vt 0.5 */
    assert_true(m.uv[2 * m.tri[3]] == 0.0f && m.uv[2 * m.tri[3] + 1] == 0.0f); /* no vt */
    sl_mesh_release(&m);
}

static void test_negative_indices(void **state)
{
    sl_mesh m;
    (void)state;
    load_ok(&m, "neg.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
            "v 5 0 0\nv 6 0 0\nv 5 1 0\nf -3 -2 -1\n"
            "vn 0 0 1\nf -6//-1 -5//-1 -4//-1\n",
            30.0f);
    assert_int_equal(m.ntris, 3);
    assert_true(near3(tpos(&m, 0, 0), sl_v3(0, 0, 0), 1e-7f));
    assert_true(near3(tpos(&m, 1, 0), sl_v3(5, 0, 0), 1e-7f));
    assert_true(near3(tpos(&m, 1, 2), sl_v3(5, 1, 0), 1e-7f));
    assert_true(near3(tpos(&m, 2, 1), sl_v3(1, 0, 0), 1e-7f));
    sl_mesh_release(&m);
}

static void test_pentagon_fan(void **state)
{
    char text[512];
    size_t n = 0;
    sl_mesh m;
    int i, t;
    double area = 0.0;
    (void)state;
    for (i = 0; i < 5; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "v %.9f %.9f 0\n",
                              cos(2 * SL_PI * i / 5), sin(2 * SL_PI * i / 5));
    snprintf(text + n, sizeof text - n, "f 1 2 3 4 5\n");
    load_ok(&m, "pentagon.obj", text, 30.0f);
    assert_int_equal(m.ntris, 3);
    assert_int_equal(m.nverts, 5);
    for (t = 0; t < 3; t++) {
        sl_vec3 a = tpos(&m, t, 0), b = tpos(&m, t, 1), c = tpos(&m, t, 2);
        /* fan from the first corner: (1, t+2, t+3) */
        assert_true(near3(a, sl_v3(1, 0, 0), 1e-6f));
        assert_true(near3(b, sl_v3((float)cos(2 * SL_PI * (t + 1) / 5),
                                   (float)sin(2 * SL_PI * (t + 1) / 5), 0), 1e-6f));
        assert_true(near3(c, sl_v3((float)cos(2 * SL_PI * (t + 2) / 5),
                                   (float)sin(2 * SL_PI * (t + 2) / 5), 0), 1e-6f));
        area += 0.5 * sl_v3_cross(sl_v3_sub(b, a), sl_v3_sub(c, a)).z;
    }
    assert_true(fabs(area - 2.5 * sin(2 * SL_PI / 5)) < 1e-5);
    for (i = 0; i < m.nverts; i++)
        assert_true(near3(m.nrm[i], sl_v3(0, 0, 1), 1e-6f));
    sl_mesh_release(&m);
}

static void check_flat(const sl_mesh *m)
{
    int t, k;
    for (t = 0; t < m->ntris; t++)
        for (k = 0; k < 3; k++)
            assert_true(near3(tnrm(m, t, k), face_normal(m, t), 1e-6f));
}

static void test_cube_crease(void **state)
{
    char text[600];
    sl_mesh m;
    int i;
    (void)state;
    snprintf(text, sizeof text, "%ss 1\n%s", cube_v, cube_f);
    load_ok(&m, "cube30.obj", text, 30.0f);
    assert_int_equal(m.ntris, 12);
    assert_int_equal(m.nverts, 24); /* 90-degree edges stay sharp */
    check_flat(&m);
    sl_mesh_release(&m);
    load_ok(&m, "cube100.obj", text, 100.0f);
    assert_int_equal(m.nverts, 8);  /* every corner averaged */
    for (i = 0; i < m.nverts; i++)  /* angle-weighted: the diagonal */
        assert_true(near3(m.nrm[i], sl_v3_normalize(m.pos[i]), 1e-6f));
    sl_mesh_release(&m);
    /* no `s` at all: the default group behaves like s 1 */
    snprintf(text, sizeof text, "%s%s", cube_v, cube_f);
    load_ok(&m, "cube_nos.obj", text, 100.0f);
    assert_int_equal(m.nverts, 8);
    sl_mesh_release(&m);
    /* s off and s 0 are flat whatever the crease angle */
    snprintf(text, sizeof text, "%ss off\n%s", cube_v, cube_f);
    load_ok(&m, "cube_off.obj", text, 180.0f);
    assert_int_equal(m.nverts, 24);
    check_flat(&m);
    sl_mesh_release(&m);
    snprintf(text, sizeof text, "%ss 0\n%s", cube_v, cube_f);
    load_ok(&m, "cube_s0.obj", text, 180.0f);
    assert_int_equal(m.nverts, 24);
    sl_mesh_release(&m);
}

/* Two triangles hinged along the x axis, each tilted 10 degrees from +z. */
static void hinge(char *text, size_t size, const char *g1, const char *g2)
{
    double s = sin(10 * SL_PI / 180), c = cos(10 * SL_PI / 180);
    snprintf(text, size,
             "v 0 0 0\nv 1 0 0\nv 0.5 %.9f %.9f\nv 0.5 %.9f %.9f\n"
             "%s\nf 1 2 3\n%s\nf 2 1 4\n", c, -s, -c, -s, g1, g2);
}

static void test_smoothing_groups(void **state)
{
    char text[400];
    sl_mesh m;
    int t, k;
    (void)state;
    hinge(text, sizeof text, "s 1", "s 1");
    load_ok(&m, "hinge_same.obj", text, 30.0f);
    assert_int_equal(m.nverts, 4); /* shared edge: one normal, +z by symmetry */
    for (t = 0; t < 2; t++)
        for (k = 0; k < 3; k++) {
            sl_vec3 p = tpos(&m, t, k), n = tnrm(&m, t, k);
            if (p.y == 0.0f)
                assert_true(near3(n, sl_v3(0, 0, 1), 1e-6f));
            else
                assert_true(near3(n, face_normal(&m, t), 1e-6f));
        }
    sl_mesh_release(&m);
    load_ok(&m, "hinge_crease.obj", text, 15.0f); /* 20 degrees apart > 15 */
    assert_int_equal(m.nverts, 6);
    check_flat(&m);
    sl_mesh_release(&m);
    hinge(text, sizeof text, "s 1", "s 2");
    load_ok(&m, "hinge_groups.obj", text, 30.0f);
    assert_int_equal(m.nverts, 6);
    check_flat(&m);
    sl_mesh_release(&m);
    hinge(text, sizeof text, "s 3", "s off");
    load_ok(&m, "hinge_off.obj", text, 30.0f);
    assert_int_equal(m.nverts, 6);
    sl_mesh_release(&m);
}

/* At the origin face A has a 90-degree corner, face B a 30-degree one. */
static void test_angle_weighting(void **state)
{
    sl_mesh m;
    sl_vec3 na = sl_v3(0, 0, 1), nb, want = sl_v3(0, 0, 0);
    double a30 = 30 * SL_PI / 180;
    int t, k, seen = 0;
    char text[300];
    (void)state;
    /* B: in the plane tilted 40 degrees about the x axis, corner 30 degrees */
    {
        double c40 = cos(40 * SL_PI / 180), s40 = sin(40 * SL_PI / 180);
        double ux = cos(a30), uy = -sin(a30) * c40, uz = -sin(a30) * s40;
        snprintf(text, sizeof text,
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv %.9f %.9f %.9f\nf 1 2 3\nf 1 4 2\n", ux, uy, uz);
        nb = sl_v3_normalize(sl_v3_cross(sl_v3((float)ux, (float)uy, (float)uz), sl_v3(1, 0, 0)));
    }
    want = sl_v3_normalize(sl_v3_add(sl_v3_scale(na, (float)(SL_PI / 2)),
                                     sl_v3_scale(nb, (float)a30)));
    load_ok(&m, "angles.obj", text, 60.0f);
    for (t = 0; t < m.ntris; t++)
        for (k = 0; k < 3; k++)
            if (sl_v3_length(tpos(&m, t, k)) == 0.0f) {
                assert_true(near3(tnrm(&m, t, k), want, 1e-5f));
                seen++;
            }
    assert_int_equal(seen, 2);
    sl_mesh_release(&m);
}

/* A cone of n triangles around an apex: smooth there up to 1024 corners. */
static void cone(sl_mesh *m, int n)
{
    char *t = malloc((size_t)n * 80 + 64);
    size_t len = 0;
    int i;
    assert_non_null(t);
    len += (size_t)sprintf(t, "v 0 1 0\n");
    for (i = 0; i < n; i++)
        len += (size_t)sprintf(t + len, "v %.9f 0 %.9f\n", sin(2 * SL_PI * i / n),
                               cos(2 * SL_PI * i / n));
    for (i = 0; i < n; i++)
        len += (size_t)sprintf(t + len, "f 1 %d %d\n", 2 + i, 2 + (i + 1) % n);
    load_ok(m, "cone.obj", t, 180.0f);
    free(t);
}

static void test_high_valence(void **state)
{
    sl_mesh m;
    int t, apex;
    (void)state;
    cone(&m, 64);
    for (t = 0, apex = 0; t < m.ntris; t++)
        if (tpos(&m, t, 0).y == 1.0f) {
            assert_true(near3(tnrm(&m, t, 0), sl_v3(0, 1, 0), 1e-5f));
            apex++;
        }
    assert_int_equal(apex, 64);
    sl_mesh_release(&m);
    cone(&m, 1025);
    for (t = 0; t < m.ntris; t++)
        assert_true(near3(tnrm(&m, t, 0), face_normal_d(&m, t), 1e-6f));
    sl_mesh_release(&m);
}

static void test_materials(void **state)
{
    sl_mesh m;
    sl_material def = sl_material_default();
    (void)state;
    write_text("mats.mtl",
               "# two materials\n"
               "newmtl red\nKa 0.1\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 20\nillum 2\nd 1\n"
               "map_Kd red.png\nNi 1.45\n\n"
               "newmtl glow\r\nKe 0 1 0\r\nKd 0 0 1\r\n");
    load_ok(&m, "mats.obj",
            "mtllib mats.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
            "f 1 2 3\nusemtl glow\nf 1 2 3\nusemtl red\nf 1 2 3\nf 1 2 3 3\n",
            30.0f);
    assert_int_equal(m.ntris, 5);
    assert_int_equal(m.nmaterials, 3);
    assert_non_null(m.tri_material);
    assert_int_equal(m.tri_material[0], 0);
    assert_int_equal(m.tri_material[1], 2);
    assert_int_equal(m.tri_material[2], 1);
    assert_int_equal(m.tri_material[3], 1);
    assert_int_equal(m.tri_material[4], 1);
    assert_true(near3(m.materials[0].kd, def.kd, 0.0f + 1e-9f));
    assert_string_equal(m.materials[1].name, "red");
    assert_true(near3(m.materials[1].ka, sl_v3(0.1f, 0.1f, 0.1f), 1e-7f));
    assert_true(near3(m.materials[1].kd, sl_v3(1, 0, 0), 1e-7f));
    assert_true(near3(m.materials[1].ks, sl_v3(0.5f, 0.5f, 0.5f), 1e-7f));
    assert_true(m.materials[1].n == 20.0f);
    assert_true(near3(m.materials[1].ke, def.ke, 1e-9f));
    assert_string_equal(m.materials[2].name, "glow");
    assert_true(near3(m.materials[2].ke, sl_v3(0, 1, 0), 1e-7f));
    assert_true(near3(m.materials[2].ka, def.ka, 1e-9f)); /* defaults where unset */
    assert_true(m.materials[2].n == def.n);
    sl_mesh_release(&m);
}

static void test_mtllib_without_usemtl(void **state)
{
    sl_mesh m;
    (void)state;
    write_text("lib_a.mtl", "newmtl a\nKd 1 0 0\n");
    write_text("lib_b.mtl", "newmtl b\nKd 0 1 0\n");
    load_ok(&m, "lib_only.obj", "mtllib lib_a.mtl lib_b.mtl\n" V3 "f 1 2 3\n", 30.0f);
    assert_null(m.tri_material);          /* the draw call's material applies */
    assert_int_equal(m.nmaterials, 3);    /* default, a, b: kept for the caller */
    assert_string_equal(m.materials[2].name, "b");
    sl_mesh_release(&m);
    load_ok(&m, "lib_two.obj", "mtllib lib_a.mtl lib_b.mtl\n" V3 "usemtl b\nf 1 2 3\n", 30.0f);
    assert_non_null(m.tri_material);
    assert_int_equal(m.tri_material[0], 2);
    assert_true(near3(m.materials[m.tri_material[0]].kd, sl_v3(0, 1, 0), 1e-7f));
    sl_mesh_release(&m);
}

/* A file named again, on one line or another, by another path or through
 * a link, is read once: its materials count once towards the 65535, and
 * of two materials of one name usemtl finds the first. */
static void test_mtllib_read_once(void **state)
{
    const int n = 40000;
    char *mtl = malloc((size_t)n * 24 + 64);
    size_t len = 0;
    sl_mesh m;
    int i;
    (void)state;
    assert_non_null(mtl);
    len += (size_t)sprintf(mtl, "newmtl twice\nKd 1 0 0\n");
    for (i = 0; i < n; i++)
        len += (size_t)sprintf(mtl + len, "newmtl m%d\n", i);
    len += (size_t)sprintf(mtl + len, "newmtl twice\nKd 0 0 1\n");
    write_bytes("big.mtl", mtl, len);
    unlink(tmp_path("big_link.mtl"));
    assert_int_equal(symlink("big.mtl", tmp_path("big_link.mtl")), 0);
    load_ok(&m, "again.obj",
            "mtllib big.mtl big.mtl ./big.mtl\nmtllib big_link.mtl\n" V3
            "usemtl m39999\nf 1 2 3\nmtllib big.mtl\nusemtl twice\nf 1 2 3\n",
            30.0f);
    assert_int_equal(m.nmaterials, n + 3);
    assert_string_equal(m.materials[m.tri_material[0]].name, "m39999");
    assert_int_equal(m.tri_material[1], 1);
    assert_true(near3(m.materials[1].kd, sl_v3(1, 0, 0), 1e-7f));
    sl_mesh_release(&m);
    free(mtl);
}

static void test_syntax_tolerance(void **state)
{
    sl_mesh m;
    (void)state;
    load_ok(&m, "tolerant.obj",
            "# comment\r\n\r\n   \t\n"
            "o thing\r\ng a b\nvp 0.5 0.5\n"
            "v\t0 0 0 # trailing comment\r\nv 1 0 0 1\r\nv 0 1 0 0.5 0.5 0.5\r\n"
            "vt 0 0\nf 1 2 3 #x\n"
            "s 7\nf  1   2   3  \r\n"
            "v 0 0 1",   /* last line without its end */
            30.0f);
    assert_int_equal(m.ntris, 2);
    assert_true(near3(tpos(&m, 1, 2), sl_v3(0, 1, 0), 1e-7f));
    sl_mesh_release(&m);
}

static void test_welding(void **state)
{
    sl_mesh m;
    (void)state;
    /* a quad as two triangles with one vn: 4 vertices */
    load_ok(&m, "weld.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                            "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n", 30.0f);
    assert_int_equal(m.nverts, 4);
    sl_mesh_release(&m);
    /* the same positions, different normals on the second face: 6 */
    load_ok(&m, "weld2.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 1\n"
                             "f 1//1 2//1 3//1\nf 1//2 3//2 4//2\n", 30.0f);
    assert_int_equal(m.nverts, 6);
    sl_mesh_release(&m);
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Edges welded by position: counts edges used once (open), and fails on an
 * edge used twice the same way or by more than two triangles. */
static int open_edges(const sl_mesh *m)
{
    size_t n = 3 * (size_t)m->ntris, i, j;
    uint64_t *e = malloc(n * sizeof *e);
    uint32_t *w = malloc((size_t)m->nverts * sizeof *w);
    int open = 0;
    assert_non_null(e);
    assert_non_null(w);
    for (i = 0; i < (size_t)m->nverts; i++) {
        for (j = 0; j < i; j++)
            if (memcmp(&m->pos[j], &m->pos[i], sizeof m->pos[i]) == 0)
                break;
        w[i] = (uint32_t)j;
    }
    for (i = 0; i < n; i++)
        e[i] = ((uint64_t)w[m->tri[i]] << 32) | w[m->tri[i - i % 3 + (i % 3 + 1) % 3]];
    qsort(e, n, sizeof *e, cmp_u64);
    for (i = 0; i < n; i++) {
        uint64_t rev = (e[i] << 32) | (e[i] >> 32);
        assert_false(i + 1 < n && e[i + 1] == e[i]);
        if (!bsearch(&rev, e, n, sizeof *e, cmp_u64))
            open++;
    }
    free(e);
    free(w);
    return open;
}

static double volume(const sl_mesh *m)
{
    double v = 0.0;
    int t;
    for (t = 0; t < m->ntris; t++)
        v += (double)sl_v3_dot(tpos(m, t, 0), sl_v3_cross(tpos(m, t, 1), tpos(m, t, 2))) / 6.0;
    return v;
}

static void test_model_cube(void **state)
{
    sl_mesh m;
    sl_error err;
    (void)state;
    assert_int_equal(sl_mesh_load_obj(&m, "models/cube.obj", 180.0f, &err), SL_OK);
    assert_int_equal(m.ntris, 12);
    assert_int_equal(m.nverts, 24); /* s off: flat even at 180 degrees */
    check_flat(&m);
    assert_int_equal(open_edges(&m), 0);
    assert_true(volume(&m) > 0.0);
    sl_mesh_release(&m);
}

static int count_lines(const char *text, const char *prefix)
{
    int n = 0;
    size_t len = strlen(prefix);
    const char *p = text;
    while (p && *p) {
        if (strncmp(p, prefix, len) == 0)
            n++;
        p = strchr(p, '\n');
        p = p ? p + 1 : NULL;
    }
    return n;
}

static void test_model_teapot(void **state)
{
    sl_mesh m, flat;
    sl_error err;
    long size = 0;
    char *text = tu_read_file("models/teapot.obj", &size);
    int i, t, nv, nf, open, bottom = 0;
    float rmax = 0.0f, ymin = 1e9f;
    (void)state;
    assert_non_null(text);
    assert_true(size < 300 * 1024);
    nv = count_lines(text, "v ");
    nf = count_lines(text, "f ");
    assert_int_equal(count_lines(text, "vn "), 0);
    free(text);
    assert_int_equal(sl_mesh_load_obj(&m, "models/teapot.obj", 60.0f, &err), SL_OK);
    assert_int_equal(m.ntris, nf);
    assert_true(m.nverts >= nv && m.nverts < 2 * nv); /* smooth: corners share vertices */
    for (i = 0; i < m.nverts; i++) {
        assert_true(fabsf(sl_v3_length(m.nrm[i]) - 1.0f) < 1e-5f);
        rmax = fmaxf(rmax, sl_v3_length(m.pos[i]));
        ymin = fminf(ymin, m.pos[i].y);
    }
    assert_true(rmax <= 1.0f + 1e-5f && rmax > 0.99f); /* fits the unit sphere */
    for (t = 0; t < m.ntris; t++) {
        sl_vec3 n = face_normal(&m, t);
        assert_true(sl_v3_length(n) > 0.5f);        /* no zero-area triangles */
        if (tpos(&m, t, 0).y == ymin || tpos(&m, t, 1).y == ymin || tpos(&m, t, 2).y == ymin) {
            assert_true(n.y < -0.9f);               /* the bottom faces down */
            bottom++;
        }
        for (i = 0; i < 3; i++) /* smoothed normals stay within the crease angle */
            assert_true(sl_v3_dot(n, tnrm(&m, t, i)) > 0.3f);
    }
    assert_true(bottom > 0);
    open = open_edges(&m);
    assert_true(open > 0 && open < 3 * m.ntris / 20); /* the lid gap, the spout and handle ends */
    assert_true(volume(&m) > 0.1);                   /* outward */
    assert_int_equal(sl_mesh_load_obj(&flat, "models/teapot.obj", 0.0f, &err), SL_OK);
    assert_true(flat.nverts > m.nverts);
    sl_mesh_release(&flat);
    sl_mesh_release(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triangle),
        cmocka_unit_test(test_corner_forms),
        cmocka_unit_test(test_corner_uv_with_a_map),
        cmocka_unit_test(test_negative_indices),
        cmocka_unit_test(test_pentagon_fan),
        cmocka_unit_test(test_cube_crease),
        cmocka_unit_test(test_smoothing_groups),
        cmocka_unit_test(test_angle_weighting),
        cmocka_unit_test(test_high_valence),
        cmocka_unit_test(test_materials),
        cmocka_unit_test(test_mtllib_without_usemtl),
        cmocka_unit_test(test_mtllib_read_once),
        cmocka_unit_test(test_syntax_tolerance),
        cmocka_unit_test(test_welding),
        cmocka_unit_test(test_model_cube),
        cmocka_unit_test(test_model_teapot),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
