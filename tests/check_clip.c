/* Tests of homogeneous polygon clipping (src/clip.c). Expected corners are
 * worked by hand in the comments. */
#include <check.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include "clip.h"
#include "testsuite.h"

#define TOL 1e-6f

static clip_vert cv(float x, float y, float z, float w, float a)
{
    clip_vert v;
    memset(&v, 0, sizeof v);
    v.pos.x = x; v.pos.y = y; v.pos.z = z; v.pos.w = w;
    v.a[0] = a;
    v.a[1] = 2.0f * a;
    return v;
}

static void assert_vert(const clip_vert *v, float x, float y, float z, float w, float a)
{
    ck_assert_float_eq_tol(v->pos.x, x, TOL);
    ck_assert_float_eq_tol(v->pos.y, y, TOL);
    ck_assert_float_eq_tol(v->pos.z, z, TOL);
    ck_assert_float_eq_tol(v->pos.w, w, TOL);
    ck_assert_float_eq_tol(v->a[0], a, TOL);
    ck_assert_float_eq_tol(v->a[1], 2.0f * a, TOL);
}

START_TEST(triangle_crossing_near_becomes_quad)
{
    /* A = (0,0,0,2) and B = (0.5,0,0,1) are in front of the near plane
     * z = -w (z + w = 2 and 1); C = (0,1,-4,2) is behind it (z + w = -2).
     * Edge B->C: t = 1 / (1 + 2) = 1/3, so B + (C - B)/3 =
     * (1/3, 1/3, -4/3, 4/3) and a = 1 + (3 - 1)/3 = 5/3. Edge C->A,
     * measured from A: t = 2 / (2 + 2) = 1/2, so (0, 1/2, -2, 2) and
     * a = 0 + 3/2. The order is A, B, I_BC, I_CA. */
    clip_vert in[3], out[CLIP_CAP(3)], tmp[CLIP_CAP(3)];
    in[0] = cv(0, 0, 0, 2, 0);
    in[1] = cv(0.5f, 0, 0, 1, 1);
    in[2] = cv(0, 1, -4, 2, 3);
    ck_assert_int_eq(clip_polygon(in, 3, 2, out, tmp), 4);
    assert_vert(&out[0], 0, 0, 0, 2, 0);
    assert_vert(&out[1], 0.5f, 0, 0, 1, 1);
    assert_vert(&out[2], 1.0f / 3, 1.0f / 3, -4.0f / 3, 4.0f / 3, 5.0f / 3);
    assert_vert(&out[3], 0, 0.5f, -2, 2, 1.5f);
    /* the new corners lie exactly on the plane */
    ck_assert(out[2].pos.z == -out[2].pos.w);
    ck_assert(out[3].pos.z == -out[3].pos.w);
}
END_TEST

START_TEST(polygon_behind_camera_is_removed)
{
    /* One unit behind the eye (eye z = +1) a perspective projection with
     * near 0.1, far 100 gives w = -1 and z = -(100.1/99.9) - 20/99.9 =
     * -1.2022: z + w < 0, outside the near plane. */
    clip_vert in[4], out[CLIP_CAP(4)], tmp[CLIP_CAP(4)];
    in[0] = cv(0, 0, -1.2022f, -1, 0);
    in[1] = cv(1, 0, -1.2022f, -1, 0);
    in[2] = cv(1, 1, -1.2022f, -1, 0);
    in[3] = cv(0, 1, -1.2022f, -1, 0);
    ck_assert_int_eq(clip_polygon(in, 4, 2, out, tmp), 0);
    ck_assert_uint_eq(clip_outcode(in[0].pos) & (1u << 4), 1u << 4);
}
END_TEST

START_TEST(polygon_inside_is_unchanged)
{
    clip_vert in[5], out[CLIP_CAP(5)], tmp[CLIP_CAP(5)];
    int i;
    in[0] = cv(-0.5f, -0.5f, 0.1f, 1, 1);
    in[1] = cv(0.5f, -0.5f, 0.2f, 1, 2);
    in[2] = cv(0.7f, 0.2f, 0.3f, 1.5f, 3);
    in[3] = cv(0.0f, 0.9f, -0.4f, 1, 4);
    in[4] = cv(-1.0f, 0.3f, 0.9f, 1, 5); /* on x = -w: inside */
    ck_assert_int_eq(clip_polygon(in, 5, 2, out, tmp), 5);
    for (i = 0; i < 5; i++) ck_assert_mem_eq(&out[i], &in[i], sizeof in[i]);
}
END_TEST

