/* --probe: the options it goes with, and the report printed for each
 * frame probed. */
#include <stdio.h>
#include "cli.h"

/* sl_probe.shading of a Gouraud polygon (sl_shading_name(1)). */
enum { SHADING_GOURAUD = 1 };

int cli_check_probe(const cli *c)
{
    if (!c->probe || c->view == SL_VIEW_LIT) return 0;
    cli_usage_error("--probe explains the lit image, not the %s view", sl_view_name((int)c->view));
    return -1;
}

/* " a b c" with %.Nf each. */
static void put3(const char *label, const float *v, int digits)
{
    printf("%s %.*f %.*f %.*f", label, digits, v[0], digits, v[1], digits, v[2]);
}

/* The geometry lines: which polygon, its normal and position, and the
 * texture there. */
static void print_surface(const sl_probe *p)
{
    if (p->object_name) printf("  object %d '%s'", p->object, p->object_name);
    else printf("  object %d (unnamed)", p->object);
    printf(", face %ld, %s%s\n", p->face, sl_shading_name(p->shading),
           p->back ? ", back face lit with -N" : "");
    put3("  normal", p->normal, 3);
    put3("   position", p->position, 3);
    putchar('\n');
    if (!p->textured) return;
    printf("  uv %.3f %.3f   lod %.2f", p->uv[0], p->uv[1], p->lod);
    put3("   texel", p->texel, 4);
    putchar('\n');
}

/* The terms, one line for the unlit ones and one per light. */
static void print_terms(const sl_probe *p)
{
    int k;
    put3("  emission", p->emission, 4);
    put3("   ambient", p->ambient, 4);
    putchar('\n');
    for (k = 0; k < p->nlights && k < SL_PROBE_LIGHTS; k++) {
        const sl_probe_light *l = &p->lights[k];
        printf("  light %d %s:", k, sl_light_name(l->type));
        put3(" ambient", l->ambient, 4);
        put3("  diffuse", l->diffuse, 4);
        put3("  specular", l->specular, 4);
        printf("  att %.4f  spot %.4f\n", l->att, l->spot);
    }
    if (p->nlights > SL_PROBE_LIGHTS)
        printf("  (%d more lights are in the sum, not listed)\n", p->nlights - SL_PROBE_LIGHTS);
}

/* The sum against what the shader wrote, the pixel when it is the mean
 * of several samples (or nothing was drawn at its sample), and the pixel
 * as the output file stores it. */
static void print_values(const sl_probe *p)
{
    int gouraud = p->shading == SHADING_GOURAUD;
    if (p->hit) {
        put3("  sum", p->sum, 4);
        fputs(gouraud ? ";" : " =", stdout);
        if (p->samples > 1) printf(" sample %d,%d", p->sample_x, p->sample_y);
        else fputs(" written", stdout);
        put3("", p->sample, 4);
        puts(gouraud ? " (interpolated from the vertices)" : "");
    }
    if (p->samples > 1 || !p->hit) {
        put3("  written", p->pixel, 4);
        if (p->samples > 1) printf(" (the mean of %dx%d samples)", p->samples, p->samples);
        putchar('\n');
    }
    if (p->output_exr)
        printf("  stored (exr %s) %.9g %.9g %.9g\n", p->exr_float ? "float" : "half",
               p->exr[0], p->exr[1], p->exr[2]);
    else
        printf("  stored (png %d-bit %s) %u %u %u\n", p->png_bits,
               p->png_srgb ? "srgb" : "linear", p->png[0], p->png[1], p->png[2]);
}

void cli_print_probe(const sl_probe *p, const char *output, int frame)
{
    printf("probe %d,%d of %s (frame %d):", p->x, p->y, output, frame);
    if (!p->hit) {
        printf(" background\n");
    } else {
        putchar('\n');
        print_surface(p);
        print_terms(p);
    }
    print_values(p);
    fflush(stdout);
}
