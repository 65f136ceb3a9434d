/* The pixel probe (sl_probe, --probe): the polygon, the terms of the
 * lighting equation and the stored value it reports for a pixel, checked
 * against the image, the files written and the equation written out
 * here. Scenes are written into $BUILD/tests/tmp/probe and rendered
 * through the public API and $BUILD/scanlit. Run from the project root. */
#include <check.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "scanlit.h"
#include "testexr.h"
#include "testpng.h"
#include "testsuite.h"

static char tmp[512];

/* tmp/name into buf. */
static const char *at(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", tmp, name);
    return buf;
}

/* Writes text as name and loads it, which must succeed. */
static sl_scene *load(const char *name, const char *text)
{
    char p[600];
    sl_diag d;
    sl_scene *s;
    ck_assert_int_eq(tp_write(at(p, sizeof p, name), text), 0);
    sl_diag_init(&d);
    s = sl_scene_load(p, NULL, &d);
    ck_assert_msg(s != NULL, "%s", d.count ? d.items[0].message : "?");
    sl_diag_free(&d);
    return s;
}

/* Renders frame 1 of job 0 of s probing pixel (x, y) into p. */
static sl_image *probed(const sl_scene *s, int x, int y, sl_probe *p)
{
    sl_render_options opt;
    sl_error e;
    sl_image *im;
    memset(&opt, 0, sizeof opt);
    memset(p, 0, sizeof *p);
    p->x = x;
    p->y = y;
    opt.probe = p;
    im = sl_render(s, 0, 1, &opt, NULL, &e);
    ck_assert_msg(im != NULL, "%s", e.message);
    return im;
}

/* Channel c of pixel (x, y). */
static float chan(const sl_image *im, int x, int y, int c)
{
    return sl_image_pixels(im)[4 * ((size_t)y * (size_t)sl_image_width(im) + (size_t)x) + (size_t)c];
}

static void assert_near3(const float *got, const double *want, double tol, const char *what)
{
    int c;
    for (c = 0; c < 3; c++)
        ck_assert_msg(fabs(got[c] - want[c]) <= tol, "%s[%d] = %.9g, want %.9g", what, c,
                      got[c], want[c]);
}

static void assert_same3(const float *got, const float *want, double tol, const char *what)
{
    double w[3];
    int c;
    for (c = 0; c < 3; c++) w[c] = want[c];
    assert_near3(got, w, tol, what);
}

/* The test scene: a 32 x 32 orthographic view of the square -1..1 in the
 * plane z = 0 facing the camera at z = 5, so pixel (X, Y) sees the point
 * (-1 + (X + 1/2) / 16, 1 - (Y + 1/2) / 16, 0) with normal (0, 0, 1); a
 * point light with attenuation and an ambient part, and a directional
 * light. %s: extra render keys, extra material keys, the shading. */
static const char square[] =
    "{\"render\": {\"width\": 32, \"height\": 32 %s},"
    " \"camera\": {\"type\": \"orthographic\", \"height\": 2, \"position\": [0, 0, 5],"
    "   \"target\": [0, 0, 0]},"
    " \"ambient\": 0.2,"
    " \"materials\": {\"m\": {\"diffuse\": [0.8, 0.6, 0.4], \"specular\": 0.5,"
    "   \"shininess\": 10, \"emission\": 0.05 %s}},"
    " \"lights\": [{\"type\": \"point\", \"position\": [1, 0.5, 2],"
    "   \"attenuation\": [1, 0.2, 0.05], \"ambient\": 0.1},"
    "  {\"type\": \"directional\", \"direction\": [0, -1, -1], \"color\": 0.5}],"
    " \"objects\": [{\"name\": \"square\", \"mesh\": {\"positions\": [-1,-1,0, 1,-1,0, 1,1,0, -1,1,0],"
    "   \"uvs\": [0,0, 1,0, 1,1, 0,1], \"faces\": [[0,1,2,3]]}, \"material\": \"m\","
    "   \"shading\": \"%s\"}]}";