START_TEST(guard_band_keeps_polygon_off_the_side)
{
    /* Right of the view (x > w) but inside the guard band (x <= 16 w):
     * the outcode says "outside x <= w" only, and clipping leaves it whole
     * (the raster scissors it). Beyond x = 16 w it is removed. */
    clip_vert in[3], out[CLIP_CAP(3)], tmp[CLIP_CAP(3)];
    int i;
    in[0] = cv(2, 0, 0, 1, 0);
    in[1] = cv(3, 0, 0, 1, 0);
    in[2] = cv(2, 0.5f, 0, 1, 0);
    ck_assert_uint_eq(clip_outcode(in[1].pos), 1u << 1);
    ck_assert_uint_eq(clip_outcode(in[1].pos) & CLIP_CUT, 0);
    ck_assert_int_eq(clip_polygon(in, 3, 2, out, tmp), 3);
    for (i = 0; i < 3; i++) ck_assert_mem_eq(&out[i], &in[i], sizeof in[i]);
    for (i = 0; i < 3; i++) in[i].pos.x += 15.0f; /* x from 17 to 18 */
    ck_assert_uint_eq(clip_outcode(in[1].pos), (1u << 1) | (1u << 7));
    ck_assert_int_eq(clip_polygon(in, 3, 2, out, tmp), 0);
}
END_TEST

START_TEST(huge_coordinates_clip_to_finite_corners)
{
    /* A triangle 1e20 units across around the origin: what is left is
     * the guard band's square -16 w <= x, y <= 16 w at w = 1 (the triangle
     * contains it), so every corner is finite and on the band's edge. */
    clip_vert in[3], out[CLIP_CAP(3)], tmp[CLIP_CAP(3)];
    int n, i;
    in[0] = cv(1e20f, -1e20f, 0, 1, 0);
    in[1] = cv(0, 1e20f, 0, 1, 1);
    in[2] = cv(-1e20f, -1e20f, 0, 1, 2);
    n = clip_polygon(in, 3, 2, out, tmp);
    ck_assert_int_eq(n, 4);
    for (i = 0; i < n; i++) {
        ck_assert(isfinite(out[i].pos.x) && isfinite(out[i].pos.y));
        ck_assert_float_eq_tol(fabsf(out[i].pos.x), CLIP_GUARD, TOL);
        ck_assert_float_eq_tol(fabsf(out[i].pos.y), CLIP_GUARD, TOL);
        ck_assert_float_eq(out[i].pos.w, 1.0f);
        ck_assert(isfinite(out[i].a[0]));
    }
}
END_TEST

START_TEST(non_finite_corner_removes_polygon)
{
    clip_vert in[3], out[CLIP_CAP(3)], tmp[CLIP_CAP(3)];
    in[0] = cv(0, 0, 0, 1, 0);
    in[1] = cv(INFINITY, 0, 0, 1, 0);
    in[2] = cv(0, NAN, 0, 1, 0);
    ck_assert_uint_eq(clip_outcode(in[2].pos), 0x3ffu);
    ck_assert_int_eq(clip_polygon(in, 3, 2, out, tmp), 0);
}
END_TEST

/* The outcode of p as its definition has it: every plane when a
 * coordinate is not finite, else the planes it is on the outer side of. */
static unsigned outcode_by_planes(vec4 p)
{
    unsigned out = 0;
    int k;
    if (!clip_finite4(p)) return (1u << CLIP_NPLANES) - 1;
    for (k = 0; k < CLIP_NPLANES; k++)
        if (clip_plane_dist(p, k) < 0.0f) out |= 1u << k;
    return out;
}

START_TEST(outcode_is_the_planes_outside)
{
    /* Every combination of coordinates on, inside and outside the planes,
     * signed zeros, the extremes and non-finite values. */
    static const float c[] = {-INFINITY, -FLT_MAX, -17, -16, -2, -1, -0.5f, -1e-40f, -0.0f,
                              0.0f, 1e-40f, 0.5f, 1, 2, 16, 17, FLT_MAX, INFINITY, NAN};
    static const float w[] = {-1, -0.0f, 0.0f, 1e-40f, 0.5f, 1, 2, FLT_MAX, INFINITY, NAN};
    enum { NC = sizeof c / sizeof *c, NW = sizeof w / sizeof *w };
    int i, j, k, l;
    for (i = 0; i < NC; i++)
        for (j = 0; j < NC; j++)
            for (k = 0; k < NC; k++)
                for (l = 0; l < NW; l++) {
                    vec4 p;
                    p.x = c[i]; p.y = c[j]; p.z = c[k]; p.w = w[l];
                    ck_assert_uint_eq(clip_outcode(p), outcode_by_planes(p));
                }
}
END_TEST

