/* The lighting equation of the scene format, as pure functions (light_). */
#ifndef SL_LIGHT_H
#define SL_LIGHT_H

#include <math.h>
#include <stdbool.h>
#include "texture.h"
#include "vec.h"

typedef enum { SPEC_BLINN_PHONG, SPEC_PHONG } spec_model;
/* Named in this order by scn_light_types (model.h). */
typedef enum { LIGHT_POINT, LIGHT_DIRECTIONAL, LIGHT_SPOT, LIGHT_TYPE_COUNT } light_type;

/* Material coefficients k_a, k_d, k_s, emission and the exponent p, and
 * the texture whose colour multiplies k_a and k_d (NULL: none). */
typedef struct material {
    vec3 ka, kd, ks, emission;
    float shininess;
    bool two_sided;
    const tex *texture;
    tex_sampler sampler;
} material;

/* A light as the equation needs it: intensities already multiplied by the
 * light's `intensity`, direction normalised, angles as cosines. */
typedef struct light {
    light_type type;
    vec3 ia, id, is;      /* I_pa, I_pd, I_ps */
    vec3 position;        /* point, spot */
    vec3 direction;       /* directional, spot: unit, the way light travels */
    float att[3];         /* c, l, q */
    float cos_cutoff;     /* spot */
    float exponent;       /* spot */
    bool has_inner;       /* spot */
    float cos_inner;      /* spot, when has_inner */
} light;

/* Everything the equation needs besides the surface point. */
typedef struct light_env {
    const light *lights;
    int nlights;
    vec3 ambient;         /* the scene's global ambient */
    spec_model specular;
    vec3 eye;             /* world-space eye point (local viewer) */
} light_env;

/* base^p with 0^0 = 1 and a negative base taken as 0. C99 Annex F
 * defines pow(x, 0) as 1 for every x, which gives the format's 0^0 = 1
 * without a branch. Inline: it runs per light at every sample, in
 * light.c and light4.c. */
static inline float light_pow(float base, float p)
{
    return powf(base > 0.0f ? base : 0.0f, p);
}
/* 1 / (c + l d + q d^2) for point and spot lights, 1 for directional. */
float light_attenuation(const light *l, float d);
/* The spot factor for unit L pointing from the surface to the light;
 * 1 for point and directional lights. */
float light_spot(const light *l, vec3 L);
/* The specular term s for unit N, L, V (0 when N.L <= 0). */
float light_specular(spec_model m, vec3 N, vec3 L, vec3 V, float p);
/* The colour at world point P with unit normal N. */
vec3 light_shade(const light_env *env, const material *mat, vec3 P, vec3 N);

/* The same in the two parts a texture colour T splits it into (colour =
 * add + T * mul): mul the ambient and diffuse terms that T multiplies
 * (through k_a and k_d), add the emission and the specular terms. */
void light_shade_split(const light_env *env, const material *mat, vec3 P,
                       vec3 N, vec3 *mul, vec3 *add);

/* light_shade of the count (1 to 4) points P[k] with unit normals N[k]
 * into out[k]; with add non-NULL light_shade_split instead, mul into
 * out[k] and add into add[k]. The bits count calls give, found four at a
 * time (light4.c). */
void light_shade4(const light_env *env, const material *mat, int count, const vec3 *P,
                  const vec3 *N, vec3 *out, vec3 *add);

/* One light's part of the colour at a point, as the probe shows it: its
 * ambient, diffuse and specular terms each already times att * spot, so
 * that the three add up to what the light gives, and those factors. */
typedef struct light_part {
    vec3 ambient, diffuse, specular;
    float att, spot;
} light_part;

/* The equation at P with unit normal N term by term, the texture colour T
 * (1, 1, 1 untextured) multiplying the terms k_a and k_d are in: the
 * emission and the global ambient term into *emission and *ambient, light
 * i's part into parts[i] for i < max. Returns the sum over every light,
 * which is light_shade's colour (add + T * mul of light_shade_split) but
 * for the order of the float additions. */
vec3 light_probe(const light_env *env, const material *mat, vec3 P, vec3 N,
                 vec3 T, vec3 *emission, vec3 *ambient, light_part *parts,
                 int max);

#endif
