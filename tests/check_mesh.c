/* Unit tests of meshes (src/mesh.c, primitive.c, mesh_obj.c, mesh_ply.c).
 * Run from the project root: data files are read from tests/data, binary
 * PLY files are written to $BUILD/tests/tmp, models come from
 * ../shared/models when it exists. Expected values are worked by hand in
 * the comments. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "mem.h"
#include "mesh.h"
#include "testsuite.h"

#define TOL 1e-5f

/* $BUILD/tests/tmp, for the files the tests write. */
static char tmp[512];

/* ---- helpers ---- */

/* A mesh of nv positions and nf faces of the given sizes over idx. */
static void build(mesh *m, uint32_t nv, const float (*p)[3], uint32_t nf, const uint32_t *sizes,
                  const uint32_t *idx)
{
    uint32_t i, nc = 0;
    for (i = 0; i < nf; i++) nc += sizes[i];
    ck_assert_int_eq(mesh_alloc(m, nv, nf, nc, 0, 0), 0);
    for (i = 0; i < nv; i++) m->pos[i] = v3(p[i][0], p[i][1], p[i][2]);
    for (i = 0, nc = 0; i < nf; nc += sizes[i++]) m->face_start[i] = nc;
    memcpy(m->index, idx, nc * sizeof *idx);
}

/* The 8-vertex cube [-1, 1]^3: vertex i has x, y, z = +1 where bit 0, 1,
 * 2 of i is set. Each face listed counter-clockwise seen from outside
 * (Newell's sum worked out per face: +8 along its outward axis). */
static void shared_cube(mesh *m)
{
    static const uint32_t sizes[6] = {4, 4, 4, 4, 4, 4};
    static const uint32_t idx[24] = {1, 3, 7, 5, 0, 4, 6, 2, 2, 6, 7, 3,
                                     0, 1, 5, 4, 4, 5, 7, 6, 0, 2, 3, 1};
    float p[8][3];
    int i;
    for (i = 0; i < 8; i++) {
        p[i][0] = i & 1 ? 1.0f : -1.0f;
        p[i][1] = i & 2 ? 1.0f : -1.0f;
        p[i][2] = i & 4 ? 1.0f : -1.0f;
    }
    build(m, 8, (const float(*)[3])p, 6, sizes, idx);
}

/* a is (x, y, z) within tol; tol 0 asks for exact equality. */
static void assert_vec(vec3 a, float x, float y, float z, float tol)
{
    if (tol == 0) {
        ck_assert_float_eq(a.x, x);
        ck_assert_float_eq(a.y, y);
        ck_assert_float_eq(a.z, z);
        return;
    }
    ck_assert_float_eq_tol(a.x, x, tol);
    ck_assert_float_eq_tol(a.y, y, tol);
    ck_assert_float_eq_tol(a.z, z, tol);
}

static void load_ok(mesh *m, const char *path)
{
    sl_error err;
    memset(&err, 0, sizeof err);
    if (mesh_load_file(m, path, 1, &err) != 0)
        ck_abort_msg("%s:%d: %s", err.file, err.line, err.message);
    ck_assert_int_eq(mesh_validate(m, path, &err), 0);
}

/* Loading path fails at line with a message containing msg. */
static void load_fails(const char *path, int line, const char *msg)
{
    mesh m;
    sl_error err;
    memset(&err, 0, sizeof err);
    ck_assert_int_eq(mesh_load_file(&m, path, 1, &err), -1);
    ck_assert_ptr_null(m.pos);
    ck_assert_str_eq(err.file, path);
    ck_assert_int_eq(err.line, line);
    if (!strstr(err.message, msg)) ck_abort_msg("%s: message '%s' lacks '%s'", path, err.message, msg);
}

static uint32_t corners(const mesh *m, uint32_t f) { return mesh_first(m, f + 1) - mesh_first(m, f); }
static uint32_t corner(const mesh *m, uint32_t f, uint32_t k) { return m->index[mesh_first(m, f) + k]; }

/* ---- mesh.c ---- */

START_TEST(alloc_sets_counts)
{
    mesh m;
    ck_assert_int_eq(mesh_alloc(&m, 5, 2, 7, 1, 0), 0);
    ck_assert_uint_eq(m.nverts, 5);
    ck_assert_uint_eq(m.nfaces, 2);
    ck_assert_uint_eq(m.face_start[0], 0);
    ck_assert_uint_eq(m.face_start[2], 7);
    ck_assert_ptr_nonnull(m.nrm);
    ck_assert_ptr_null(m.uv);
    mesh_free(&m);
    ck_assert_ptr_null(m.pos);
}
END_TEST

START_TEST(pack_drops_face_start_of_triangles_alone)
{
    /* Two triangles lose face_start, their corners where they were; a
     * triangle and a quadrilateral keep it. */
    static const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    static const uint32_t tri[2] = {3, 3}, mixed[2] = {3, 4};
    static const uint32_t idx[7] = {0, 1, 2, 0, 2, 3, 1};
    mesh m;
    build(&m, 4, p, 2, tri, idx);
    mesh_pack(&m);
    ck_assert_ptr_null(m.face_start);
    ck_assert_uint_eq(corners(&m, 0), 3);
    ck_assert_uint_eq(corners(&m, 1), 3);
    ck_assert_uint_eq(corner(&m, 1, 2), 3);
    ck_assert_uint_eq(mesh_first(&m, m.nfaces), 6);
    mesh_free(&m);
    build(&m, 4, p, 2, mixed, idx);
    mesh_pack(&m);
    ck_assert_ptr_nonnull(m.face_start);
    ck_assert_uint_eq(corners(&m, 1), 4);
    mesh_free(&m);
}
END_TEST

START_TEST(validate_names_face_and_index)
{
    static const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    static const uint32_t sizes[2] = {3, 3}, idx[6] = {0, 1, 2, 0, 2, 5};
    mesh m;
    sl_error err;
    build(&m, 4, p, 2, sizes, idx);
    ck_assert_int_eq(mesh_validate(&m, "inline.json", &err), -1);
    ck_assert_str_eq(err.file, "inline.json");
    ck_assert_str_eq(err.message, "face 1: index 5 out of range (mesh has 4 vertices)");
    m.index[5] = 3;
    ck_assert_int_eq(mesh_validate(&m, "inline.json", &err), 0);
    mesh_free(&m);
}
END_TEST

