/* Unit tests of the lighting equation (src/light.c). Every expected value is
 * worked by hand in the comment above its assertion. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include "light.h"
#include "testsuite.h"

#define TOL 1e-5f

/* A white light of the given type with no ambient and no fall-off. */
static light make_light(light_type type)
{
    light l = {0};
    l.type = type;
    l.id = l.is = v3(1, 1, 1);
    l.att[0] = 1.0f;
    return l;
}

static light directional(vec3 dir)
{
    light l = make_light(LIGHT_DIRECTIONAL);
    l.direction = v3_norm(dir);
    return l;
}

/* A spot at pos along dir with the given cutoff (degrees) and exponent. */
static light spot(vec3 pos, vec3 dir, float cutoff, float exponent)
{
    light l = make_light(LIGHT_SPOT);
    l.position = pos;
    l.direction = v3_norm(dir);
    l.cos_cutoff = cosf(deg2rad(cutoff));
    l.exponent = exponent;
    return l;
}

/* A material with only the terms the test sets. */
static material plain(float ka, float kd, float ks, float p)
{
    material m = {0};
    m.ka = v3(ka, ka, ka);
    m.kd = v3(kd, kd, kd);
    m.ks = v3(ks, ks, ks);
    m.shininess = p;
    return m;
}

static light_env env_of(const light *ls, int n, vec3 eye)
{
    light_env e;
    e.lights = ls;
    e.nlights = n;
    e.ambient = v3(0, 0, 0);
    e.specular = SPEC_BLINN_PHONG;
    e.eye = eye;
    return e;
}

/* L for a spot along -Z at the origin seen from a point theta degrees off
 * its axis: P = (sin t, 0, -cos t), L = -P, so -L.D = cos t. */
static vec3 off_axis(float theta)
{
    return v3(-sinf(deg2rad(theta)), 0, cosf(deg2rad(theta)));
}

#define ASSERT_V3(v, ex, ey, ez) do { \
        vec3 v_ = (v); \
        ck_assert_float_eq_tol(v_.x, (ex), TOL); \
        ck_assert_float_eq_tol(v_.y, (ey), TOL); \
        ck_assert_float_eq_tol(v_.z, (ez), TOL); \
    } while (0)

START_TEST(lambert_cosine_law)
{
    /* Light travels along -Z, so L = +Z. A face towards it: N.L = 1. A face
     * turned 60 degrees, N = (sin 60, 0, cos 60): N.L = cos 60 = 1/2. With
     * k_d = 1, I_pd = 1 and nothing else the colour is N.L itself. */
    light l = directional(v3(0, 0, -1));
    light_env e = env_of(&l, 1, v3(0, 0, 10));
    material m = plain(0, 1, 0, 1);
    vec3 facing = light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1));
    vec3 turned = light_shade(&e, &m, v3(0, 0, 0),
                              v3(sinf(deg2rad(60)), 0, cosf(deg2rad(60))));
    ASSERT_V3(facing, 1, 1, 1);
    ASSERT_V3(turned, 0.5f, 0.5f, 0.5f);
}
END_TEST

START_TEST(attenuation_factor)
{
    /* [1,0,1] at d = 2: 1/(1 + 0 + 4) = 1/5. [1,0,0]: 1 at any d.
     * [0,1,0] at d = 4: 1/4. Directional lights: 1 whatever the
     * coefficients say. */
    light l = make_light(LIGHT_POINT);
    light d = directional(v3(0, -1, 0));
    light_env e;
    material m = plain(0, 1, 0, 1);
    ck_assert_float_eq_tol(light_attenuation(&l, 7.0f), 1.0f, TOL);
    l.att[2] = 1.0f;
    ck_assert_float_eq_tol(light_attenuation(&l, 2.0f), 0.2f, TOL);
    l.att[0] = 0.0f; l.att[1] = 1.0f; l.att[2] = 0.0f;
    ck_assert_float_eq_tol(light_attenuation(&l, 4.0f), 0.25f, TOL);
    d.att[0] = 0.0f; d.att[2] = 5.0f;
    ck_assert_float_eq_tol(light_attenuation(&d, 3.0f), 1.0f, TOL);
    /* In the equation: a point light 2 above a face, [1,0,1]: N.L = 1,
     * att = 1/5, so the diffuse colour is 0.2. */
    l.position = v3(0, 2, 0);
    l.att[0] = 1.0f; l.att[1] = 0.0f; l.att[2] = 1.0f;
    e = env_of(&l, 1, v3(0, 5, 0));
    ASSERT_V3(light_shade(&e, &m, v3(0, 0, 0), v3(0, 1, 0)), 0.2f, 0.2f, 0.2f);
}
END_TEST

