/* The lighting equation at four points at once (light_shade4, light.h).
 *
 * With SSE2 (every x86-64 build) each lane of a vector holds one point's
 * value, and every operation of light_shade and light_shade_split is
 * made lane by lane in the same order: float addition, multiplication,
 * division and square root are exactly rounded, so each lane gets the
 * bits the scalar functions give (tests/check_light.c compares them). A
 * branch of the scalar code becomes a select of the lane's value; powf
 * and the spot factor stay scalar, per lane, and only for lanes that use
 * them. Elsewhere the points go through the scalar functions. */
#include "light.h"
#if defined(__SSE2__)
#include <emmintrin.h>

/* A vec3 in each of four lanes. */
typedef struct v3x4 {
    __m128 x, y, z;
} v3x4;

/* v[0 .. n-1] in lanes 0 .. n-1, the first again in the lanes after. */
static inline v3x4 lanes(const vec3 *v, int n)
{
    const vec3 *a = &v[0], *b = &v[n > 1], *c = &v[n > 2 ? 2 : 0], *d = &v[n > 3 ? 3 : 0];
    v3x4 r;
    r.x = _mm_setr_ps(a->x, b->x, c->x, d->x);
    r.y = _mm_setr_ps(a->y, b->y, c->y, d->y);
    r.z = _mm_setr_ps(a->z, b->z, c->z, d->z);
    return r;
}

static inline v3x4 all(vec3 v)
{
    v3x4 r;
    r.x = _mm_set1_ps(v.x);
    r.y = _mm_set1_ps(v.y);
    r.z = _mm_set1_ps(v.z);
    return r;
}

/* Lanes 0 .. n-1 of a into out. */
static inline void unlanes(v3x4 a, vec3 *out, int n)
{
    float x[4], y[4], z[4];
    int k;
    _mm_storeu_ps(x, a.x);
    _mm_storeu_ps(y, a.y);
    _mm_storeu_ps(z, a.z);
    for (k = 0; k < n; k++) out[k] = v3(x[k], y[k], z[k]);
}

static inline v3x4 add3(v3x4 a, v3x4 b)
{
    v3x4 r = {_mm_add_ps(a.x, b.x), _mm_add_ps(a.y, b.y), _mm_add_ps(a.z, b.z)};
    return r;
}

static inline v3x4 sub3(v3x4 a, v3x4 b)
{
    v3x4 r = {_mm_sub_ps(a.x, b.x), _mm_sub_ps(a.y, b.y), _mm_sub_ps(a.z, b.z)};
    return r;
}

static inline v3x4 scale3(v3x4 a, __m128 s)
{
    v3x4 r = {_mm_mul_ps(a.x, s), _mm_mul_ps(a.y, s), _mm_mul_ps(a.z, s)};
    return r;
}

/* m ? a : b, lane by lane (m all ones or all zeros). */
static inline __m128 pick(__m128 m, __m128 a, __m128 b)
{
    return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
}

static inline v3x4 pick3(__m128 m, v3x4 a, v3x4 b)
{
    v3x4 r = {pick(m, a.x, b.x), pick(m, a.y, b.y), pick(m, a.z, b.z)};
    return r;
}

/* v3_dot: (x x' + y y') + z z'. */
static inline __m128 dot3(v3x4 a, v3x4 b)
{
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a.x, b.x), _mm_mul_ps(a.y, b.y)),
                      _mm_mul_ps(a.z, b.z));
}

/* v3_norm, its length in *len: a / |a|, a itself where |a| is 0. */
static inline v3x4 norm3(v3x4 a, __m128 *len)
{
    __m128 l = _mm_sqrt_ps(dot3(a, a));
    __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), l);
    if (len) *len = l;
    return pick3(_mm_cmpgt_ps(l, _mm_setzero_ps()), scale3(a, inv), a);
}

/* light_pow(base, p) in the lanes of live, 0 in the others. */
static inline __m128 pow4(__m128 base, float p, __m128 live)
{
    float b[4], r[4];
    int m = _mm_movemask_ps(live), k;
    _mm_storeu_ps(b, base);
    for (k = 0; k < 4; k++) r[k] = m >> k & 1 ? light_pow(b[k], p) : 0.0f;
    return _mm_loadu_ps(r);
}

/* smoothstep(e0, e1, x) as light.c makes it (e1 > e0). */
static inline __m128 smooth4(float e0, float e1, __m128 x)
{
    __m128 t = _mm_div_ps(_mm_sub_ps(x, _mm_set1_ps(e0)), _mm_set1_ps(e1 - e0));
    t = pick(_mm_cmplt_ps(t, _mm_setzero_ps()), _mm_setzero_ps(),
             pick(_mm_cmpgt_ps(t, _mm_set1_ps(1.0f)), _mm_set1_ps(1.0f), t));
    return _mm_mul_ps(_mm_mul_ps(t, t),
                      _mm_sub_ps(_mm_set1_ps(3.0f), _mm_mul_ps(_mm_set1_ps(2.0f), t)));
}

/* One light at the four points with its powers still to take: powf is
 * called between the vector passes, not inside them, where every vector
 * held in a register would be saved around each call. */
typedef struct lane_light {
    __m128 att, ndl;        /* ndl: N.L, not yet clamped */
    __m128 spot_base, spot_in, edge; /* spots: max(-L.D, 0), inside the
                                      * cutoff, the inner edge's factor */
    __m128 spec_base, spec_live;     /* the specular power's base; N.L > 0
                                      * or not a number */
    __m128 spot, spec;      /* the powers' results */
} lane_light;

