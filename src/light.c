/* The lighting equation of the scene format ("The lighting equation" in
 * scene-format.md): pure functions of their arguments, float maths, no
 * allocation, so light_shade can run once per pixel on many threads. */
#include <string.h>
#include "hot.h"
#include "light.h"

/* light_attenuation, light_spot and light_specular, which the tests pin,
 * call the inline bodies that light_terms uses: lighting a pixel makes no
 * calls but powf's (light_terms is HOT_INLINE: it runs for every light at
 * every pixel). */

/* The distance factor 1 / (c + l d + q d^2); directional lights are at
 * infinity and do not fall off. A zero denominator gives +inf, as the
 * formula does: keeping c + l d + q d^2 positive is the scene's business. */
static inline float attenuation(const light *l, float d)
{
    if (l->type == LIGHT_DIRECTIONAL) return 1.0f;
    return 1.0f / (l->att[0] + (l->att[1] + l->att[2] * d) * d);
}

float light_attenuation(const light *l, float d)
{
    return attenuation(l, d);
}

/* smoothstep(e0, e1, x) of GLSL; an edge width of zero or less (an inner
 * angle not inside the cutoff) degenerates to a hard step at e0. */
static float smoothstep(float e0, float e1, float x)
{
    float t;
    if (e1 <= e0) return x >= e0 ? 1.0f : 0.0f;
    t = (x - e0) / (e1 - e0);
    t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
    return t * t * (3.0f - 2.0f * t);
}

/* The spot factor: t = max(-L.D, 0) is the cosine of the angle between the
 * spot's axis and the ray to the surface; outside the cone (t below
 * cos(cutoff)) there is no light at all. */
static inline float spot_factor(const light *l, vec3 L)
{
    float t, s;
    if (l->type != LIGHT_SPOT) return 1.0f;
    t = -v3_dot(L, l->direction);
    if (t < 0.0f) t = 0.0f;
    if (t < l->cos_cutoff) return 0.0f;
    s = light_pow(t, l->exponent);
    if (l->has_inner) s *= smoothstep(l->cos_cutoff, l->cos_inner, t);
    return s;
}

float light_spot(const light *l, vec3 L)
{
    return spot_factor(l, L);
}

/* The specular term s. A surface facing away from the light gets none, so
 * a highlight can never show through from behind. */
static inline float specular(spec_model m, vec3 N, vec3 L, vec3 V, float p)
{
    float ndl = v3_dot(N, L);
    float c;
    if (ndl <= 0.0f) return 0.0f;
    if (m == SPEC_PHONG) {
        vec3 R = v3_sub(v3_scale(N, 2.0f * ndl), L);
        c = v3_dot(R, V);
    } else {
        c = v3_dot(N, v3_norm(v3_add(L, V)));
    }
    return light_pow(c, p);
}

float light_specular(spec_model m, vec3 N, vec3 L, vec3 V, float p)
{
    return specular(m, N, L, V, p);
}

/* The unit vector from P towards the light, with the distance to it in *d
 * (0 for directional lights, where only the direction matters). One sqrt
 * serves both. A point exactly at the light gets L = 0: no diffuse, no
 * specular, and outside any spot cone. */
static inline vec3 light_dir(const light *l, vec3 P, float *d)
{
    vec3 to;
    if (l->type == LIGHT_DIRECTIONAL) {
        *d = 0.0f;
        return v3_neg(l->direction);
    }
    to = v3_sub(l->position, P);
    *d = v3_len(to);
    return *d > 0.0f ? v3_scale(to, 1.0f / *d) : to;
}

/* Light l's ambient, diffuse and specular terms at P, before att * spot,
 * which come back as *att and *spot (att even outside the cone, for the
 * probe; the product is the same either way). Returns 0 when P is outside
 * a spot's cone: nothing of l arrives, and the powf of the specular term
 * is skipped. */
static HOT_INLINE int light_terms(const light_env *env, const material *mat,
                       const light *l, vec3 P, vec3 N, vec3 V, vec3 t[3],
                       float *att, float *spot)
{
    float d, ndl, s;
    vec3 L = light_dir(l, P, &d);
    *spot = spot_factor(l, L);
    *att = attenuation(l, d);
    if (*spot == 0.0f) return 0;
    ndl = v3_dot(N, L);
    ndl = ndl > 0.0f ? ndl : 0.0f;
    s = specular(env->specular, N, L, V, mat->shininess);
    t[0] = v3_mul(mat->ka, l->ia);
    t[1] = v3_scale(v3_mul(mat->kd, l->id), ndl);
    t[2] = v3_scale(v3_mul(mat->ks, l->is), s);
    return 1;
}

/* The colour at P: emission and global ambient unlit, then each light's
 * ambient, diffuse and specular terms scaled by att * spot and summed. */
vec3 light_shade(const light_env *env, const material *mat, vec3 P, vec3 N)
{
    vec3 V = v3_norm(v3_sub(env->eye, P)), t[3];
    vec3 c = v3_add(mat->emission, v3_mul(mat->ka, env->ambient));
    float att, spot;
    int i;
    for (i = 0; i < env->nlights; i++) {
        if (light_terms(env, mat, &env->lights[i], P, N, V, t, &att, &spot))
            c = v3_add(c, v3_scale(v3_add(t[0], v3_add(t[1], t[2])), spot * att));
    }
    return c;
}

void light_shade_split(const light_env *env, const material *mat, vec3 P,
                       vec3 N, vec3 *mul, vec3 *add)
{
    vec3 V = v3_norm(v3_sub(env->eye, P)), t[3];
    float att, spot, f;
    int i;
    *mul = v3_mul(mat->ka, env->ambient);
    *add = mat->emission;
    for (i = 0; i < env->nlights; i++) {
        if (!light_terms(env, mat, &env->lights[i], P, N, V, t, &att, &spot)) continue;
        f = spot * att;
        *mul = v3_add(*mul, v3_scale(v3_add(t[0], t[1]), f));
        *add = v3_add(*add, v3_scale(t[2], f));
    }
}

/* The terms one by one, as light_shade_split finds them: the same
 * light_terms, with T applied where the split's mul part takes it. */
vec3 light_probe(const light_env *env, const material *mat, vec3 P, vec3 N,
                 vec3 T, vec3 *emission, vec3 *ambient, light_part *parts,
                 int max)
{
    vec3 V = v3_norm(v3_sub(env->eye, P)), t[3], sum;
    int i;
    *emission = mat->emission;
    *ambient = v3_mul(T, v3_mul(mat->ka, env->ambient));
    sum = v3_add(*emission, *ambient);
    for (i = 0; i < env->nlights; i++) {
        light_part p;
        float f;
        memset(&p, 0, sizeof p);
        if (light_terms(env, mat, &env->lights[i], P, N, V, t, &p.att, &p.spot)) {
            f = p.spot * p.att;
            p.ambient = v3_mul(T, v3_scale(t[0], f));
            p.diffuse = v3_mul(T, v3_scale(t[1], f));
            p.specular = v3_scale(t[2], f);
        }
        sum = v3_add(sum, v3_add(p.ambient, v3_add(p.diffuse, p.specular)));
        if (i < max) parts[i] = p;
    }
    return sum;
}