START_TEST(validate_rejects_short_faces)
{
    static const float p[3][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    static const uint32_t sizes[2] = {3, 2}, idx[5] = {0, 1, 2, 0, 1};
    mesh m;
    sl_error err;
    build(&m, 3, p, 2, sizes, idx);
    ck_assert_int_eq(mesh_validate(&m, "f", &err), -1);
    ck_assert_str_eq(err.message, "face 1: 2 corners (a face needs at least 3)");
    mesh_free(&m);
}
END_TEST

START_TEST(validate_rejects_non_finite)
{
    static const float p[3][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    static const uint32_t sizes[1] = {3}, idx[3] = {0, 1, 2};
    mesh m;
    sl_error err;
    build(&m, 3, p, 1, sizes, idx);
    m.pos[2].y = INFINITY;
    ck_assert_int_eq(mesh_validate(&m, "f", &err), -1);
    ck_assert_str_eq(err.message, "vertex 2: position is not finite");
    m.pos[2].y = 1;
    m.uv = mem_calloc(3, sizeof *m.uv);
    m.uv[1].v = NAN;
    ck_assert_int_eq(mesh_validate(&m, "f", &err), -1);
    ck_assert_str_eq(err.message, "vertex 1: uv is not finite");
    mesh_free(&m);
}
END_TEST

START_TEST(face_normal_is_newell)
{
    /* triangle (0,0,0) (2,0,0) (0,3,0): area 3, so (0, 0, 6); the
     * pentagon of pentagon.obj counter-clockwise in XY: +Z, length twice
     * the area 5/2 * sin 72 = 2.377641, i.e. 4.755283; a quad far from
     * the origin keeps its exact (0, 0, 2). */
    static const float p[12][3] = {{0, 0, 0},       {2, 0, 0},        {0, 3, 0},
                                   {1, 0, 0},       {0.309017f, 0.951057f, 0},
                                   {-0.809017f, 0.587785f, 0}, {-0.809017f, -0.587785f, 0},
                                   {0.309017f, -0.951057f, 0}, {1e4f, 1e4f, 0},
                                   {1e4f + 1, 1e4f, 0}, {1e4f + 1, 1e4f + 1, 0}, {1e4f, 1e4f + 1, 0}};
    static const uint32_t sizes[3] = {3, 5, 4}, idx[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    mesh m;
    build(&m, 12, p, 3, sizes, idx);
    assert_vec(mesh_face_normal(&m, 0), 0, 0, 6, TOL);
    assert_vec(mesh_face_normal(&m, 1), 0, 0, 4.755283f, 1e-4f);
    assert_vec(mesh_face_normal(&m, 2), 0, 0, 2, TOL);
    mesh_free(&m);
}
END_TEST

/* Vertices 0 (0,0,0) and 1 (2,0,0) are shared by A = (0,1,2) with
 * 2 = (0,2,0), Newell (0,0,4), and B = (0,3,1) with 3 = (0,0,1), Newell
 * (0,2,0). Area weighting gives 0 and 1 the normal of (0,2,4):
 * (0, 0.4472136, 0.8944272); averaging unit normals would give 45 degrees. */
static void two_faces(mesh *m)
{
    static const float p[4][3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}};
    static const uint32_t sizes[2] = {3, 3}, idx[6] = {0, 1, 2, 0, 3, 1};
    build(m, 4, p, 2, sizes, idx);
}

START_TEST(normals_are_area_weighted)
{
    mesh m;
    two_faces(&m);
    ck_assert_int_eq(mesh_compute_normals(&m, 180, 1), 0);
    ck_assert_uint_eq(m.nverts, 4);
    assert_vec(m.nrm[0], 0, 0.4472136f, 0.8944272f, TOL);
    assert_vec(m.nrm[1], 0, 0.4472136f, 0.8944272f, TOL);
    assert_vec(m.nrm[2], 0, 0, 1, TOL);
    assert_vec(m.nrm[3], 0, 1, 0, TOL);
    mesh_free(&m);
}
END_TEST

START_TEST(normals_split_at_crease)
{
    /* the faces meet at 90 degrees: at 60 vertices 0 and 1 split, 6 in
     * all, each corner with its own face's normal and the same position */
    mesh m;
    uint32_t c;
    two_faces(&m);
    ck_assert_int_eq(mesh_compute_normals(&m, 60, 1), 0);
    ck_assert_uint_eq(m.nverts, 6);
    for (c = 0; c < 3; c++) assert_vec(m.nrm[corner(&m, 0, c)], 0, 0, 1, TOL);
    for (c = 0; c < 3; c++) assert_vec(m.nrm[corner(&m, 1, c)], 0, 1, 0, TOL);
    assert_vec(m.pos[corner(&m, 1, 0)], 0, 0, 0, 0);
    assert_vec(m.pos[corner(&m, 1, 2)], 2, 0, 0, 0);
    ck_assert_uint_eq(corner(&m, 0, 0), 0); /* the first group keeps the vertex */
    mesh_free(&m);
}
END_TEST

START_TEST(normals_cube_keeps_flat_faces_at_60)
{
    mesh m;
    uint32_t f, c;
    shared_cube(&m);
    ck_assert_int_eq(mesh_compute_normals(&m, 60, 1), 0);
    ck_assert_uint_eq(m.nverts, 24);
    for (f = 0; f < 6; f++) {
        vec3 n = v3_norm(mesh_face_normal(&m, f));
        for (c = 0; c < 4; c++) {
            vec3 v = m.nrm[corner(&m, f, c)];
            assert_vec(v, n.x, n.y, n.z, TOL);
            ck_assert_float_eq_tol(fabsf(v.x) + fabsf(v.y) + fabsf(v.z), 1, TOL);
        }
    }
    mesh_free(&m);
}
END_TEST

START_TEST(normals_cube_smooth_at_180)
{
    /* three equal faces at each corner: the diagonal (+-1,+-1,+-1)/sqrt 3 */
    mesh m;
    uint32_t v;
    const float d = 0.5773503f;
    shared_cube(&m);
    ck_assert_int_eq(mesh_compute_normals(&m, 180, 1), 0);
    ck_assert_uint_eq(m.nverts, 8);
    for (v = 0; v < 8; v++)
        assert_vec(m.nrm[v], d * m.pos[v].x, d * m.pos[v].y, d * m.pos[v].z, TOL);
    mesh_free(&m);
}
END_TEST

/* Apex 0 at (0,1,0) over a ring of 8 at radius 1, y = 0. A side's normal
 * is (m, d) / sqrt(1 + d^2) for m its mid direction and d = cos 22.5 =
 * 0.9238795: neighbours differ by acos((cos 45 + d^2)/(1 + d^2)) = 32.6
 * degrees, opposite sides by 94.5. */
static void fan(mesh *m)
{
    float p[9][3] = {{0, 1, 0}};
    uint32_t sizes[8], idx[24], j;
    for (j = 0; j < 8; j++) {
        p[1 + j][0] = (float)sin(SL_PI * j / 4);
        p[1 + j][2] = (float)cos(SL_PI * j / 4);
        sizes[j] = 3;
        idx[3 * j] = 1 + j, idx[3 * j + 1] = 1 + (j + 1) % 8, idx[3 * j + 2] = 0;
    }
    build(m, 9, (const float(*)[3])p, 8, sizes, idx);
}

START_TEST(normals_join_faces_through_neighbours)
{
    /* at 40 each side joins its neighbours, so the whole fan is one group
     * although opposite sides differ by more: no vertex splits, and the
     * apex normal is straight up */
    mesh m;
    fan(&m);
    ck_assert_int_eq(mesh_compute_normals(&m, 40, 1), 0);
    ck_assert_uint_eq(m.nverts, 9);
    assert_vec(m.nrm[0], 0, 1, 0, TOL);
    mesh_free(&m);
    /* at 20 every side is alone: 8 apex copies and 2 per ring vertex */
    fan(&m);
    ck_assert_int_eq(mesh_compute_normals(&m, 20, 1), 0);
    ck_assert_uint_eq(m.nverts, 24);
    mesh_free(&m);
}
END_TEST

START_TEST(normals_ignore_degenerate_faces)
{
    /* (0,1,3) is collinear: zero area. Vertex 3 has only it and keeps a
     * zero normal, never NaN; it splits nothing at any angle. */
    static const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
    static const uint32_t sizes[2] = {3, 3}, idx[6] = {0, 1, 2, 0, 1, 3};
    static const float angles[2] = {180, 30};
    mesh m;
    int a;
    for (a = 0; a < 2; a++) {
        build(&m, 4, p, 2, sizes, idx);
        ck_assert_int_eq(mesh_compute_normals(&m, angles[a], 1), 0);
        ck_assert_uint_eq(m.nverts, 4);
        assert_vec(m.nrm[0], 0, 0, 1, 0);
        assert_vec(m.nrm[1], 0, 0, 1, 0);
        assert_vec(m.nrm[3], 0, 0, 0, 0);
        mesh_free(&m);
    }
}
END_TEST

START_TEST(normals_split_keeps_uvs_and_existing_normals)
{
    mesh m;
    uint32_t f, c, v;
    shared_cube(&m);
    m.uv = mem_malloc(8 * sizeof *m.uv);
    for (v = 0; v < 8; v++) m.uv[v] = (vec2){(float)v, 10.0f + v};
    ck_assert_int_eq(mesh_compute_normals(&m, 45, 1), 0);
    /* every corner still sees the uv of the cube vertex at its position */
    for (f = 0; f < 6; f++)
        for (c = 0; c < 4; c++) {
            uint32_t i = corner(&m, f, c);
            vec3 p = m.pos[i];
            float orig = (p.x > 0) + 2 * (p.y > 0) + 4 * (p.z > 0);
            ck_assert_float_eq(m.uv[i].u, orig);
            ck_assert_float_eq(m.uv[i].v, 10 + orig);
        }
    /* a mesh that has normals keeps them */
    m.nrm[0] = v3(7, 7, 7);
    ck_assert_int_eq(mesh_compute_normals(&m, 45, 1), 0);
    assert_vec(m.nrm[0], 7, 7, 7, 0);
    mesh_free(&m);
}
END_TEST

/* ---- primitive.c ---- */

/* Normals unit; each face's Newell normal on the side of its vertex
 * normals (counter-clockwise seen from outside); for a shape around the
 * origin also away from it, and every vertex normal too. */
static void check_outward(const mesh *m, int convex)
{
    sl_error err;
    uint32_t f, v, c;
    ck_assert_int_eq(mesh_validate(m, "primitive", &err), 0);
    ck_assert_ptr_nonnull(m->nrm);
    ck_assert_ptr_nonnull(m->uv);
    for (v = 0; v < m->nverts; v++) {
        ck_assert_float_eq_tol(v3_len(m->nrm[v]), 1, TOL);
        if (convex) ck_assert(v3_dot(m->nrm[v], m->pos[v]) > 0);
    }
    for (f = 0; f < m->nfaces; f++) {
        vec3 n = mesh_face_normal(m, f), avg = {0, 0, 0}, centre = {0, 0, 0};
        for (c = 0; c < corners(m, f); c++) {
            avg = v3_add(avg, m->nrm[corner(m, f, c)]);
            centre = v3_add(centre, m->pos[corner(m, f, c)]);
        }
        ck_assert_msg(v3_dot(n, avg) > 0, "face %u turns inwards", f);
        if (convex) ck_assert_msg(v3_dot(n, centre) > 0, "face %u faces the centre", f);
    }
}

/* No face wraps around the texture: its u values span at most half. */
static void check_no_wrap(const mesh *m, uint32_t first_face, uint32_t nfaces)
{
    uint32_t f, c;
    for (f = first_face; f < first_face + nfaces; f++) {
        float lo = 10, hi = -10;
        for (c = 0; c < corners(m, f); c++) {
            float u = m->uv[corner(m, f, c)].u;
            lo = u < lo ? u : lo;
            hi = u > hi ? u : hi;
        }
        ck_assert_msg(hi - lo <= 0.5f, "face %u spans u %g .. %g", f, lo, hi);
    }
}

START_TEST(sphere_counts_and_orientation)
{
    /* 8 segments, 4 rings: 3 inner rings of 9 (seam repeated) + 8 per
     * pole = 43 vertices; 8 + 8 pole triangles and 2 bands of 8 quads */
    mesh m;
    uint32_t v, f, tris = 0;
    ck_assert_int_eq(mesh_sphere(&m, 2, 8, 4), 0);
    ck_assert_uint_eq(m.nverts, 43);
    ck_assert_uint_eq(m.nfaces, 32);
    for (f = 0; f < m.nfaces; f++) tris += corners(&m, f) == 3;
    ck_assert_uint_eq(tris, 16);
    for (v = 0; v < m.nverts; v++) {
        vec3 p = v3_scale(m.pos[v], 0.5f);
        assert_vec(m.nrm[v], p.x, p.y, p.z, TOL);
    }
    check_outward(&m, 1);
    check_no_wrap(&m, 0, m.nfaces);
    mesh_free(&m);
}
END_TEST

/* Number of distinct positions. */
static uint32_t distinct_positions(const mesh *m)
{
    uint32_t i, j, n = 0;
    for (i = 0; i < m->nverts; i++) {
        for (j = 0; j < i && memcmp(&m->pos[i], &m->pos[j], sizeof(vec3)) != 0; j++) continue;
        n += j == i;
    }
    return n;
}

START_TEST(icosphere_counts_and_orientation)
{
    /* the icosahedron: 12 points, 20 faces; each subdivision makes 4 of
     * every face and one point per edge: 2 levels give 320 faces and
     * 12 + 30 + 120 = 162 points; points lie on the sphere */
    static const int levels[2] = {0, 2};
    static const uint32_t faces[2] = {20, 320}, points[2] = {12, 162};
    mesh m;
    uint32_t v;
    int i;
    for (i = 0; i < 2; i++) {
        ck_assert_int_eq(mesh_icosphere(&m, 3, levels[i]), 0);
        ck_assert_uint_eq(m.nfaces, faces[i]);
        ck_assert_uint_eq(distinct_positions(&m), points[i]);
        for (v = 0; v < m.nverts; v++) ck_assert_float_eq_tol(v3_len(m.pos[v]), 3, 1e-5f * 3);
        check_outward(&m, 1);
        check_no_wrap(&m, 0, m.nfaces);
        mesh_free(&m);
    }
}
END_TEST

START_TEST(cube_has_flat_quads)
{
    mesh m;
    uint32_t f, c;
    ck_assert_int_eq(mesh_cube(&m, v3(2, 4, 6)), 0);
    ck_assert_uint_eq(m.nverts, 24);
    ck_assert_uint_eq(m.nfaces, 6);
    for (f = 0; f < 6; f++) {
        vec3 n = v3_norm(mesh_face_normal(&m, f));
        ck_assert_uint_eq(corners(&m, f), 4);
        ck_assert_float_eq_tol(fabsf(n.x) + fabsf(n.y) + fabsf(n.z), 1, TOL);
        for (c = 0; c < 4; c++) {
            vec3 p = m.pos[corner(&m, f, c)];
            assert_vec(m.nrm[corner(&m, f, c)], n.x, n.y, n.z, TOL);
            assert_vec(v3(fabsf(p.x), fabsf(p.y), fabsf(p.z)), 1, 2, 3, 0);
        }
    }
    check_outward(&m, 1);
    mesh_free(&m);
}
END_TEST

START_TEST(plane_counts_and_facing)
{
    /* 3 x 2 quads: 4 x 3 vertices over x in [-1, 1], z in [-2, 2] */
    mesh m;
    uint32_t v, f;
    ck_assert_int_eq(mesh_plane(&m, 2, 4, 3, 2), 0);
    ck_assert_uint_eq(m.nverts, 12);
    ck_assert_uint_eq(m.nfaces, 6);
    assert_vec(m.pos[0], -1, 0, -2, 0);
    assert_vec(m.pos[11], 1, 0, 2, 0);
    for (v = 0; v < 12; v++) assert_vec(m.nrm[v], 0, 1, 0, 0);
    for (f = 0; f < 6; f++) {
        vec3 n = mesh_face_normal(&m, f);
        /* each quad is 2/3 by 2: Newell (0, 2 * 4/3, 0) */
        assert_vec(n, 0, 8.0f / 3, 0, TOL);
    }
    check_outward(&m, 0);
    mesh_free(&m);
}
END_TEST

START_TEST(cylinder_and_cone_counts)
{
    /* 8 segments. Cylinder: 2 rings of 9 + 2 caps of 8 = 34 vertices,
     * 8 quads + 2 octagons; without caps 18 and 8. Cone: a base ring of 9,
     * 8 apex copies, a base of 8 = 25 vertices, 8 triangles + 1 octagon;
     * without caps 17 and 8. */
    mesh m;
    ck_assert_int_eq(mesh_cylinder(&m, 1, 2, 8, 1), 0);
    ck_assert_uint_eq(m.nverts, 34);
    ck_assert_uint_eq(m.nfaces, 10);
    ck_assert_uint_eq(corners(&m, 8), 8);
    check_outward(&m, 1);
    check_no_wrap(&m, 0, 8);
    mesh_free(&m);
    ck_assert_int_eq(mesh_cylinder(&m, 1, 2, 8, 0), 0);
    ck_assert_uint_eq(m.nverts, 18);
    ck_assert_uint_eq(m.nfaces, 8);
    mesh_free(&m);
    ck_assert_int_eq(mesh_cone(&m, 1, 2, 8, 1), 0);
    ck_assert_uint_eq(m.nverts, 25);
    ck_assert_uint_eq(m.nfaces, 9);
    /* apex on top; the side normal of radius 1, height 2: (2, 1)/sqrt 5 */
    assert_vec(m.pos[corner(&m, 0, 2)], 0, 1, 0, 0);
    assert_vec(m.nrm[0], 0, 0.4472136f, 0.8944272f, TOL);
    check_outward(&m, 1);
    check_no_wrap(&m, 0, 8);
    mesh_free(&m);
    ck_assert_int_eq(mesh_cone(&m, 1, 2, 8, 0), 0);
    ck_assert_uint_eq(m.nverts, 17);
    ck_assert_uint_eq(m.nfaces, 8);
    mesh_free(&m);
}
END_TEST

START_TEST(torus_counts_and_orientation)
{
    /* 8 segments x 6 rings, both seams repeated: 9 x 7 = 63 vertices,
     * 48 quads; every point is minor away from the main circle */
    mesh m;
    uint32_t v;
    ck_assert_int_eq(mesh_torus(&m, 2, 0.5f, 8, 6), 0);
    ck_assert_uint_eq(m.nverts, 63);
    ck_assert_uint_eq(m.nfaces, 48);
    for (v = 0; v < m.nverts; v++) {
        vec3 p = m.pos[v];
        float r = sqrtf(p.x * p.x + p.z * p.z) - 2;
        ck_assert_float_eq_tol(sqrtf(r * r + p.y * p.y), 0.5f, TOL);
    }
    check_outward(&m, 0);
    check_no_wrap(&m, 0, m.nfaces);
    mesh_free(&m);
}
END_TEST

/* ---- mesh_obj.c ---- */

START_TEST(obj_reads_each_index_form)
{
    /* the same triangle as v, v/vt, v//vn and v/vt/vn: uvs (0,0) (1,0)
     * (0.25,1) and the normal (0,0,1) where given */
    static const char *const files[4] = {"tests/data/tri_v.obj", "tests/data/tri_vt.obj",
                                         "tests/data/tri_vn.obj", "tests/data/tri_vtvn.obj"};
    mesh m;
    int i;
    for (i = 0; i < 4; i++) {
        load_ok(&m, files[i]);
        ck_assert_uint_eq(m.nverts, 3);
        ck_assert_uint_eq(m.nfaces, 1);
        ck_assert_uint_eq(corner(&m, 0, 0), 0);
        ck_assert_uint_eq(corner(&m, 0, 2), 2);
        assert_vec(m.pos[1], 1, 0, 0, 0);
        assert_vec(m.pos[2], 0, 1, 0, 0);
        ck_assert(!m.uv == !(i & 1));
        ck_assert(!m.nrm == !(i & 2));
        if (m.uv) {
            ck_assert_float_eq(m.uv[2].u, 0.25f);
            ck_assert_float_eq(m.uv[2].v, 1);
        }
        if (m.nrm) assert_vec(m.nrm[1], 0, 0, 1, 0);
        mesh_free(&m);
    }
}
END_TEST

START_TEST(obj_negative_indices_count_back)
{
    /* "f -3 -2 -1" after 3 vertices is 0 1 2; "f -4 -2 -1" after 4 is 0 2 3 */
    mesh m;
    load_ok(&m, "tests/data/negative.obj");
    ck_assert_uint_eq(m.nverts, 4);
    ck_assert_uint_eq(m.nfaces, 2);
    ck_assert_uint_eq(corner(&m, 0, 0), 0);
    ck_assert_uint_eq(corner(&m, 0, 2), 2);
    ck_assert_uint_eq(corner(&m, 1, 0), 0);
    ck_assert_uint_eq(corner(&m, 1, 1), 2);
    ck_assert_uint_eq(corner(&m, 1, 2), 3);
    mesh_free(&m);
}
END_TEST

START_TEST(obj_pentagon_and_ignored_statements)
{
    mesh m;
    load_ok(&m, "tests/data/pentagon.obj");
    ck_assert_uint_eq(m.nverts, 5);
    ck_assert_uint_eq(m.nfaces, 1);
    ck_assert_uint_eq(corners(&m, 0), 5);
    ck_assert_uint_eq(corner(&m, 0, 4), 4);
    assert_vec(m.pos[3], -0.809017f, -0.587785f, 0, 0);
    mesh_free(&m);
    load_ok(&m, "tests/data/crlf.obj");
    ck_assert_uint_eq(m.nverts, 3);
    assert_vec(m.pos[2], 0, 2, 0, 0);
    mesh_free(&m);
}
END_TEST

START_TEST(obj_distinct_triples_get_own_vertices)
{
    /* triples (1,1) (2,2) (3,3) | (1,5) (3,3) (4,4): five distinct, the
     * second face reusing vertex 2 for (3,3) */
    mesh m;
    load_ok(&m, "tests/data/seam.obj");
    ck_assert_uint_eq(m.nverts, 5);
    ck_assert_uint_eq(corner(&m, 1, 0), 3);
    ck_assert_uint_eq(corner(&m, 1, 1), 2);
    ck_assert_uint_eq(corner(&m, 1, 2), 4);
    assert_vec(m.pos[3], 0, 0, 0, 0);
    ck_assert_float_eq(m.uv[3].u, 0.5f);
    ck_assert_float_eq(m.uv[0].u, 0);
    assert_vec(m.pos[4], 0, 1, 0, 0);
    mesh_free(&m);
}
END_TEST

START_TEST(obj_partial_normals_are_dropped)
{
    /* normals only when every corner has one: here indices stay the v
     * numbers and normals are left to mesh_compute_normals */
    mesh m;
    load_ok(&m, "tests/data/partial_normals.obj");
    ck_assert_ptr_null(m.nrm);
    ck_assert_ptr_null(m.uv);
    ck_assert_uint_eq(m.nverts, 4);
    ck_assert_uint_eq(corner(&m, 1, 2), 3);
    mesh_free(&m);
}
END_TEST

START_TEST(obj_parses_number_forms)
{
    mesh m;
    load_ok(&m, "tests/data/numbers.obj");
    assert_vec(m.pos[0], -150, 0.125f, 0.5f, 0);
    assert_vec(m.pos[1], 0.001f, 0, 12345678901234567890.0f, 0);
    ck_assert(signbit(m.pos[1].y));
    assert_vec(m.pos[2], 3.14159265f, 25, -7, 0);
    mesh_free(&m);
}
END_TEST

START_TEST(obj_errors_name_the_line)
{
    load_fails("tests/data/bad_number.obj", 3, "bad number '3x'");
    load_fails("tests/data/bad_nan.obj", 2, "bad number 'nan'");
    load_fails("tests/data/bad_range.obj", 2, "bad number '1e39'");
    load_fails("tests/data/bad_index.obj", 4, "vertex index 4 out of range (3 in the file)");
    load_fails("tests/data/bad_negative.obj", 3, "vertex index -3 out of range (2 read so far)");
    load_fails("tests/data/bad_zero.obj", 5, "vertex index 0 (OBJ counts from 1)");
    load_fails("tests/data/bad_uv_index.obj", 6, "uv index 7 out of range (1 in the file)");
    load_fails("tests/data/bad_short.obj", 4, "a face needs at least 3 corners, found 2");
    load_fails("tests/data/bad_unknown.obj", 4, "unknown statement 'foo'");
    load_fails("tests/data/bad_corner.obj", 4, "malformed face corner '2/'");
}
END_TEST

/* ---- mesh_ply.c ---- */

START_TEST(ply_ascii_reads_and_skips)
{
    mesh m;
    load_ok(&m, "tests/data/quad_ascii.ply");
    ck_assert_uint_eq(m.nverts, 4);
    ck_assert_uint_eq(m.nfaces, 1);
    ck_assert_uint_eq(corners(&m, 0), 4);
    assert_vec(m.pos[2], 1, 1, 0, 0);
    assert_vec(m.nrm[3], 0, 0, 1, 0);
    ck_assert_float_eq(m.uv[1].u, 1);
    ck_assert_float_eq(m.uv[3].v, 1);
    assert_vec(mesh_face_normal(&m, 0), 0, 0, 2, 0);
    mesh_free(&m);
}
END_TEST

START_TEST(ply_tristrips_keep_orientation)
{
    /* strips 0 1 2 3 | 2 3 4 5 | 0 0 1 give (0,1,2) (2,1,3) (2,3,4)
     * (4,3,5); (0,0,1) is degenerate and dropped. The grid has even
     * vertices on top, so every triangle is counter-clockwise in XY. */
    static const uint32_t want[4][3] = {{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {4, 3, 5}};
    mesh m;
    uint32_t f, c;
    load_ok(&m, "tests/data/strips.ply");
    ck_assert_uint_eq(m.nfaces, 4);
    for (f = 0; f < 4; f++) {
        for (c = 0; c < 3; c++) ck_assert_uint_eq(corner(&m, f, c), want[f][c]);
        assert_vec(mesh_face_normal(&m, f), 0, 0, 1, 0);
    }
    mesh_free(&m);
}
END_TEST

/* Appends value v of size bytes in the given byte order. */
static void put(FILE *fp, uint64_t v, int size, int big)
{
    int i;
    for (i = 0; i < size; i++) fputc((int)(v >> 8 * (big ? size - 1 - i : i)) & 0xff, fp);
}

static void put_f32(FILE *fp, float f, int big)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put(fp, u, 4, big);
}

static void put_f64(FILE *fp, double d, int big)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    put(fp, u, 8, big);
}

static const char ply_header_fmt[] =
    "ply\nformat %s 1.0\nelement vertex 4\nproperty double x\nproperty float y\n"
    "property short z\nproperty uchar quality\nproperty float nx\nproperty float ny\n"
    "property float nz\nproperty float texture_u\nproperty float texture_v\n"
    "element junk 1\nproperty list ushort float values\nproperty int id\n"
    "element face 2\nproperty list uchar uint vertex_indices\nend_header\n";

/* Writes the unit square at z = -2 as a quad (0 1 2 3) and a triangle
 * (0 2 bad), with a junk element between, in binary of either byte
 * order; cut drops bytes from the end. Returns the header's length. */
static long write_binary_ply(const char *path, int big, uint32_t bad, int cut)
{
    static const float xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    char header[1024];
    long n;
    int i;
    FILE *fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    n = snprintf(header, sizeof header, ply_header_fmt,
                 big ? "binary_big_endian" : "binary_little_endian");
    fputs(header, fp);
    for (i = 0; i < 4; i++) {
        put_f64(fp, xy[i][0], big);
        put_f32(fp, xy[i][1], big);
        put(fp, (uint16_t)-2, 2, big);
        put(fp, 200, 1, big);
        put_f32(fp, 0, big), put_f32(fp, 0, big), put_f32(fp, -1, big);
        put_f32(fp, xy[i][0], big), put_f32(fp, xy[i][1], big);
    }
    put(fp, 3, 2, big);
    put_f32(fp, 1.5f, big), put_f32(fp, 2.5f, big), put_f32(fp, 3.5f, big);
    put(fp, 77, 4, big);
    put(fp, 4, 1, big);
    for (i = 0; i < 4; i++) put(fp, (uint32_t)i, 4, big);
    put(fp, 3, 1, big);
    put(fp, 0, 4, big), put(fp, 2, 4, big), put(fp, bad, 4, big);
    fclose(fp);
    if (cut) ck_assert_int_eq(truncate(path, n + 188 - cut), 0);
    return n;
}

START_TEST(ply_binary_both_byte_orders)
{
    static const char *const names[2] = {"le.ply", "be.ply"};
    char path[600];
    mesh m;
    int big;
    for (big = 0; big < 2; big++) {
        snprintf(path, sizeof path, "%s/%s", tmp, names[big]);
        write_binary_ply(path, big, 3, 0);
        load_ok(&m, path);
        ck_assert_uint_eq(m.nverts, 4);
        ck_assert_uint_eq(m.nfaces, 2);
        ck_assert_uint_eq(corners(&m, 0), 4);
        ck_assert_uint_eq(corners(&m, 1), 3);
        ck_assert_uint_eq(corner(&m, 1, 2), 3);
        assert_vec(m.pos[2], 1, 1, -2, 0);
        assert_vec(m.nrm[1], 0, 0, -1, 0);
        ck_assert_float_eq(m.uv[2].u, 1);
        ck_assert_float_eq(m.uv[3].v, 1);
        mesh_free(&m);
    }
}
END_TEST

START_TEST(ply_errors_name_line_or_byte)
{
    char want[160], path[600];
    long h;
    load_fails("tests/data/bad_index.ply", 13, "index 3 out of range (mesh has 3 vertices)");
    load_fails("tests/data/bad_header.ply", 6, "unknown property type 'quad'");
    /* 1000 vertices of 12 bytes in a file with 10 bytes of data */
    load_fails("tests/data/bad_count.ply", 0, "need more data than the file holds");
    /* data: 4 vertices of 35 bytes, the junk 18, the quad 17, then the
     * triangle's count and two indices: its third index at 140+18+17+9 */
    snprintf(path, sizeof path, "%s/bad_index.ply", tmp);
    h = write_binary_ply(path, 0, 9, 0);
    snprintf(want, sizeof want, "in element 'face' declared here, at byte %ld: index 9 out of "
             "range (mesh has 4 vertices)", h + 184);
    load_fails(path, 16, want);
    /* cut short: the triangle's three indices no longer fit after its
     * count (a uchar at 140+18+17) */
    snprintf(path, sizeof path, "%s/short.ply", tmp);
    h = write_binary_ply(path, 1, 3, 2);
    snprintf(want, sizeof want, "in element 'face' declared here, at byte %ld: list of 3 items: "
             "more than the file holds", h + 175);
    load_fails(path, 16, want);
}
END_TEST

START_TEST(ply_list_count_beyond_file_fails_before_sizing)
{
    /* a strip of 10^9 indices in a file of a few bytes: refused at its
     * count, before room for them is made */
    load_fails("tests/data/bad_list_count.ply", 14,
               "list of 1000000000 items: more than the file holds");
}
END_TEST

START_TEST(ply_elements_without_properties_take_no_time)
{
    /* two elements of 2^32 - 2 items without properties, one of them
     * faces: nothing to read or to make room for */
    mesh m;
    load_ok(&m, "tests/data/empty_elements.ply");
    ck_assert_uint_eq(m.nverts, 3);
    ck_assert_uint_eq(m.nfaces, 1);
    mesh_free(&m);
}
END_TEST

START_TEST(load_file_picks_format_by_content)
{
    mesh m;
    load_ok(&m, "tests/data/ply_named.obj");
    ck_assert_uint_eq(m.nverts, 3);
    ck_assert_uint_eq(m.nfaces, 1);
    mesh_free(&m);
    load_fails("tests/data/unknown.txt", 0, "unknown mesh format");
    load_fails("tests/data/no_such_file.obj", 0, "cannot read: No such file");
}
END_TEST

/* A file with vertices and no faces would draw nothing: an error. */
START_TEST(load_file_without_faces_fails)
{
    load_fails("tests/data/no_faces.obj", 0, "no faces (3 vertices): nothing to draw");
    load_fails("tests/data/points.ply", 0, "no faces (2 vertices): nothing to draw");
}
END_TEST

START_TEST(load_file_of_a_whole_page)
{
    /* a file that fills whole pages has no room for the sentinel in its
     * last page: the NUL comes from a zero page mapped after it */
    long page = sysconf(_SC_PAGESIZE);
    const char *body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    char path[600];
    FILE *fp;
    long i;
    mesh m;
    snprintf(path, sizeof path, "%s/page.obj", tmp);
    fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    fputs(body, fp);
    for (i = (long)strlen(body); i < page - 1; i++) fputc('#', fp);
    fputc('\n', fp);
    fclose(fp);
    load_ok(&m, path);
    ck_assert_uint_eq(m.nverts, 3);
    ck_assert_uint_eq(m.nfaces, 1);
    assert_vec(m.pos[2], 0, 1, 0, 0);
    mesh_free(&m);
}
END_TEST

/* Writes an OBJ of about 5.5 MB to path (five pieces of a megabyte): a
 * 300 x 300 grid of vertices interleaved with its triangles, every other
 * one by negative indices (counted back from the vertices read so far),
 * comments and blank lines among them, and bad, when it is not NULL, as
 * line 200001 (in the fourth piece) and line 230001. Returns the path. */
static const char *write_grid(const char *name, const char *bad, char *path, size_t size)
{
    enum { G = 300 };
    FILE *fp;
    int x, y, line = 0;
    snprintf(path, size, "%s/%s", tmp, name);
    ck_assert_ptr_nonnull(fp = fopen(path, "w"));
    for (y = 0; y < G; y++) {
        for (x = 0; x < G; x++, line++) fprintf(fp, "v %d.125 %d.5 -%d.0625\n", x, (x * y) % 7, y);
        fputs("# a row\n\n", fp);
        line += 2;
        for (x = 0; y > 0 && x + 1 < G; x++) {
            int a = (y - 1) * G + x + 1, b = a + G;
            if (bad && (line == 200000 || line == 230000)) fprintf(fp, "%s\n", bad), line++;
            if (x % 2) fprintf(fp, "f %d %d %d\nf %d %d %d\n", a, b, a + 1, a + 1, b, b + 1);
            else fprintf(fp, "f %d %d %d\nf %d %d %d\n", a - (y + 1) * G - 1, b - (y + 1) * G - 1,
                         a - (y + 1) * G, a + 1, b, b + 1);
            line += 2;
        }
    }
    ck_assert_int_eq(fclose(fp), 0);
    return path;
}

static void assert_same_mesh(const mesh *a, const mesh *b)
{
    ck_assert_uint_eq(a->nverts, b->nverts);
    ck_assert_uint_eq(a->nfaces, b->nfaces);
    ck_assert(memcmp(a->pos, b->pos, a->nverts * sizeof *a->pos) == 0);
    ck_assert(memcmp(a->face_start, b->face_start, (a->nfaces + 1) * sizeof *a->face_start) == 0);
    ck_assert(memcmp(a->index, b->index, a->face_start[a->nfaces] * sizeof *a->index) == 0);
}

START_TEST(obj_in_pieces_reads_the_same_on_any_threads)
{
    char path[600];
    mesh one, more;
    sl_error err;
    int threads;
    write_grid("grid.obj", NULL, path, sizeof path);
    load_ok(&one, path);
    ck_assert_uint_eq(one.nverts, 90000);
    ck_assert_uint_eq(one.nfaces, 2 * 299 * 299);
    for (threads = 2; threads <= 6; threads++) {
        ck_assert_int_eq(mesh_load_file(&more, path, threads, &err), 0);
        assert_same_mesh(&one, &more);
        mesh_free(&more);
    }
    mesh_free(&one);
    remove(path);
}
END_TEST

/* The first error in the file, whichever piece finds it: its line and
 * message as on one thread. */
START_TEST(obj_in_pieces_reports_the_first_error)
{
    static const char *const bad[2] = {"f 1 2 99999999", "v 1 2 x"};
    char path[600];
    int k, threads;
    for (k = 0; k < 2; k++) {
        sl_error one, more;
        mesh m;
        write_grid("bad_grid.obj", bad[k], path, sizeof path);
        ck_assert_int_eq(mesh_load_file(&m, path, 1, &one), -1);
        ck_assert_int_eq(one.line, 200001);
        for (threads = 2; threads <= 4; threads++) {
            ck_assert_int_eq(mesh_load_file(&m, path, threads, &more), -1);
            ck_assert_ptr_null(m.pos);
            ck_assert_int_eq(more.line, one.line);
            ck_assert_str_eq(more.message, one.message);
        }
        remove(path);
    }
}
END_TEST

/* Face normals in pieces on threads: every normal as on one thread, with
 * a crease angle and without. */
START_TEST(normals_on_threads_are_the_same)
{
    static const float angles[2] = {180, 30};
    char path[600];
    int k;
    write_grid("normals.obj", NULL, path, sizeof path);
    for (k = 0; k < 2; k++) {
        mesh one, more;
        load_ok(&one, path);
        load_ok(&more, path);
        ck_assert_uint_gt(one.nfaces, 2 * 65536);
        ck_assert_int_eq(mesh_compute_normals(&one, angles[k], 1), 0);
        ck_assert_int_eq(mesh_compute_normals(&more, angles[k], 3), 0);
        ck_assert_uint_eq(one.nverts, more.nverts);
        ck_assert(memcmp(one.nrm, more.nrm, one.nverts * sizeof *one.nrm) == 0);
        mesh_free(&one);
        mesh_free(&more);
    }
    remove(path);
}
END_TEST

START_TEST(large_files_load_whole_as_pages_are_given_back)
{
    /* N vertices (i, 0.5, -i) and N - 2 triangles (i, i+1, i+2) fill about
     * 1.2 MB, so the importers give pages back several times on the way
     * (and the OBJ, read twice, reads them again); the OBJ's last face
     * -1 -2 -3 is the last three vertices backwards */
    enum { N = 30000 };
    static const char *const names[2] = {"large.obj", "large.ply"};
    char path[600];
    mesh m;
    uint32_t i, last;
    int ply;
    for (ply = 0; ply < 2; ply++) {
        FILE *fp;
        snprintf(path, sizeof path, "%s/%s", tmp, names[ply]);
        fp = fopen(path, "w");
        ck_assert_ptr_nonnull(fp);
        if (ply)
            fprintf(fp, "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\n"
                        "property float y\nproperty float z\nelement face %d\n"
                        "property list uchar int vertex_indices\nend_header\n", N, N - 2);
        for (i = 0; i < N; i++) fprintf(fp, ply ? "%u 0.5 -%u\n" : "v %u 0.5 -%u\n", i, i);
        for (i = !ply; i + 2 < N + !ply; i++)
            fprintf(fp, ply ? "3 %u %u %u\n" : "f %u %u %u\n", i, i + 1, i + 2);
        if (!ply) fputs("f -1 -2 -3\n", fp);
        fclose(fp);
        load_ok(&m, path);
        ck_assert_uint_eq(m.nverts, N);
        ck_assert_uint_eq(m.nfaces, N - 2 + !ply);
        assert_vec(m.pos[0], 0, 0.5f, 0, 0);
        assert_vec(m.pos[N / 2], N / 2, 0.5f, -(N / 2), 0);
        assert_vec(m.pos[N - 1], N - 1, 0.5f, -(N - 1), 0);
        ck_assert_uint_eq(corner(&m, N / 2, 0), N / 2);
        last = m.nfaces - 1;
        ck_assert_uint_eq(corner(&m, last, 0), ply ? N - 3 : N - 1);
        ck_assert_uint_eq(corner(&m, last, 2), ply ? N - 1 : N - 3);
        mesh_free(&m);
        remove(path);
    }
}
END_TEST

/* ---- the shared models ---- */

#define MODELS "../shared/models"

START_TEST(models_load_with_their_counts)
{
    /* counts of v and f lines (grep); where the file has vt or vn, the
     * vertices are its distinct v/vt/vn triples (counted with awk), and
     * igea's faces are its strips' non-degenerate triangles (counted with
     * a script) */
    static const struct {
        const char *file;
        uint32_t nverts, nfaces;
    } models[] = {{"stanford-bunny.obj", 35947, 69451}, {"teapot.obj", 3644, 6320},
                  {"suzanne.obj", 507, 500},            {"spot.obj", 3225, 5856},
                  {"cow.obj", 2903, 5804},              {"fandisk.obj", 6475, 12946},
                  {"beast.obj", 33963, 32364},          {"nefertiti.obj", 49971, 99938},
                  {"homer.obj", 6002, 12000},           {"igea.ply", 134345, 268686}};
    char path[256];
    mesh m;
    size_t i;
    uint32_t f, v, sizes[7] = {0};
    for (i = 0; i < sizeof models / sizeof *models; i++) {
        snprintf(path, sizeof path, MODELS "/%s", models[i].file);
        load_ok(&m, path);
        ck_assert_msg(m.nverts == models[i].nverts && m.nfaces == models[i].nfaces,
                      "%s: %u vertices, %u faces", path, m.nverts, m.nfaces);
        if (strcmp(models[i].file, "beast.obj") == 0) {
            ck_assert_ptr_nonnull(m.uv);
            for (f = 0; f < m.nfaces; f++) sizes[corners(&m, f) < 7 ? corners(&m, f) : 0]++;
            ck_assert_uint_eq(sizes[3], 124);
            ck_assert_uint_eq(sizes[4], 32228);
            ck_assert_uint_eq(sizes[5], 10);
            ck_assert_uint_eq(sizes[6], 2);
        }
        ck_assert_int_eq(mesh_compute_normals(&m, 180, 1), 0);
        for (v = 0; v < m.nverts; v++) ck_assert(isfinite(v3_len(m.nrm[v])));
        mesh_free(&m);
    }
}
END_TEST

static void add(Suite *s, const char *name, const TTest *test)
{
    TCase *tc = tcase_create(name);
    tcase_add_test(tc, test);
    suite_add_tcase(s, tc);
}

int main(void)
{
    Suite *s = suite_create("mesh");
    SRunner *sr;
    struct stat st;
    int failed;
    ts_dir("tmp", tmp, sizeof tmp);
    add(s, "alloc_sets_counts", alloc_sets_counts);
    add(s, "validate_names_face_and_index", validate_names_face_and_index);
    add(s, "validate_rejects_short_faces", validate_rejects_short_faces);
    add(s, "validate_rejects_non_finite", validate_rejects_non_finite);
    add(s, "face_normal_is_newell", face_normal_is_newell);
    add(s, "normals_are_area_weighted", normals_are_area_weighted);
    add(s, "normals_split_at_crease", normals_split_at_crease);
    add(s, "normals_cube_keeps_flat_faces_at_60", normals_cube_keeps_flat_faces_at_60);
    add(s, "normals_cube_smooth_at_180", normals_cube_smooth_at_180);
    add(s, "normals_join_faces_through_neighbours", normals_join_faces_through_neighbours);
    add(s, "normals_ignore_degenerate_faces", normals_ignore_degenerate_faces);
    add(s, "normals_split_keeps_uvs_and_existing_normals", normals_split_keeps_uvs_and_existing_normals);
    add(s, "pack_drops_face_start_of_triangles_alone", pack_drops_face_start_of_triangles_alone);
    add(s, "sphere_counts_and_orientation", sphere_counts_and_orientation);
    add(s, "icosphere_counts_and_orientation", icosphere_counts_and_orientation);
    add(s, "cube_has_flat_quads", cube_has_flat_quads);
    add(s, "plane_counts_and_facing", plane_counts_and_facing);
    add(s, "cylinder_and_cone_counts", cylinder_and_cone_counts);
    add(s, "torus_counts_and_orientation", torus_counts_and_orientation);
    add(s, "obj_reads_each_index_form", obj_reads_each_index_form);
    add(s, "obj_negative_indices_count_back", obj_negative_indices_count_back);
    add(s, "obj_pentagon_and_ignored_statements", obj_pentagon_and_ignored_statements);
    add(s, "obj_distinct_triples_get_own_vertices", obj_distinct_triples_get_own_vertices);
    add(s, "obj_partial_normals_are_dropped", obj_partial_normals_are_dropped);
    add(s, "obj_parses_number_forms", obj_parses_number_forms);
    add(s, "obj_errors_name_the_line", obj_errors_name_the_line);
    add(s, "ply_ascii_reads_and_skips", ply_ascii_reads_and_skips);
    add(s, "ply_tristrips_keep_orientation", ply_tristrips_keep_orientation);
    add(s, "ply_binary_both_byte_orders", ply_binary_both_byte_orders);
    add(s, "ply_errors_name_line_or_byte", ply_errors_name_line_or_byte);
    add(s, "ply_list_count_beyond_file_fails_before_sizing", ply_list_count_beyond_file_fails_before_sizing);
    add(s, "ply_elements_without_properties_take_no_time",
        ply_elements_without_properties_take_no_time);
    add(s, "load_file_picks_format_by_content", load_file_picks_format_by_content);
    add(s, "load_file_without_faces_fails", load_file_without_faces_fails);
    add(s, "load_file_of_a_whole_page", load_file_of_a_whole_page);
    add(s, "obj_in_pieces_reads_the_same_on_any_threads",
        obj_in_pieces_reads_the_same_on_any_threads);
    add(s, "obj_in_pieces_reports_the_first_error", obj_in_pieces_reports_the_first_error);
    add(s, "normals_on_threads_are_the_same", normals_on_threads_are_the_same);
    add(s, "large_files_load_whole_as_pages_are_given_back",
        large_files_load_whole_as_pages_are_given_back);
    if (stat(MODELS, &st) == 0)
        ts_add(s, "models_load_with_their_counts", models_load_with_their_counts, 120);
    else
        ts_skip("models_load_with_their_counts", 1, MODELS " not found");
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
