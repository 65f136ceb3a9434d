/* Texture mapping end to end: materials that name textures (loaded once,
 * errors where they are named), uvs interpolated perspective-correctly or
 * screen-linearly, and what filtering does to a plane receding to the
 * horizon. Scenes and textures are written into $BUILD/tests/tmp/texmap;
 * frames are rendered through the public API. Run from the project root. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene.h"
#include "testpng.h"
#include "testsuite.h"

static char tmp[512];

/* tmp/name into buf. */
static const char *at(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", tmp, name);
    return buf;
}

/* A w x 1 texture of grey levels (0..255) as name. */
static void write_strip(const char *name, int w, const unsigned char *grey)
{
    char p[600];
    unsigned char rgb[64 * 3];
    int i;
    for (i = 0; i < w; i++) rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = grey[i];
    ck_assert_int_eq(tp_write_rgb8(at(p, sizeof p, name), w, 1, rgb), 0);
}

/* Writes text as name and loads it with the public API; d gets the
 * messages. */
static sl_scene *load_scene(const char *name, const char *text, sl_diag *d)
{
    char p[600];
    ck_assert_int_eq(tp_write(at(p, sizeof p, name), text), 0);
    sl_diag_init(d);
    return sl_scene_load(p, NULL, d);
}

/* Renders frame 1 of job 0, which must succeed. */
static sl_image *render(const sl_scene *s)
{
    sl_error e;
    sl_image *im = sl_render(s, 0, 1, NULL, NULL, &e);
    ck_assert_msg(im != NULL, "%s", e.message);
    return im;
}

/* The red channel of pixel (x, y). */
static float red(const sl_image *im, int x, int y)
{
    return sl_image_pixels(im)[4 * ((size_t)y * (size_t)sl_image_width(im) + (size_t)x)];
}