START_TEST(spot_cone_edge)
{
    /* A spot 2 above the plane y = 0 pointing down, cutoff 30 degrees. The
     * point (1,0,0) is atan(1/2) = 26.57 degrees off the axis: inside, lit
     * with N.L = 2/sqrt(5) = 0.894427. The point (1.2,0,0) is atan(0.6) =
     * 30.96 degrees off: outside, black. */
    light l = spot(v3(0, 2, 0), v3(0, -1, 0), 30, 0);
    light_env e = env_of(&l, 1, v3(0, 5, 0));
    material m = plain(0, 1, 0, 1);
    ASSERT_V3(light_shade(&e, &m, v3(1, 0, 0), v3(0, 1, 0)),
              0.894427f, 0.894427f, 0.894427f);
    ASSERT_V3(light_shade(&e, &m, v3(1.2f, 0, 0), v3(0, 1, 0)), 0, 0, 0);
    /* Just either side of the edge by the factor itself. */
    ck_assert_float_eq_tol(light_spot(&l, v3(-sinf(deg2rad(29.9f)),
                                             cosf(deg2rad(29.9f)), 0)),
                           1.0f, TOL);
    ck_assert_float_eq_tol(light_spot(&l, v3(-sinf(deg2rad(30.1f)),
                                             cosf(deg2rad(30.1f)), 0)),
                           0.0f, TOL);
}
END_TEST

START_TEST(spot_exponent)
{
    /* Exponent 2, 60 degrees off the axis (inside an 80 degree cone):
     * t = cos 60 = 1/2, spot = t^2 = 1/4. On the axis: 1^2 = 1. Point and
     * directional lights have spot = 1. */
    light l = spot(v3(0, 0, 0), v3(0, 0, -1), 80, 2);
    light p = make_light(LIGHT_POINT);
    ck_assert_float_eq_tol(light_spot(&l, off_axis(60)), 0.25f, TOL);
    ck_assert_float_eq_tol(light_spot(&l, off_axis(0)), 1.0f, TOL);
    ck_assert_float_eq_tol(light_spot(&p, off_axis(60)), 1.0f, TOL);
}
END_TEST

START_TEST(spot_inner_smoothstep)
{
    /* Cutoff 40, inner 20, exponent 0. 10 degrees off: t = cos 10 > cos 20,
     * full strength 1. At 40 degrees: t = cos 40, smoothstep = 0. A quarter
     * of the way from cos 40 to cos 20, t = 0.809456: x = 1/4 and
     * smoothstep = 3x^2 - 2x^3 = 3/16 - 2/64 = 10/64 = 0.15625. */
    light l = spot(v3(0, 0, 0), v3(0, 0, -1), 40, 0);
    float t = 0.809456f;
    l.has_inner = true;
    l.cos_inner = cosf(deg2rad(20));
    ck_assert_float_eq_tol(light_spot(&l, off_axis(10)), 1.0f, TOL);
    ck_assert_float_eq_tol(light_spot(&l, off_axis(40)), 0.0f, TOL);
    ck_assert_float_eq_tol(light_spot(&l, v3(-sqrtf(1 - t * t), 0, t)),
                           0.15625f, TOL);
}
END_TEST