static sl_scene *square_scene(const char *name, const char *render, const char *mat,
                              const char *shading)
{
    char text[4096];
    snprintf(text, sizeof text, square, render, mat, shading);
    return load(name, text);
}

/* What pixel (x, y) of the square sees. */
static void square_point(int x, int y, double P[3])
{
    P[0] = -1 + (x + 0.5) / 16;
    P[1] = 1 - (y + 0.5) / 16;
    P[2] = 0;
}

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void unit(double *a)
{
    double l = sqrt(dot(a, a));
    a[0] /= l;
    a[1] /= l;
    a[2] /= l;
}

/* One light's terms in the equation of scene-format.md, Blinn-Phong: L
 * the unit vector to it, its I_pa (grey), I_pd = I_ps = i, att. */
static void light_term(const double *N, const double *L, const double *V, double ia,
                       double i, double att, double *c)
{
    static const double kd[3] = {0.8, 0.6, 0.4};
    double H[3] = {L[0] + V[0], L[1] + V[1], L[2] + V[2]}, ndl = dot(N, L), s = 0;
    int k;
    unit(H);
    if (ndl > 0) s = pow(fmax(dot(N, H), 0), 10);
    for (k = 0; k < 3; k++) c[k] += att * (kd[k] * ia + kd[k] * i * fmax(ndl, 0) + 0.5 * i * s);
}

/* The square's colour at P with N = (0, 0, 1), written out:
 * emission + k_a A + the point light + the directional light. */
static void square_equation(const double *P, double *c)
{
    static const double N[3] = {0, 0, 1}, kd[3] = {0.8, 0.6, 0.4};
    double V[3] = {-P[0], -P[1], 5 - P[2]}, L[3] = {1 - P[0], 0.5 - P[1], 2 - P[2]};
    double D[3] = {0, 1, 1}, d = sqrt(dot(L, L));
    int k;
    unit(V);
    unit(L);
    unit(D);
    for (k = 0; k < 3; k++) c[k] = 0.05 + kd[k] * 0.2;
    light_term(N, L, V, 0.1, 1, 1 / (1 + 0.2 * d + 0.05 * d * d), c);
    light_term(N, D, V, 0, 0.5, 1, c);
}

/* emission + ambient + each light's three terms. */
static void terms_sum(const sl_probe *p, float *sum)
{
    int c, k;
    for (c = 0; c < 3; c++) {
        sum[c] = p->emission[c] + p->ambient[c];
        for (k = 0; k < p->nlights; k++)
            sum[c] += p->lights[k].ambient[c] + p->lights[k].diffuse[c] + p->lights[k].specular[c];
    }
}

/* The checks of flat and Phong: the sum is the pixel, the equation at P
 * and the terms' total; the point light's att as the formula gives it. */
static void check_lit_at(const sl_probe *p, const sl_image *im, const double *P)
{
    double want[3], L[3] = {1 - P[0], 0.5 - P[1], 2 - P[2]}, d = sqrt(dot(L, L));
    float px[3], terms[3];
    int c;
    for (c = 0; c < 3; c++) px[c] = chan(im, p->x, p->y, c);
    square_equation(P, want);
    ck_assert_int_eq(p->hit, 1);
    assert_same3(p->sum, px, 1e-6, "sum against the pixel");
    assert_same3(p->sample, px, 0, "sample against the pixel");
    assert_same3(p->pixel, px, 0, "pixel");
    assert_near3(p->sum, want, 1e-5, "sum against the equation");
    terms_sum(p, terms);
    assert_same3(terms, p->sum, 1e-6, "the terms' total");
    ck_assert_int_eq(p->nlights, 2);
    ck_assert_str_eq(sl_light_name(p->lights[0].type), "point");
    ck_assert_str_eq(sl_light_name(p->lights[1].type), "directional");
    ck_assert_ptr_null(sl_light_name(3));
    ck_assert_float_eq_tol(p->lights[0].att, 1 / (1 + 0.2 * d + 0.05 * d * d), 1e-6);
    ck_assert_float_eq(p->lights[1].att, 1);
    ck_assert_float_eq(p->lights[0].spot, 1);
    ck_assert_float_eq(p->lights[1].spot, 1);
    /* the directional light has no ambient part; the point light's is
     * att k_a I_pa */
    ck_assert_float_eq(p->lights[1].ambient[0], 0);
    ck_assert_float_eq_tol(p->lights[0].ambient[0], p->lights[0].att * 0.8 * 0.1, 1e-7);
}