START_TEST(a_texture_shared_by_many_objects_and_jobs_is_loaded_once)
{
    static const unsigned char grey[2] = {0, 255};
    char text[16384];
    size_t n = 0;
    int i;
    sl_diag d;
    scn_doc *doc;
    char p[600];
    write_strip("shared.png", 2, grey);
    n += (size_t)snprintf(text + n, sizeof text - n,
        "{\"materials\": {\"t\": {\"texture\": \"shared.png\"}},"
        " \"meshes\": {\"q\": {\"positions\": [0,0,0, 1,0,0, 1,1,0, 0,1,0],"
        "   \"uvs\": [0,0, 1,0, 1,1, 0,1], \"faces\": [[0,1,2,3]]}},"
        " \"objects\": [");
    for (i = 0; i < 100; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%s{\"mesh\": \"q\", \"material\": \"t\", "
                              "\"translate\": [%d, 0, -5]}", i ? ", " : "", i % 10 - 5);
    n += (size_t)snprintf(text + n, sizeof text - n, "], \"jobs\": [");
    for (i = 0; i < 10; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%s{\"output\": \"j%d.png\", "
                              "\"set\": {\"camera.fov\": %d, \"materials.t.diffuse\": 0.%d}}",
                              i ? ", " : "", i, 30 + i, i);
    snprintf(text + n, sizeof text - n, "]}");
    ck_assert_int_eq(tp_write(at(p, sizeof p, "shared.json"), text), 0);
    sl_diag_init(&d);
    doc = scn_load(p, NULL, &d);
    ck_assert_ptr_nonnull(doc);
    ck_assert_uint_eq(sl_diag_errors(&d), 0);
    ck_assert_uint_eq(doc->assets.n, 1);
    for (i = 0; i < 10; i++) {
        ck_assert_ptr_nonnull(doc->jobs[i].view.materials[0].texture);
        ck_assert_ptr_eq(doc->jobs[i].view.materials[0].texture, doc->assets.items[0]->data);
    }
    /* make needs it once too */
    ck_assert_ptr_nonnull(strstr(scn_dep(doc, 1), "shared.png"));
    ck_assert_ptr_null(scn_dep(doc, 2));
    scn_free(doc);
    sl_diag_free(&d);
}
END_TEST

/* The error is placed at the 'texture' key and names the file; the scene
 * loads, and the frames that need the texture fail with that error. */
START_TEST(a_missing_texture_is_reported_once_where_it_is_named)
{
    char msg[2048], want[1400], scene[600], file[600];
    sl_diag d;
    sl_error e;
    sl_scene *s = load_scene("missing.json",
        "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"},\n"
        "  \"material\": {\"texture\": \"wood.png\"}}]}", &d);
    ck_assert_ptr_nonnull(s);
    ck_assert_uint_eq(sl_diag_errors(&d), 1);
    sl_error_format(&d.items[0], msg, sizeof msg);
    snprintf(want, sizeof want, "%s:2:27: error: texture '%s': cannot read: "
             "No such file or directory", at(scene, sizeof scene, "missing.json"),
             at(file, sizeof file, "wood.png"));
    ck_assert_str_eq(msg, want);
    ck_assert_ptr_null(sl_render(s, 0, 1, NULL, NULL, &e));
    ck_assert_str_eq(e.message, d.items[0].message);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

START_TEST(a_textured_material_on_a_mesh_without_uvs_is_an_error)
{
    static const unsigned char grey[2] = {0, 255};
    sl_diag d;
    sl_scene *s;
    write_strip("nouv.png", 2, grey);
    s = load_scene("nouv.json",
        "{\"meshes\": {\"tri\": {\"positions\": [0,0,0, 1,0,0, 0,1,0], \"faces\": [[0,1,2]]}},\n"
        " \"objects\": [{\"name\": \"t\", \"mesh\": \"tri\", \"material\": {\"texture\": \"nouv.png\"}}]}",
        &d);
    ck_assert_ptr_null(s);
    ck_assert_uint_eq(d.count, 1);
    ck_assert_int_eq(d.items[0].line, 2);
    ck_assert_ptr_nonnull(strstr(d.items[0].message, "object 't' has a textured material, "
                                                      "but its mesh 'tri' has no uvs"));
    sl_diag_free(&d);
}
END_TEST

/* A quad slanted away from the camera (x = -1 at z = -1.5 to x = 3 at
 * z = -6) with u running 0..1 across it over a black | white texture:
 * the edge between the texels is where u = 0.5. Perspective-correct,
 * that is the world midpoint x = 1, z = -3.75, which the 90 degree camera
 * puts at 64 * (1 + 1 / 3.75) / 2 = 40.53 pixels from the left; screen-
 * linear, it is halfway between the projected sides, at 10.67 and 48:
 * 29.33. The colour is T * ka * ambient = T exactly. */
static const char slanted[] =
    "{\"render\": {\"width\": 64, \"height\": 64, \"perspective_correct\": %s},"
    " \"camera\": {\"position\": [0, 0, 0], \"target\": [0, 0, -1], \"fov\": 90},"
    " \"ambient\": 1,"
    " \"materials\": {\"t\": {\"diffuse\": 0, \"ambient\": 1, \"texture\": \"bw.png\","
    "   \"texture_filter\": \"nearest\", \"texture_wrap\": \"clamp\"}},"
    " \"meshes\": {\"q\": {\"positions\": [-1,-1,-1.5, 3,-1,-6, 3,1,-6, -1,1,-1.5],"
    "   \"uvs\": [0,0, 1,0, 1,1, 0,1], \"faces\": [[0,1,2,3]]}},"
    " \"objects\": [{\"mesh\": \"q\", \"material\": \"t\", \"shading\": \"%s\"}]}";

/* The first column of row 32 that is white. */
static int first_white(const char *persp, const char *shading)
{
    static const unsigned char grey[2] = {0, 255};
    char text[2048];
    sl_diag d;
    sl_scene *s;
    sl_image *im;
    int x;
    write_strip("bw.png", 2, grey);
    snprintf(text, sizeof text, slanted, persp, shading);
    s = load_scene("slanted.json", text, &d);
    ck_assert_ptr_nonnull(s);
    im = render(s);
    for (x = 0; x < 64 && red(im, x, 32) < 0.5f; x++) continue;
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
    return x;
}

START_TEST(uvs_are_interpolated_perspective_correctly)
{
    /* centres 40.5 < 40.53 < 41.5 */
    ck_assert_int_eq(first_white("true", "phong"), 41);
    ck_assert_int_eq(first_white("true", "gouraud"), 41);
    ck_assert_int_eq(first_white("true", "flat"), 41);
}
END_TEST

START_TEST(uvs_are_interpolated_screen_linearly_when_asked)
{
    /* centres 28.5 < 29.33 < 29.5 */
    ck_assert_int_eq(first_white("false", "phong"), 29);
    ck_assert_int_eq(first_white("false", "flat"), 29);
}
END_TEST

/* A checkerboard strip receding to the horizon, sampled by filter, at
 * 128 x 64 with samples samples; returns the image. */
static sl_image *receding(const char *filter, int samples)
{
    static unsigned char grey[16];
    char text[2048];
    sl_diag d;
    sl_scene *s;
    sl_image *im;
    int i;
    /* one row of 16 texels alternating: stripes across the strip */
    for (i = 0; i < 16; i++) grey[i] = i % 2 ? 255 : 0;
    write_strip("stripes.png", 16, grey);
    snprintf(text, sizeof text,
        "{\"render\": {\"width\": 128, \"height\": 64, \"samples\": %d, \"cull\": \"none\"},"
        " \"camera\": {\"position\": [0, 0.5, 1], \"target\": [0, 0.3, -10], \"fov\": 50},"
        " \"ambient\": 1,"
        " \"materials\": {\"t\": {\"diffuse\": 0, \"ambient\": 1, \"texture\": \"stripes.png\","
        "   \"texture_filter\": \"%s\", \"texture_anisotropy\": 16}},"
        " \"meshes\": {\"q\": {\"positions\": [-2,0,0, 2,0,0, 2,0,-60, -2,0,-60],"
        "   \"uvs\": [0,0, 0,0, 60,0, 60,0], \"faces\": [[0,1,2,3]]}},"
        " \"objects\": [{\"mesh\": \"q\", \"material\": \"t\"}]}", samples, filter);
    s = load_scene("receding.json", text, &d);
    ck_assert_ptr_nonnull(s);
    im = render(s);
    sl_scene_free(s);
    sl_diag_free(&d);
    return im;
}

/* Mean and standard deviation of the red channel over rows y0..y1 - 1,
 * columns 32..95, and the mean absolute difference from ref there. */
static void row_stats(const sl_image *im, const sl_image *ref, int y0, int y1,
                      double *mean, double *sd, double *err)
{
    double s = 0, s2 = 0, e = 0;
    int x, y, n = 0;
    for (y = y0; y < y1; y++)
        for (x = 32; x < 96; x++, n++) {
            double v = red(im, x, y);
            s += v;
            s2 += v * v;
            if (ref) e += fabs(v - red(ref, x, y));
        }
    *mean = s / n;
    *sd = sqrt(s2 / n - *mean * *mean);
    *err = e / n;
}

/* Far down the strip (rows 36-39, where each pixel spans several stripes
 * along v but a fraction across) nearest aliases, trilinear blurs to the
 * mean, anisotropic keeps more of the stripes' contrast than trilinear
 * and comes nearer than nearest to the image supersampled 8 x 8. */
START_TEST(anisotropic_keeps_contrast_that_trilinear_loses_and_aliases_less_than_nearest)
{
    sl_image *ref = receding("nearest", 8), *nearest = receding("nearest", 1);
    sl_image *tri = receding("trilinear", 1), *aniso = receding("anisotropic", 1);
    double m, sd_tri, sd_aniso, sd_near, e_tri, e_aniso, e_near;
    row_stats(tri, ref, 36, 40, &m, &sd_tri, &e_tri);
    row_stats(aniso, ref, 36, 40, &m, &sd_aniso, &e_aniso);
    row_stats(nearest, ref, 36, 40, &m, &sd_near, &e_near);
    ck_assert_msg(sd_aniso > sd_tri, "contrast: anisotropic %g, trilinear %g", sd_aniso, sd_tri);
    ck_assert_msg(e_aniso < e_near, "error against 8x8: anisotropic %g, nearest %g", e_aniso, e_near);
    sl_image_free(ref);
    sl_image_free(nearest);
    sl_image_free(tri);
    sl_image_free(aniso);
}
END_TEST

/* The views: a 64 x 64 image, the camera at the origin looking down -Z
 * with a 90 degree field of view, and quads from the list given, each
 * "x0 x1 y0 y1 z" facing the camera with uvs 0..1 across, textured. */
static sl_image *view_of(sl_view view, const char *quads)
{
    static const unsigned char grey[2] = {0, 255};
    char text[4096], corners[256];
    size_t n = 0;
    float x0, x1, y0, y1, z;
    int k = 0, used;
    sl_render_options opt;
    sl_diag d;
    sl_scene *s;
    sl_image *im;
    sl_error e;
    write_strip("view.png", 2, grey);
    n += (size_t)snprintf(text + n, sizeof text - n,
        "{\"render\": {\"width\": 64, \"height\": 64},"
        " \"camera\": {\"position\": [0, 0, 0], \"target\": [0, 0, -1], \"fov\": 90},"
        " \"materials\": {\"t\": {\"texture\": \"view.png\"}}, \"objects\": [");
    while (sscanf(quads, "%f %f %f %f %f%n", &x0, &x1, &y0, &y1, &z, &used) == 5) {
        snprintf(corners, sizeof corners, "%g,%g,%g, %g,%g,%g, %g,%g,%g, %g,%g,%g",
                 x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z);
        n += (size_t)snprintf(text + n, sizeof text - n, "%s{\"mesh\": {\"positions\": [%s],"
                              " \"uvs\": [0,0, 1,0, 1,1, 0,1], \"faces\": [[0,1,2,3]]},"
                              " \"material\": \"t\"}", k++ ? ", " : "", corners);
        quads += used;
    }
    snprintf(text + n, sizeof text - n, "]}");
    s = load_scene("view.json", text, &d);
    ck_assert_ptr_nonnull(s);
    memset(&opt, 0, sizeof opt);
    opt.view = view;
    im = sl_render(s, 0, 1, &opt, NULL, &e);
    ck_assert_msg(im != NULL, "%s", e.message);
    sl_scene_free(s);
    sl_diag_free(&d);
    return im;
}

/* Channel c of pixel (x, y). */
static float chan(const sl_image *im, int x, int y, int c)
{
    return sl_image_pixels(im)[4 * ((size_t)y * (size_t)sl_image_width(im) + (size_t)x) + (size_t)c];
}

/* A normal facing the camera is (128, 128, 255) in the PNG, as normal
 * maps store it: views are written without the sRGB transfer. */
START_TEST(normal_view_writes_normals_as_data)
{
    sl_image *im = view_of(SL_VIEW_NORMAL, "-1 1 -1 1 -2");
    char p[600];
    tp_image png;
    ck_assert_int_eq(sl_image_write(im, at(p, sizeof p, "normal.png"), NULL), 0);
    ck_assert_int_eq(tp_read(p, &png), 0);
    ck_assert_int_eq(png.data[(32 * 64 + 32) * png.channels + 0], 128);
    ck_assert_int_eq(png.data[(32 * 64 + 32) * png.channels + 1], 128);
    ck_assert_int_eq(png.data[(32 * 64 + 32) * png.channels + 2], 255);
    ck_assert_int_eq(png.data[0], 0); /* the background is nothing */
    tp_free(&png);
    sl_image_free(im);
}
END_TEST

/* The quad fills the view exactly: pixel column c has u = (c + 1/2) / 64,
 * row r has v = 1 - (r + 1/2) / 64. */
START_TEST(uv_view_shows_u_red_and_v_green)
{
    sl_image *im = view_of(SL_VIEW_UV, "-1 1 -1 1 -1");
    ck_assert_float_eq_tol(chan(im, 10, 20, 0), 10.5f / 64, 1e-4f);
    ck_assert_float_eq_tol(chan(im, 10, 20, 1), 1 - 20.5f / 64, 1e-4f);
    ck_assert_float_eq_tol(chan(im, 10, 20, 2), 0, 1e-6f);
    sl_image_free(im);
}
END_TEST

/* Two quads: the nearer (z = -2, left half) white, the farther (z = -4,
 * right half) the darkest grey the view uses, the background black. */
START_TEST(depth_view_is_white_nearest)
{
    sl_image *im = view_of(SL_VIEW_DEPTH, "-2 0 -2 2 -2  0 4 -4 4 -4");
    ck_assert_float_eq_tol(chan(im, 10, 32, 0), 1, 1e-6f);
    ck_assert_float_eq_tol(chan(im, 50, 32, 0), 0.2f, 1e-6f);
    sl_image_free(im);
    im = view_of(SL_VIEW_DEPTH, "-0.5 0.5 -0.5 0.5 -2");
    ck_assert_float_eq(chan(im, 0, 0, 0), 0);
    sl_image_free(im);
}
END_TEST

/* Drawn far then near, the overlap is written twice (cyan, level 1 of
 * the ramp); near then far, once (blue): the depth test settles it. */
START_TEST(overdraw_view_counts_writes)
{
    sl_image *im = view_of(SL_VIEW_OVERDRAW, "-4 4 -4 4 -4  -1 1 -1 1 -2");
    ck_assert_float_eq_tol(chan(im, 32, 32, 0), 0, 1e-6f);
    ck_assert_float_eq_tol(chan(im, 32, 32, 1), 1, 1e-6f);
    ck_assert_float_eq_tol(chan(im, 32, 32, 2), 1, 1e-6f);
    ck_assert_float_eq_tol(chan(im, 2, 2, 1), 0, 1e-6f); /* the far one alone */
    sl_image_free(im);
    im = view_of(SL_VIEW_OVERDRAW, "-1 1 -1 1 -2  -4 4 -4 4 -4");
    ck_assert_float_eq_tol(chan(im, 32, 32, 1), 0, 1e-6f);
    ck_assert_float_eq_tol(chan(im, 32, 32, 2), 1, 1e-6f);
    sl_image_free(im);
}
END_TEST

/* A quad over columns 16..47 (x from -0.5 to 0.5 at z = -1): its spans
 * start at column 16 and end at 47, white; inside dark grey. */
START_TEST(edges_view_marks_the_ends_of_spans)
{
    sl_image *im = view_of(SL_VIEW_EDGES, "-0.5 0.5 -0.5 0.5 -1");
    ck_assert_float_eq(chan(im, 16, 32, 0), 1);
    ck_assert_float_eq(chan(im, 47, 32, 0), 1);
    ck_assert_float_eq_tol(chan(im, 30, 32, 0), 0.12f, 1e-6f);
    ck_assert_float_eq(chan(im, 15, 32, 0), 0);
    sl_image_free(im);
}
END_TEST

/* The level of detail the lod view's ramp stands for at pixel (x, y). */
static float lod_at(const sl_image *im, int x, int y)
{
    float r = chan(im, x, y, 0), g = chan(im, x, y, 1), b = chan(im, x, y, 2);
    if (r == 0 && b > 0) return g < 1 ? g : 2 - b; /* blue -> cyan -> green */
    return g >= 1 ? 2 + r : 4 - g;                  /* green -> yellow -> red */
}

/* Down the receding strip (rows from the bottom up to the horizon) the
 * level of detail grows with distance. */
START_TEST(lod_grows_with_distance_on_a_receding_plane)
{
    static unsigned char grey[16];
    char text[2048];
    sl_render_options opt;
    sl_diag d;
    sl_scene *s;
    sl_image *im;
    sl_error e;
    float prev = -1;
    int y, i;
    for (i = 0; i < 16; i++) grey[i] = i % 2 ? 255 : 0;
    write_strip("far.png", 16, grey);
    snprintf(text, sizeof text,
        "{\"render\": {\"width\": 128, \"height\": 64, \"cull\": \"none\"},"
        " \"camera\": {\"position\": [0, 0.5, 1], \"target\": [0, 0.3, -10], \"fov\": 50},"
        " \"materials\": {\"t\": {\"texture\": \"far.png\"}},"
        " \"meshes\": {\"q\": {\"positions\": [-2,0,0, 2,0,0, 2,0,-60, -2,0,-60],"
        "   \"uvs\": [0,0, 0,0, 60,0, 60,0], \"faces\": [[0,1,2,3]]}},"
        " \"objects\": [{\"mesh\": \"q\", \"material\": \"t\"}]}");
    s = load_scene("lod.json", text, &d);
    ck_assert_ptr_nonnull(s);
    memset(&opt, 0, sizeof opt);
    opt.view = SL_VIEW_LOD;
    im = sl_render(s, 0, 1, &opt, NULL, &e);
    ck_assert_ptr_nonnull(im);
    for (y = 63; y >= 30 && chan(im, 64, y, 3) > 0; y -= 3) {
        float l = lod_at(im, 64, y);
        ck_assert_msg(l >= prev, "row %d: lod %g after %g", y, l, prev);
        prev = l;
    }
    ck_assert_msg(prev > 2, "far rows reach level %g", prev);
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* A grey of 128 in a PNG is the sRGB level 128, linear 0.215861, unless
 * texture_encoding says the file holds linear values: 128 / 255. The
 * colour is T * ka * ambient = T exactly. */
static float grey_128_as(const char *encoding)
{
    static const unsigned char grey[1] = {128};
    char text[1024];
    sl_diag d;
    sl_scene *s;
    sl_image *im;
    float v;
    write_strip("g128.png", 1, grey);
    snprintf(text, sizeof text,
        "{\"render\": {\"width\": 8, \"height\": 8},"
        " \"camera\": {\"position\": [0, 0, 0], \"target\": [0, 0, -1], \"fov\": 90},"
        " \"ambient\": 1,"
        " \"materials\": {\"t\": {\"diffuse\": 0, \"ambient\": 1, \"texture\": \"g128.png\","
        "   \"texture_encoding\": \"%s\"}},"
        " \"objects\": [{\"mesh\": {\"primitive\": \"plane\"}, \"material\": \"t\","
        "   \"rotate\": [90, 0, 0], \"translate\": [0, 0, -1]}]}", encoding);
    s = load_scene("g128.json", text, &d);
    ck_assert_ptr_nonnull(s);
    im = render(s);
    v = red(im, 4, 4);
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
    return v;
}

START_TEST(png_textures_are_decoded_from_srgb_unless_linear)
{
    ck_assert_float_eq_tol(grey_128_as("srgb"), 0.2158605f, 1e-6f);
    ck_assert_float_eq_tol(grey_128_as("linear"), 128.0f / 255.0f, 1e-6f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("texmap");
    ts_dir("tmp/texmap", tmp, sizeof tmp);
    ts_add(s, "a_texture_shared_by_many_objects_and_jobs_is_loaded_once",
           a_texture_shared_by_many_objects_and_jobs_is_loaded_once, 0);
    ts_add(s, "a_missing_texture_is_reported_once_where_it_is_named",
           a_missing_texture_is_reported_once_where_it_is_named, 0);
    ts_add(s, "a_textured_material_on_a_mesh_without_uvs_is_an_error",
           a_textured_material_on_a_mesh_without_uvs_is_an_error, 0);
    ts_add(s, "uvs_are_interpolated_perspective_correctly",
           uvs_are_interpolated_perspective_correctly, 0);
    ts_add(s, "uvs_are_interpolated_screen_linearly_when_asked",
           uvs_are_interpolated_screen_linearly_when_asked, 0);
    ts_add(s, "anisotropic_keeps_contrast_that_trilinear_loses_and_aliases_less_than_nearest",
           anisotropic_keeps_contrast_that_trilinear_loses_and_aliases_less_than_nearest, 60);
    ts_add(s, "normal_view_writes_normals_as_data", normal_view_writes_normals_as_data, 0);
    ts_add(s, "uv_view_shows_u_red_and_v_green", uv_view_shows_u_red_and_v_green, 0);
    ts_add(s, "depth_view_is_white_nearest", depth_view_is_white_nearest, 0);
    ts_add(s, "overdraw_view_counts_writes", overdraw_view_counts_writes, 0);
    ts_add(s, "edges_view_marks_the_ends_of_spans", edges_view_marks_the_ends_of_spans, 0);
    ts_add(s, "lod_grows_with_distance_on_a_receding_plane",
           lod_grows_with_distance_on_a_receding_plane, 0);
    ts_add(s, "png_textures_are_decoded_from_srgb_unless_linear",
           png_textures_are_decoded_from_srgb_unless_linear, 0);
    return ts_run(s);
}
