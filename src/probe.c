/* The pixel probe: the sample a pixel is explained by, and the report on
 * it once the frame is rendered. The terms come from light_probe, the
 * lighting equation's own code, and the stored values from the writers'
 * (img_png_level, img_half_value). */
#include <string.h>
#include "error.h"
#include "probe.h"

int probe_aim(sl_probe *p, const render_settings *r, int n, shade_probe *h,
              sl_error *err)
{
    int x = p->x, y = p->y;
    memset(p, 0, sizeof *p);
    p->x = x;
    p->y = y;
    p->width = r->width;
    p->height = r->height;
    p->samples = n;
    if (x < 0 || y < 0 || x >= r->width || y >= r->height)
        return err_set(err, NULL, 0, 0, NULL,
                       "probe pixel %d,%d is outside the %dx%d image (0,0 to %d,%d)",
                       x, y, r->width, r->height, r->width - 1, r->height - 1);
    memset(h, 0, sizeof *h);
    h->x = p->sample_x = x * n + n / 2;
    h->y = p->sample_y = y * n + n / 2;
    return 0;
}

static void put3(float *d, vec3 v)
{
    d[0] = v.x;
    d[1] = v.y;
    d[2] = v.z;
}

/* Where the sample was lit: the shader's point, or for Gouraud, which
 * lights only its vertices, the point the sample sees at the depth the
 * raster interpolated there (sample centres at +0.5, row 0 at the top). */
static vec3 probe_position(const shade_probe *h, const geo_setup *s)
{
    float x = 2.0f * ((float)h->x + 0.5f) / (float)s->width - 1.0f;
    float y = 1.0f - 2.0f * ((float)h->y + 0.5f) / (float)s->height;
    return h->has_pos ? h->pos : cam_unproject(s->cam, x, y, (float)h->z);
}

void probe_report(sl_probe *p, const shade_probe *h, const scn_frame *f,
                  const geo_setup *s, const geo_frame *g, const img *out)
{
    size_t i = (size_t)p->y * (size_t)out->width + (size_t)p->x;
    light_part parts[SL_PROBE_LIGHTS];
    const geo_origin *o;
    vec3 P, T, e, a;
    int k;
    memcpy(p->pixel, out->rgba + 4 * i, sizeof p->pixel);
    p->hit = h->hit;
    if (!h->hit) return;
    o = &g->origin[h->poly];
    p->object = (int)o->object;
    p->object_name = f->objects[o->object].name;
    p->face = (long)o->face;
    p->shading = (int)h->surf->mode;
    p->back = h->surf->flip;
    P = probe_position(h, s);
    put3(p->normal, h->normal);
    put3(p->position, P);
    p->textured = h->textured;
    T = h->textured ? h->T : v3(1, 1, 1);
    if (h->textured) {
        p->uv[0] = h->u;
        p->uv[1] = h->v;
        p->lod = h->lod;
        put3(p->texel, T);
    }
    put3(p->sum, light_probe(s->env, h->surf->mat, P, h->normal, T, &e, &a, parts,
                             SL_PROBE_LIGHTS));
    put3(p->emission, e);
    put3(p->ambient, a);
    p->nlights = s->env->nlights;
    for (k = 0; k < p->nlights && k < SL_PROBE_LIGHTS; k++) {
        sl_probe_light *l = &p->lights[k];
        l->type = (int)s->env->lights[k].type;
        put3(l->ambient, parts[k].ambient);
        put3(l->diffuse, parts[k].diffuse);
        put3(l->specular, parts[k].specular);
        l->att = parts[k].att;
        l->spot = parts[k].spot;
    }
    put3(p->sample, h->colour);
}

void probe_encode(sl_probe *p, const img_format *fmt)
{
    const img_srgb8 *srgb8 = img_srgb8_for(fmt);
    int c;
    p->png_bits = fmt->png_bits;
    p->png_srgb = fmt->srgb;
    p->exr_float = fmt->exr_float;
    for (c = 0; c < 3; c++) {
        p->png[c] = img_png_level(p->pixel[c], fmt, srgb8);
        p->exr[c] = fmt->exr_float ? p->pixel[c] : img_half_value(p->pixel[c]);
    }
}