START_TEST(spot_inner_wider_than_cutoff_is_hard_edge)
{
    /* inner 50 > cutoff 40 leaves no soft band: full light up to the
     * cutoff (35 degrees: 1), none beyond it (45 degrees: 0). */
    light l = spot(v3(0, 0, 0), v3(0, 0, -1), 40, 0);
    l.has_inner = true;
    l.cos_inner = cosf(deg2rad(50));
    ck_assert_float_eq_tol(light_spot(&l, off_axis(35)), 1.0f, TOL);
    ck_assert_float_eq_tol(light_spot(&l, off_axis(45)), 0.0f, TOL);
}
END_TEST

/* The highlight geometry: N = +Z; L at +45 degrees from N towards +X;
 * V at 30 degrees on the other side (towards -X). */
#define HL_N v3(0, 0, 1)
#define HL_L v3(sinf(deg2rad(45)), 0, cosf(deg2rad(45)))
#define HL_V v3(-sinf(deg2rad(30)), 0, cosf(deg2rad(30)))

START_TEST(phong_highlight)
{
    /* R = 2(N.L)N - L mirrors L to -45 degrees. R and V are 15 degrees
     * apart: s = cos^10(15) = 0.965926^10 = 0.707030. */
    ck_assert_float_eq_tol(light_specular(SPEC_PHONG, HL_N, HL_L, HL_V, 10),
                           0.707030f, TOL);
}
END_TEST

START_TEST(blinn_phong_highlight)
{
    /* H bisects L (+45) and V (-30): H is at +7.5 degrees, so
     * s = cos^10(7.5) = 0.991445^10 = 0.917668. Through light_shade with
     * k_s = 1 only and the eye along V from P: the same number. */
    light l = directional(v3_neg(HL_L));
    light_env e = env_of(&l, 1, v3_scale(HL_V, 3));
    material m = plain(0, 0, 1, 10);
    ck_assert_float_eq_tol(light_specular(SPEC_BLINN_PHONG, HL_N, HL_L, HL_V,
                                          10), 0.917668f, TOL);
    ASSERT_V3(light_shade(&e, &m, v3(0, 0, 0), HL_N),
              0.917668f, 0.917668f, 0.917668f);
}
END_TEST

START_TEST(zero_pow_zero_is_one)
{
    /* 0^0 = 1 and a negative base counts as 0. With p = 0, s = 1 wherever
     * N.L > 0, even where R.V = 0 (V = +X, R = L = +Z) or R.V < 0. */
    ck_assert_float_eq_tol(light_pow(0.0f, 0.0f), 1.0f, TOL);
    ck_assert_float_eq_tol(light_pow(-0.5f, 0.0f), 1.0f, TOL);
    ck_assert_float_eq_tol(light_pow(-0.5f, 2.0f), 0.0f, TOL);
    ck_assert_float_eq_tol(light_pow(0.5f, 2.0f), 0.25f, TOL);
    ck_assert_float_eq_tol(light_specular(SPEC_PHONG, v3(0, 0, 1), v3(0, 0, 1),
                                          v3(1, 0, 0), 0), 1.0f, TOL);
    ck_assert_float_eq_tol(light_specular(SPEC_PHONG, v3(0, 0, 1), v3(0, 0, 1),
                                          v3(0.6f, 0, -0.8f), 0), 1.0f, TOL);
    ck_assert_float_eq_tol(light_specular(SPEC_BLINN_PHONG, v3(0, 0, 1),
                                          v3(0, 0, 1), v3(1, 0, 0), 0),
                           1.0f, TOL);
}
END_TEST

START_TEST(light_behind_surface_is_dark)
{
    /* L = -Z against N = +Z: N.L = -1, so no diffuse, and s = 0 even with
     * p = 0 (otherwise 0^0 would light it). k_a = 0, so black. */
    light l = directional(v3(0, 0, 1));
    light_env e = env_of(&l, 1, v3(0, 0, 5));
    material m = plain(0, 1, 1, 0);
    ck_assert_float_eq_tol(light_specular(SPEC_PHONG, v3(0, 0, 1), v3(0, 0, -1),
                                          v3(0, 0, 1), 0), 0.0f, TOL);
    ASSERT_V3(light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1)), 0, 0, 0);
}
END_TEST