START_TEST(phong_sum_is_the_pixel_and_the_equation_at_the_interpolated_point)
{
    static const double N[3] = {0, 0, 1};
    sl_scene *s = square_scene("phong.json", "", "", "phong");
    sl_probe p;
    sl_image *im = probed(s, 20, 12, &p);
    double P[3];
    square_point(20, 12, P);
    check_lit_at(&p, im, P);
    ck_assert_int_eq(p.shading, 2);
    assert_near3(p.position, P, 1e-6, "position");
    assert_near3(p.normal, N, 1e-6, "normal");
    ck_assert_int_eq(p.samples, 1);
    ck_assert_int_eq(p.sample_x, 20);
    ck_assert_int_eq(p.sample_y, 12);
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

START_TEST(flat_sum_is_the_pixel_and_the_equation_at_the_centroid)
{
    static const double N[3] = {0, 0, 1}, centroid[3] = {0, 0, 0};
    sl_scene *s = square_scene("flat.json", "", "", "flat");
    sl_probe p;
    sl_image *im = probed(s, 3, 29, &p);
    check_lit_at(&p, im, centroid);
    ck_assert_int_eq(p.shading, 0);
    assert_near3(p.position, centroid, 1e-6, "position");
    assert_near3(p.normal, N, 0, "normal");
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

/* Gouraud writes the colour interpolated from the corners; the probe
 * gives it beside the equation at the point the pixel sees, which near
 * the point light is brighter: the terms do not add up to the pixel. */
START_TEST(gouraud_reports_the_equation_at_the_pixel_beside_the_interpolated_colour)
{
    static const double N[3] = {0, 0, 1};
    sl_scene *s = square_scene("gouraud.json", "", "", "gouraud");
    sl_probe p;
    sl_image *im = probed(s, 24, 8, &p);
    double P[3], want[3];
    float terms[3];
    square_point(24, 8, P);
    square_equation(P, want);
    ck_assert_int_eq(p.shading, 1);
    ck_assert_float_eq(p.sample[0], chan(im, 24, 8, 0));
    ck_assert_float_eq(p.sample[1], chan(im, 24, 8, 1));
    /* from the depth key, which an orthographic camera with far 1000
     * keeps to some 1e-4 */
    assert_near3(p.position, P, 1e-4, "position");
    assert_near3(p.normal, N, 1e-6, "normal");
    assert_near3(p.sum, want, 1e-5, "sum against the equation");
    terms_sum(&p, terms);
    assert_same3(terms, p.sum, 1e-6, "the terms' total");
    ck_assert_msg(p.sum[0] - p.sample[0] > 0.05, "sum %g, written %g", p.sum[0], p.sample[0]);
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

/* Two objects: "back", a square at z = -1 behind everything, and
 * "front", two triangles over the right half at z = 0 (face 0 below the
 * diagonal from (0, -1) to (1, 1), face 1 above it); %s and %s are the
 * two in the order drawn. */
static const char two[] =
    "{\"render\": {\"width\": 32, \"height\": 32},"
    " \"camera\": {\"type\": \"orthographic\", \"height\": 2, \"position\": [0, 0, 5],"
    "   \"target\": [0, 0, 0]},"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, -1]}],"
    " \"objects\": [%s, %s]}";
static const char back[] =
    "{\"name\": \"back\", \"mesh\": {\"positions\": [-1,-1,-1, 1,-1,-1, 1,1,-1, -1,1,-1],"
    " \"faces\": [[0,1,2,3]]}}";
static const char front[] =
    "{\"name\": \"front\", \"mesh\": {\"positions\": [0,-1,0, 1,-1,0, 1,1,0, 0,1,0],"
    " \"faces\": [[0,1,2], [0,2,3]]}}";