/* Index of the corner of out[0..n-1] equal to v's position, or -1. */
static int find(const clip_vert *out, int n, const clip_vert *v)
{
    int i;
    for (i = 0; i < n; i++)
        if (memcmp(&out[i].pos, &v->pos, sizeof v->pos) == 0) return i;
    return -1;
}

START_TEST(shared_edge_clips_identically_both_ways)
{
    /* Two triangles share edge P-Q, which crosses the near plane; one
     * walks it P->Q, the other Q->P. Their new corners on it must be the
     * same bits, or the raster would see two different edges. */
    clip_vert t1[3], t2[3], o1[CLIP_CAP(3)], o2[CLIP_CAP(3)], tmp[CLIP_CAP(3)];
    int n1, n2, i, shared = 0;
    clip_vert p = cv(0.13f, 0.21f, 0.37f, 1.1f, 0.3f);
    clip_vert q = cv(-0.41f, 0.17f, -3.3f, 0.7f, 0.9f);
    t1[0] = p; t1[1] = q; t1[2] = cv(0.9f, -0.3f, 0.1f, 1.3f, 0);
    t2[0] = q; t2[1] = p; t2[2] = cv(-0.8f, 0.6f, 0.2f, 0.9f, 0);
    n1 = clip_polygon(t1, 3, 2, o1, tmp);
    n2 = clip_polygon(t2, 3, 2, o2, tmp);
    ck_assert_int_eq(n1, 4);
    ck_assert_int_eq(n2, 4);
    for (i = 0; i < n1; i++) {
        int j = find(o2, n2, &o1[i]);
        if (j >= 0) {
            ck_assert_mem_eq(o1[i].a, o2[j].a, sizeof o1[i].a);
            shared++;
        }
    }
    ck_assert_int_eq(shared, 2); /* P and the point where P-Q meets z = -w */
}
END_TEST

START_TEST(concave_polygon_crossing_plane_many_times)
{
    /* A comb whose three teeth reach past the guard band x = 16 w: 5
     * corners are inside (four at x = 0, one at x = -0.5) and the 3 tips at
     * x = 20 are each replaced by the 2 points where their edges cross
     * x = 16: 11. */
    clip_vert in[8], out[CLIP_CAP(8)], tmp[CLIP_CAP(8)];
    int n, i;
    in[0] = cv(0, -0.9f, 0, 1, 0);
    in[1] = cv(20, -0.6f, 0, 1, 0);
    in[2] = cv(0, -0.3f, 0, 1, 0);
    in[3] = cv(20, 0.0f, 0, 1, 0);
    in[4] = cv(0, 0.3f, 0, 1, 0);
    in[5] = cv(20, 0.6f, 0, 1, 0);
    in[6] = cv(0, 0.9f, 0, 1, 0);
    in[7] = cv(-0.5f, 0, 0, 1, 0);
    n = clip_polygon(in, 8, 2, out, tmp);
    ck_assert_int_eq(n, 5 + 6);
    for (i = 0; i < n; i++) ck_assert(out[i].pos.x <= CLIP_GUARD);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("clip");
    ts_add(s, "near_crossing", triangle_crossing_near_becomes_quad, 0);
    ts_add(s, "behind", polygon_behind_camera_is_removed, 0);
    ts_add(s, "inside", polygon_inside_is_unchanged, 0);
    ts_add(s, "guard_band", guard_band_keeps_polygon_off_the_side, 0);
    ts_add(s, "huge", huge_coordinates_clip_to_finite_corners, 0);
    ts_add(s, "non_finite", non_finite_corner_removes_polygon, 0);
    ts_add(s, "outcode", outcode_is_the_planes_outside, 0);
    ts_add(s, "shared_edge", shared_edge_clips_identically_both_ways, 0);
    ts_add(s, "concave", concave_polygon_crossing_plane_many_times, 0);
    return ts_run(s);
}