START_TEST(emission_and_global_ambient_unlit)
{
    /* No lights: emission (0.1,0.2,0.3) + k_a 0.5 * ambient (0.2,0.4,0.6)
     * = (0.2, 0.4, 0.6). A spot that misses P (it points away) adds
     * nothing, not even its own ambient. */
    light l = spot(v3(0, 1, 0), v3(0, 1, 0), 30, 0);
    light_env e = env_of(&l, 0, v3(0, 0, 5));
    material m = plain(0.5f, 1, 1, 8);
    l.ia = v3(1, 1, 1);
    m.emission = v3(0.1f, 0.2f, 0.3f);
    e.ambient = v3(0.2f, 0.4f, 0.6f);
    ASSERT_V3(light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1)), 0.2f, 0.4f, 0.6f);
    e.nlights = 1;
    ASSERT_V3(light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1)), 0.2f, 0.4f, 0.6f);
}
END_TEST

START_TEST(light_ambient_scaled_by_att_and_spot)
{
    /* A spot 2 away, attenuation [1,0,1]: att = 1/5; exponent 2 and P 60
     * degrees off its axis: spot = 1/4. It is behind the face (no diffuse
     * or specular), so only k_a * I_pa * att * spot = 0.5 * 1 * 0.05 =
     * 0.025 arrives. P = (sin 60, 0, -cos 60) * 2 from a spot at the origin
     * along -Z; L = (-sin 60, 0, cos 60), so N = -Z faces away from it. */
    light l = spot(v3(0, 0, 0), v3(0, 0, -1), 80, 2);
    light_env e = env_of(&l, 1, v3(0, 0, 5));
    material m = plain(0.5f, 1, 1, 8);
    l.ia = v3(1, 1, 1);
    l.att[2] = 1.0f;
    ASSERT_V3(light_shade(&e, &m, v3_scale(v3_neg(off_axis(60)), 2),
                          v3(0, 0, -1)), 0.025f, 0.025f, 0.025f);
}
END_TEST

START_TEST(lights_sum_linearly)
{
    /* k_a 0.2 * ambient 0.5 = 0.1 everywhere. Light A, red, N.L = 1:
     * (1,0,0). Light B, I_pd (0,0,2), 60 degrees off: (0,0,2 * 1/2).
     * Together: (1.1, 0.1, 1.1) = A alone + B alone - the unlit part. */
    light ls[2];
    light_env e = env_of(ls, 2, v3(0, 0, 5));
    material m = plain(0.2f, 1, 0, 1);
    vec3 both, a, b;
    ls[0] = directional(v3(0, 0, -1));
    ls[0].id = v3(1, 0, 0);
    ls[1] = directional(v3(-sinf(deg2rad(60)), 0, -cosf(deg2rad(60))));
    ls[1].id = v3(0, 0, 2);
    e.ambient = v3(0.5f, 0.5f, 0.5f);
    both = light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1));
    ASSERT_V3(both, 1.1f, 0.1f, 1.1f);
    e.nlights = 1;
    a = light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1));
    e.lights = ls + 1;
    b = light_shade(&e, &m, v3(0, 0, 0), v3(0, 0, 1));
    ASSERT_V3(v3_sub(v3_add(a, b), v3(0.1f, 0.1f, 0.1f)),
              both.x, both.y, both.z);
}
END_TEST

/* The next of a fixed sequence (a 64-bit LCG), in [-r, r]. */
static float next(uint64_t *state, float r)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return r * ((float)(*state >> 40) / (float)(1u << 23) - 1.0f);
}

static vec3 next3(uint64_t *state, float r)
{
    float x = next(state, r), y = next(state, r);
    return v3(x, y, next(state, r));
}

/* Four lights of every kind, coloured and falling off, a material with
 * every term: light_shade4 against four light_shade (and split) calls,
 * compared as bytes, for both specular models over points near and far,
 * normals of any length and facing, a point at a light and at the eye, a
 * normal that is not a number, and one to four points a call. */