/* Object, name and face at pixel (x, y) with the objects in that order. */
static void check_at(const sl_scene *s, int x, int y, int object, const char *name, long face)
{
    sl_probe p;
    sl_image *im = probed(s, x, y, &p);
    ck_assert_int_eq(p.hit, 1);
    ck_assert_int_eq(p.object, object);
    ck_assert_str_eq(p.object_name, name);
    ck_assert_int_eq(p.face, face);
    sl_image_free(im);
}

START_TEST(the_object_and_face_are_those_the_image_shows)
{
    char text[2048];
    sl_scene *s;
    snprintf(text, sizeof text, two, back, front);
    s = load("two.json", text);
    check_at(s, 30, 28, 1, "front", 0);
    check_at(s, 17, 2, 1, "front", 1);
    check_at(s, 5, 16, 0, "back", 0);
    sl_scene_free(s);
    /* drawn first, the front square still holds the pixel */
    snprintf(text, sizeof text, two, front, back);
    s = load("two-reversed.json", text);
    check_at(s, 30, 28, 0, "front", 0);
    check_at(s, 5, 16, 1, "back", 0);
    sl_scene_free(s);
}
END_TEST

START_TEST(nothing_drawn_is_the_background)
{
    char text[2048];
    sl_scene *s;
    sl_probe p;
    sl_image *im;
    snprintf(text, sizeof text,
             "{\"render\": {\"width\": 32, \"height\": 32, \"background\": [0.25, 0.5, 1]},"
             " \"objects\": [%s]}", front);
    s = load("background.json", text);
    im = probed(s, 0, 0, &p);
    ck_assert_int_eq(p.hit, 0);
    ck_assert_float_eq(p.pixel[0], 0.25f);
    ck_assert_float_eq(p.pixel[2], 1.0f);
    ck_assert_uint_eq(p.png[1], 188); /* sRGB of 0.5 */
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

/* sRGB decoding of an 8-bit level. */
static double srgb_decode(int level)
{
    double v = level / 255.0;
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

/* The square with a 2 x 2 texture, nearest: pixel (20, 12) has uv
 * (20.5 / 32, 1 - 12.5 / 32) in the top-right texel, (255, 128, 32); the
 * 2 texels over 32 pixels are a level of detail of log2(2 / 32) = -4.
 * T multiplies the ambient and diffuse terms the untextured square gets
 * there, not the specular ones, and the sum is still the pixel. */
START_TEST(a_texture_colour_multiplies_the_ambient_and_diffuse_terms)
{
    static const unsigned char rgb[12] = {0, 0, 255, 255, 128, 32, 0, 255, 0, 255, 255, 255};
    char path[600];
    double T[3] = {1, srgb_decode(128), srgb_decode(32)};
    sl_scene *plain = square_scene("plain.json", "", "", "phong"), *tex;
    sl_probe p, q;
    sl_image *a, *b;
    float px[3];
    int k, c;
    ck_assert_int_eq(tp_write_rgb8(at(path, sizeof path, "tex.png"), 2, 2, rgb), 0);
    tex = square_scene("textured.json", "",
                       ", \"texture\": \"tex.png\", \"texture_filter\": \"nearest\"", "phong");
    a = probed(plain, 20, 12, &p);
    b = probed(tex, 20, 12, &q);
    ck_assert_int_eq(q.textured, 1);
    ck_assert_float_eq_tol(q.uv[0], 20.5 / 32, 1e-6);
    ck_assert_float_eq_tol(q.uv[1], 1 - 12.5 / 32, 1e-6);
    ck_assert_float_eq_tol(q.lod, -4, 1e-4);
    assert_near3(q.texel, T, 1e-4, "texel");
    for (c = 0; c < 3; c++) {
        ck_assert_float_eq_tol(q.ambient[c], q.texel[c] * p.ambient[c], 1e-7);
        for (k = 0; k < 2; k++) {
            ck_assert_float_eq_tol(q.lights[k].ambient[c], q.texel[c] * p.lights[k].ambient[c], 1e-7);
            ck_assert_float_eq_tol(q.lights[k].diffuse[c], q.texel[c] * p.lights[k].diffuse[c], 1e-7);
            ck_assert_float_eq(q.lights[k].specular[c], p.lights[k].specular[c]);
        }
        px[c] = chan(b, 20, 12, c);
    }
    assert_same3(q.sum, px, 1e-6, "sum against the pixel");
    ck_assert_int_eq(p.textured, 0);
    sl_image_free(a);
    sl_image_free(b);
    sl_scene_free(plain);
    sl_scene_free(tex);
}
END_TEST

/* With 3 x 3 samples the probe explains the middle sample of the pixel
 * and gives the pixel, their mean, beside it. Inside the square the two
 * are the same; on the diagonal edge of the triangle (0, -1), (1, -1),
 * (1, 1) over a black background, pixel (23, 17) has its middle sample
 * inside and its top-left one outside, so the mean is darker. */
START_TEST(with_samples_the_middle_sample_is_explained_and_the_pixel_given)
{
    char text[4096];
    sl_scene *s;
    sl_probe p;
    sl_image *im;
    snprintf(text, sizeof text, square, ", \"samples\": 3", "", "flat");
    s = load("samples.json", text);
    im = probed(s, 20, 12, &p);
    ck_assert_int_eq(p.samples, 3);
    ck_assert_int_eq(p.sample_x, 61);
    ck_assert_int_eq(p.sample_y, 37);
    assert_same3(p.pixel, p.sample, 1e-6, "an inside pixel against its sample");
    ck_assert_float_eq(p.pixel[0], chan(im, 20, 12, 0));
    sl_image_free(im);
    sl_scene_free(s);
    s = load("samples-edge.json",
             "{\"render\": {\"width\": 32, \"height\": 32, \"samples\": 3},"
             " \"camera\": {\"type\": \"orthographic\", \"height\": 2, \"position\": [0, 0, 5],"
             "   \"target\": [0, 0, 0]},"
             " \"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, -1]}],"
             " \"objects\": [{\"mesh\": {\"positions\": [0,-1,0, 1,-1,0, 1,1,0],"
             "   \"faces\": [[0,1,2]]}}]}");
    im = probed(s, 23, 17, &p);
    ck_assert_int_eq(p.hit, 1);
    /* k_d 0.8 lit head-on, plus k_a = k_d times the default ambient 0.1 */
    ck_assert_float_eq_tol(p.sample[0], 0.8 + 0.8 * 0.1, 1e-6);
    ck_assert_float_gt(p.sample[0] - p.pixel[0], 0.05);
    ck_assert_float_eq(p.pixel[0], chan(im, 23, 17, 0));
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

/* A PNG's value at pixel (x, y), channel c. */
static unsigned png_value(const char *path, int x, int y, int c)
{
    tp_image png;
    unsigned v;
    ck_assert_int_eq(tp_read(path, &png), 0);
    v = png.data[((size_t)y * (size_t)png.width + (size_t)x) * (size_t)png.channels + (size_t)c];
    tp_free(&png);
    return v;
}

/* The G value of pixel (x, y) of the 32 x 32 OpenEXR file at path, as
 * a float (a half channel decoded). */
static float exr_green(const char *path, int x, int y)
{
    float g[32 * 32];
    exr_context_t ctxt = tx_open(path);
    tx_channel(ctxt, "G", EXR_PIXEL_FLOAT, g, 4);
    exr_finish(&ctxt);
    return g[y * 32 + x];
}

/* Renders s probing (x, y) and writes it as name, the probe into p. */
static void probe_written(const sl_scene *s, int x, int y, const char *name, char *path,
                          size_t size, sl_probe *p)
{
    sl_error e;
    sl_image *im = probed(s, x, y, p);
    ck_assert_msg(sl_image_write(im, at(path, size, name), &e) == 0, "%s", e.message);
    sl_image_free(im);
}

START_TEST(the_stored_value_is_what_the_file_holds)
{
    sl_scene *s8 = square_scene("png8.json", "", "", "phong");
    sl_scene *s16 = square_scene("png16.json", ", \"png_bits\": 16, \"encoding\": \"linear\"", "",
                                 "phong");
    sl_scene *sf = square_scene("exrf.json", ", \"exr_pixel\": \"float\"", "", "phong");
    char path[600];
    sl_probe p;
    int c;
    probe_written(s8, 20, 12, "probe8.png", path, sizeof path, &p);
    ck_assert_int_eq(p.png_bits, 8);
    ck_assert_int_eq(p.png_srgb, 1);
    for (c = 0; c < 3; c++) ck_assert_uint_eq(p.png[c], png_value(path, 20, 12, c));
    probe_written(s16, 7, 25, "probe16.png", path, sizeof path, &p);
    ck_assert_int_eq(p.png_bits, 16);
    ck_assert_int_eq(p.png_srgb, 0);
    for (c = 0; c < 3; c++) ck_assert_uint_eq(p.png[c], png_value(path, 7, 25, c));
    /* half: the value the file's half holds, decoded */
    probe_written(s8, 20, 12, "probe.exr", path, sizeof path, &p);
    ck_assert_int_eq(p.exr_float, 0);
    ck_assert_float_eq(p.exr[1], exr_green(path, 20, 12));
    ck_assert_float_ne(p.exr[1], p.pixel[1]); /* rounded to a half */
    probe_written(sf, 20, 12, "probef.exr", path, sizeof path, &p);
    ck_assert_int_eq(p.exr_float, 1);
    ck_assert_float_eq(p.exr[1], exr_green(path, 20, 12));
    ck_assert_float_eq(p.exr[1], p.pixel[1]);
    sl_scene_free(s8);
    sl_scene_free(s16);
    sl_scene_free(sf);
}
END_TEST

/* Every mode, textured, two-sided, 2 x 2 samples, on three threads:
 * the same pixels with the probe as without. */
START_TEST(probing_changes_no_pixel)
{
    static const char *const shadings[3] = {"flat", "gouraud", "phong"};
    static const unsigned char rgb[12] = {0, 0, 255, 255, 128, 32, 0, 255, 0, 255, 255, 255};
    char text[4096], path[600];
    int m;
    ck_assert_int_eq(tp_write_rgb8(at(path, sizeof path, "same.png"), 2, 2, rgb), 0);
    for (m = 0; m < 3; m++) {
        sl_render_options opt;
        sl_probe p;
        sl_error e;
        sl_image *with, *without;
        sl_scene *s;
        snprintf(text, sizeof text,
                 "{\"render\": {\"width\": 48, \"height\": 40, \"samples\": 2, \"cull\": \"none\"},"
                 " \"camera\": {\"position\": [1, 2, 4], \"target\": [0, 0, 0]},"
                 " \"lights\": [{\"type\": \"spot\", \"position\": [2, 3, 3],"
                 "   \"direction\": [-2, -3, -3], \"cutoff\": 30, \"inner\": 20},"
                 "  {\"type\": \"point\", \"position\": [-2, 1, 2]}],"
                 " \"materials\": {\"t\": {\"texture\": \"same.png\", \"specular\": 0.4,"
                 "   \"two_sided\": true}},"
                 " \"objects\": [{\"mesh\": {\"primitive\": \"sphere\"}, \"material\": \"t\","
                 "   \"shading\": \"%s\"},"
                 "  {\"mesh\": {\"primitive\": \"torus\"}, \"translate\": [0.5, 0, 0.5]}]}",
                 shadings[m]);
        s = load("same.json", text);
        memset(&opt, 0, sizeof opt);
        opt.threads = 3;
        without = sl_render(s, 0, 1, &opt, NULL, &e);
        ck_assert_ptr_nonnull(without);
        memset(&p, 0, sizeof p);
        p.x = 24;
        p.y = 20;
        opt.probe = &p;
        with = sl_render(s, 0, 1, &opt, NULL, &e);
        ck_assert_ptr_nonnull(with);
        ck_assert_int_eq(p.hit, 1);
        ck_assert(memcmp(sl_image_pixels(with), sl_image_pixels(without),
                         48 * 40 * 4 * sizeof(float)) == 0);
        sl_image_free(with);
        sl_image_free(without);
        sl_scene_free(s);
    }
}
END_TEST

START_TEST(a_pixel_outside_the_image_fails_the_frame_naming_the_size)
{
    sl_scene *s = square_scene("outside.json", "", "", "flat");
    sl_render_options opt;
    sl_probe p;
    sl_error e;
    memset(&opt, 0, sizeof opt);
    memset(&p, 0, sizeof p);
    p.x = 32;
    p.y = 0;
    opt.probe = &p;
    ck_assert_ptr_null(sl_render(s, 0, 1, &opt, NULL, &e));
    ck_assert_str_eq(e.message, "probe pixel 32,0 is outside the 32x32 image (0,0 to 31,31)");
    sl_scene_free(s);
}
END_TEST

/* 17 lights: all are in the sum, the first SL_PROBE_LIGHTS listed. */
START_TEST(lights_past_the_most_listed_are_counted_and_summed)
{
    char text[8192], lights[4096];
    size_t n = 0;
    sl_scene *s;
    sl_probe p;
    sl_image *im;
    int k;
    for (k = 0; k < SL_PROBE_LIGHTS + 1; k++)
        n += (size_t)snprintf(lights + n, sizeof lights - n, "%s{\"type\": \"directional\","
                              " \"direction\": [0, 0, -1], \"color\": 0.05}", k ? ", " : "");
    snprintf(text, sizeof text, "{\"render\": {\"width\": 8, \"height\": 8}, \"lights\": [%s],"
             " \"objects\": [{\"mesh\": {\"primitive\": \"cube\", \"size\": 3}}]}", lights);
    s = load("lights.json", text);
    im = probed(s, 4, 4, &p);
    ck_assert_int_eq(p.nlights, SL_PROBE_LIGHTS + 1);
    /* k_d 0.8 times 17 lights of 0.05 at N.L = 1, and k_a 0.8 times the
     * default ambient 0.1 */
    ck_assert_float_eq_tol(p.sum[0], 0.8 * 0.05 * 17 + 0.8 * 0.1, 1e-5);
    ck_assert_float_eq_tol(p.lights[SL_PROBE_LIGHTS - 1].diffuse[0], 0.8 * 0.05, 1e-6);
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

/* Runs $BUILD/scanlit with the arguments fmt makes, standard output into
 * out; returns its exit status, standard error in err. */
static int scanlit(char *out, size_t size, char *err, size_t esize, const char *fmt, ...)
{
    char args[2048], cmd[4096], so[600];
    va_list ap;
    int rc;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "%s/scanlit %s >%s", ts_build(), args, at(so, sizeof so, "stdout.txt"));
    rc = tp_run(cmd, err, esize);
    tp_slurp(so, out, size);
    return rc;
}

/* A block per frame of a job of two frames, with the square's terms and
 * the stored value the PNG holds; "background" outside the square. */
START_TEST(the_cli_prints_a_block_per_frame)
{
    char text[4096], out[16384], err[4096], path[600], want[1200];
    unsigned v[3];
    const char *stored;
    int c;
    snprintf(text, sizeof text, square, "", "", "phong");
    ck_assert_int_eq(tp_write(at(path, sizeof path, "cli.json"), text), 0);
    ck_assert_int_eq(scanlit(out, sizeof out, err, sizeof err, "-q -j1 --probe 20,12 -o %s/cli-#.png"
                             " -D 'jobs=[{\"frames\": 2}]' %s", tmp, path), 0);
    snprintf(want, sizeof want, "probe 20,12 of %s/cli-1.png (frame 1):\n"
             "  object 0 'square', face 0, phong\n  normal 0.000 0.000 1.000"
             "   position 0.281 0.219 0.000\n  emission 0.0500 0.0500 0.0500"
             "   ambient 0.1600 0.1200 0.0800\n  light 0 point: ambient", tmp);
    ck_assert_msg(strstr(out, want) != NULL, "%s", out);
    ck_assert_ptr_nonnull(strstr(out, "\n  light 1 directional: ambient 0.0000 0.0000 0.0000"));
    ck_assert_ptr_nonnull(strstr(out, " = written "));
    snprintf(want, sizeof want, "probe 20,12 of %s/cli-2.png (frame 2):\n", tmp);
    ck_assert_ptr_nonnull(strstr(out, want));
    stored = strstr(out, "  stored (png 8-bit srgb) ");
    ck_assert_ptr_nonnull(stored);
    ck_assert_int_eq(sscanf(stored, "  stored (png 8-bit srgb) %u %u %u", &v[0], &v[1], &v[2]), 3);
    for (c = 0; c < 3; c++) ck_assert_uint_eq(v[c], png_value(at(path, sizeof path, "cli-1.png"), 20, 12, c));
    ck_assert_int_eq(scanlit(out, sizeof out, err, sizeof err, "-q --probe 0,0 -s 40x32 -o %s/cli.exr"
                             " %s/cli.json", tmp, tmp), 0);
    snprintf(want, sizeof want, "probe 0,0 of %s/cli.exr (frame 1): background\n"
             "  written 0.0000 0.0000 0.0000\n  stored (exr half) 0 0 0\n", tmp);
    ck_assert_str_eq(out, want);
}
END_TEST

START_TEST(the_cli_refuses_a_bad_probe)
{
    char out[4096], err[4096];
    ck_assert_int_eq(scanlit(out, sizeof out, err, sizeof err, "--help"), 0);
    ck_assert_ptr_nonnull(strstr(out, "--probe X,Y"));
    ck_assert_int_eq(scanlit(out, sizeof out, err, sizeof err, "--probe 3 %s/cli.json", tmp), 2);
    ck_assert_ptr_nonnull(strstr(err, "--probe takes a pixel X,Y"));
    ck_assert_int_eq(scanlit(out, sizeof out, err, sizeof err, "--probe 1,2 --view normal"
                             " %s/cli.json", tmp), 2);
    ck_assert_ptr_nonnull(strstr(err, "--probe explains the lit image, not the normal view"));
    ck_assert_int_eq(scanlit(out, sizeof out, err, sizeof err, "-q --probe 40,0 -o %s/no.png"
                             " %s/cli.json", tmp, tmp), 1);
    ck_assert_ptr_nonnull(strstr(err, "probe pixel 40,0 is outside the 32x32 image"));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("probe");
    ts_dir("tmp/probe", tmp, sizeof tmp);
    ts_add(s, "phong", phong_sum_is_the_pixel_and_the_equation_at_the_interpolated_point, 0);
    ts_add(s, "flat", flat_sum_is_the_pixel_and_the_equation_at_the_centroid, 0);
    ts_add(s, "gouraud", gouraud_reports_the_equation_at_the_pixel_beside_the_interpolated_colour, 0);
    ts_add(s, "object_and_face", the_object_and_face_are_those_the_image_shows, 0);
    ts_add(s, "background", nothing_drawn_is_the_background, 0);
    ts_add(s, "texture", a_texture_colour_multiplies_the_ambient_and_diffuse_terms, 0);
    ts_add(s, "samples", with_samples_the_middle_sample_is_explained_and_the_pixel_given, 0);
    ts_add(s, "stored", the_stored_value_is_what_the_file_holds, 0);
    ts_add(s, "no_pixel_changes", probing_changes_no_pixel, 0);
    ts_add(s, "outside", a_pixel_outside_the_image_fails_the_frame_naming_the_size, 0);
    ts_add(s, "many_lights", lights_past_the_most_listed_are_counted_and_summed, 0);
    ts_add(s, "cli_block", the_cli_prints_a_block_per_frame, 60);
    ts_add(s, "cli_errors", the_cli_refuses_a_bad_probe, 60);
    return ts_run(s);
}