/* Lights are taken this many at a time. */
enum { LANE_LIGHTS = 8 };

/* The first pass for light l: everything before a power. */
static void lane_setup(const light_env *env, const light *l, v3x4 P, v3x4 N, v3x4 V,
                       lane_light *q)
{
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    __m128 d = zero;
    v3x4 L;
    if (l->type == LIGHT_DIRECTIONAL) L = all(v3_neg(l->direction));
    else L = norm3(sub3(all(l->position), P), &d);
    q->att = l->type == LIGHT_DIRECTIONAL
                 ? one
                 : _mm_div_ps(one, _mm_add_ps(_mm_set1_ps(l->att[0]),
                                              _mm_mul_ps(_mm_add_ps(_mm_set1_ps(l->att[1]),
                                                                    _mm_mul_ps(_mm_set1_ps(l->att[2]), d)),
                                                         d)));
    if (l->type == LIGHT_SPOT) {
        /* t = max(-L.D, 0): 0 below the cutoff, else t^exponent times the
         * inner edge's smoothstep (a hard step when it has no width) */
        __m128 t = _mm_xor_ps(dot3(L, all(l->direction)), _mm_set1_ps(-0.0f));
        t = pick(_mm_cmplt_ps(t, zero), zero, t);
        q->spot_base = t;
        q->spot_in = _mm_cmpnlt_ps(t, _mm_set1_ps(l->cos_cutoff));
        if (!l->has_inner) q->edge = one;
        else if (l->cos_inner <= l->cos_cutoff)
            q->edge = _mm_and_ps(_mm_cmpge_ps(t, _mm_set1_ps(l->cos_cutoff)), one);
        else q->edge = smooth4(l->cos_cutoff, l->cos_inner, t);
    }
    q->ndl = dot3(N, L);
    /* specular: none where N.L <= 0 (not where it is NaN) */
    q->spec_live = _mm_cmpnle_ps(q->ndl, zero);
    if (env->specular == SPEC_PHONG) {
        v3x4 R = sub3(scale3(N, _mm_mul_ps(_mm_set1_ps(2.0f), q->ndl)), L);
        q->spec_base = dot3(R, V);
    } else {
        q->spec_base = dot3(N, norm3(add3(L, V), NULL));
    }
}

/* The second pass: the spot factor, then the specular power where the
 * light arrives (a spot factor other than 0). */
static void lane_powers(const material *mat, const light *l, lane_light *q)
{
    if (l->type == LIGHT_SPOT) {
        q->spot = pow4(q->spot_base, l->exponent, q->spot_in);
        if (l->has_inner) q->spot = _mm_mul_ps(q->spot, q->edge);
    } else {
        q->spot = _mm_set1_ps(1.0f);
    }
    q->spec = pow4(q->spec_base, mat->shininess,
                   _mm_and_ps(q->spec_live, _mm_cmpneq_ps(q->spot, _mm_setzero_ps())));
}

/* The third pass: light l's terms, as light_terms makes them, added to c
 * (and a, split) where it arrives, scaled by att * spot. */
static void lane_add(const material *mat, const light *l, const lane_light *q, v3x4 *c,
                     v3x4 *a)
{
    const __m128 zero = _mm_setzero_ps();
    __m128 on = _mm_cmpneq_ps(q->spot, zero), f = _mm_mul_ps(q->spot, q->att);
    __m128 ndl = pick(_mm_cmpgt_ps(q->ndl, zero), q->ndl, zero);
    v3x4 t0 = all(v3_mul(mat->ka, l->ia));
    v3x4 t1 = scale3(all(v3_mul(mat->kd, l->id)), ndl);
    v3x4 t2 = scale3(all(v3_mul(mat->ks, l->is)), q->spec);
    if (a) {
        *c = pick3(on, add3(*c, scale3(add3(t0, t1), f)), *c);
        *a = pick3(on, add3(*a, scale3(t2, f)), *a);
    } else {
        *c = pick3(on, add3(*c, scale3(add3(t0, add3(t1, t2)), f)), *c);
    }
}

void light_shade4(const light_env *env, const material *mat, int count, const vec3 *P,
                  const vec3 *N, vec3 *out, vec3 *add)
{
    v3x4 p = lanes(P, count), n = lanes(N, count), V = norm3(sub3(all(env->eye), p), NULL);
    v3x4 c = all(add ? v3_mul(mat->ka, env->ambient)
                     : v3_add(mat->emission, v3_mul(mat->ka, env->ambient)));
    v3x4 a = all(mat->emission);
    lane_light q[LANE_LIGHTS];
    int i0, i, n1;
    for (i0 = 0; i0 < env->nlights; i0 += LANE_LIGHTS) {
        const light *l = env->lights + i0;
        n1 = env->nlights - i0 < LANE_LIGHTS ? env->nlights - i0 : LANE_LIGHTS;
        for (i = 0; i < n1; i++) lane_setup(env, &l[i], p, n, V, &q[i]);
        for (i = 0; i < n1; i++) lane_powers(mat, &l[i], &q[i]);
        for (i = 0; i < n1; i++) lane_add(mat, &l[i], &q[i], &c, add ? &a : NULL);
    }
    unlanes(c, out, count);
    if (add) unlanes(a, add, count);
}

#else

void light_shade4(const light_env *env, const material *mat, int count, const vec3 *P,
                  const vec3 *N, vec3 *out, vec3 *add)
{
    int k;
    for (k = 0; k < count; k++) {
        if (add) light_shade_split(env, mat, P[k], N[k], &out[k], &add[k]);
        else out[k] = light_shade(env, mat, P[k], N[k]);
    }
}

#endif