START_TEST(four_points_at_once_give_the_bits_of_four_calls)
{
    light ls[4];
    material m = plain(0.3f, 0.7f, 0.45f, 37.0f);
    light_env e;
    uint64_t st = 99;
    int model, i, k, split;
    ls[0] = make_light(LIGHT_POINT);
    ls[0].position = v3(2, 3, 4);
    ls[0].att[1] = 0.05f;
    ls[0].att[2] = 0.01f;
    ls[0].ia = v3(0.1f, 0.2f, 0.05f);
    ls[1] = directional(v3(-0.3f, -1, -0.4f));
    ls[1].id = v3(0.9f, 0.8f, 0.7f);
    ls[2] = spot(v3(-3, 4, 2), v3(1, -1.2f, -0.5f), 35, 12);
    ls[2].has_inner = true;
    ls[2].cos_inner = cosf(deg2rad(20));
    ls[3] = spot(v3(0, 5, 0), v3(0, -1, 0), 60, 3);
    ls[3].has_inner = true; /* wider than the cutoff: a hard edge */
    ls[3].cos_inner = cosf(deg2rad(70));
    m.emission = v3(0.01f, 0.02f, 0.03f);
    m.kd = v3(0.7f, 0.5f, 0.2f);
    e = env_of(ls, 4, v3(0.5f, 1.5f, 6));
    e.ambient = v3(0.05f, 0.06f, 0.07f);
    for (model = 0; model < 2; model++)
        for (i = 0; i < 4000; i++) {
            vec3 P[4], N[4], out[4], add[4], want, want_add;
            e.specular = model ? SPEC_PHONG : SPEC_BLINN_PHONG;
            for (k = 0; k < 4; k++) {
                P[k] = next3(&st, i % 3 ? 3.0f : 40.0f);
                N[k] = i % 7 ? v3_norm(next3(&st, 1.0f)) : next3(&st, 2.0f);
            }
            if (i == 1) P[0] = ls[0].position;
            if (i == 2) P[1] = e.eye;
            if (i == 3) N[2] = v3(0, 0, 0);
            if (i == 4) N[0] = v3(NAN, 0, 1);
            for (split = 0; split < 2; split++) {
                int count = 1 + i % 4;
                light_shade4(&e, &m, count, P, N, out, split ? add : NULL);
                for (k = 0; k < count; k++) {
                    if (split) {
                        light_shade_split(&e, &m, P[k], N[k], &want, &want_add);
                        ck_assert_mem_eq(&add[k], &want_add, sizeof want_add);
                    } else {
                        want = light_shade(&e, &m, P[k], N[k]);
                    }
                    ck_assert_mem_eq(&out[k], &want, sizeof want);
                }
            }
        }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("light");
    ts_add(s, "lambert_cosine_law", lambert_cosine_law, 0);
    ts_add(s, "attenuation_factor", attenuation_factor, 0);
    ts_add(s, "spot_cone_edge", spot_cone_edge, 0);
    ts_add(s, "spot_exponent", spot_exponent, 0);
    ts_add(s, "spot_inner_smoothstep", spot_inner_smoothstep, 0);
    ts_add(s, "spot_inner_wider_than_cutoff_is_hard_edge",
           spot_inner_wider_than_cutoff_is_hard_edge, 0);
    ts_add(s, "phong_highlight", phong_highlight, 0);
    ts_add(s, "blinn_phong_highlight", blinn_phong_highlight, 0);
    ts_add(s, "zero_pow_zero_is_one", zero_pow_zero_is_one, 0);
    ts_add(s, "light_behind_surface_is_dark", light_behind_surface_is_dark, 0);
    ts_add(s, "emission_and_global_ambient_unlit",
           emission_and_global_ambient_unlit, 0);
    ts_add(s, "light_ambient_scaled_by_att_and_spot",
           light_ambient_scaled_by_att_and_spot, 0);
    ts_add(s, "lights_sum_linearly", lights_sum_linearly, 0);
    ts_add(s, "four_at_once", four_points_at_once_give_the_bits_of_four_calls, 0);
    return ts_run(s);
}
