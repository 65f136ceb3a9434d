/* Golden images: every scene in scenes/ renders as the image in
 * tests/golden/ that someone looked at, within a tolerance. On failure the
 * rendering and a diff heat map are left in $BUILD/tests/golden/. */
#include <check.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit.h"
#include "testpng.h"
#include "testsuite.h"

#define MAX_SCENES 64
/* A channel may differ by this much (8-bit units) at any pixel... */
#define MAX_DIFF 24
/* ...but only this share of the pixels may differ by more than 2. */
#define MAX_OVER2 0.002

static char scenes[MAX_SCENES][256];
static int nscenes;
/* $BUILD/tests/golden */
static char outdir[512];

static void find_scenes(void)
{
    DIR *d = opendir("scenes");
    struct dirent *e;
    while (d && (e = readdir(d)) && nscenes < MAX_SCENES) {
        size_t n = strlen(e->d_name);
        if (n > 5 && !strcmp(e->d_name + n - 5, ".json"))
            snprintf(scenes[nscenes++], sizeof scenes[0], "%.*s", (int)(n - 5),
                     e->d_name);
    }
    if (d) closedir(d);
}

static void render_to(const char *scene, const char *out)
{
    sl_diag d;
    sl_error e;
    sl_scene *s;
    sl_image *im;
    sl_diag_init(&d);
    s = sl_scene_load(scene, NULL, &d);
    ck_assert_msg(s != NULL, "%s does not load: %s", scene,
                  d.count ? d.items[0].message : "?");
    im = sl_render(s, 0, 1, NULL, NULL, &e);
    ck_assert_msg(im != NULL, "%s: %s", scene, e.message);
    ck_assert_msg(sl_image_write(im, out, &e) == 0, "%s: %s", out, e.message);
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
}

/* Compares a and b (8-bit RGB or RGBA); writes a heat map of the largest
 * channel difference x 16 to diff_path. Returns the share of pixels over
 * 2 and the largest difference. */
static double compare(const tp_image *a, const tp_image *b, int *maxd,
                      const char *diff_path)
{
    size_t i, n = (size_t)a->width * a->height, over = 0;
    uint8_t *heat = malloc(n * 3);
    int c;
    *maxd = 0;
    for (i = 0; i < n; i++) {
        int m = 0, v;
        for (c = 0; c < a->channels; c++) {
            int d = abs((int)a->data[i * a->channels + c] - (int)b->data[i * b->channels + c]);
            if (d > m) m = d;
        }
        if (m > *maxd) *maxd = m;
        over += m > 2;
        v = m * 16 > 255 ? 255 : m * 16;
        heat[3 * i] = (uint8_t)v;
        heat[3 * i + 1] = (uint8_t)(m > 2 ? v / 4 : 0);
        heat[3 * i + 2] = (uint8_t)(m ? 64 : 0);
    }
    if (over) tp_write_rgb8(diff_path, a->width, a->height, heat);
    free(heat);
    return (double)over / (double)n;
}

START_TEST(scene_matches_its_golden_image)
{
    char scene[512], got[1024], want[512], diff[1024];
    tp_image a, b;
    double over;
    int maxd;
    const char *name = scenes[_i];
    snprintf(scene, sizeof scene, "scenes/%s.json", name);
    snprintf(got, sizeof got, "%s/%s.png", outdir, name);
    snprintf(want, sizeof want, "tests/golden/%s.png", name);
    snprintf(diff, sizeof diff, "%s/%s.diff.png", outdir, name);
    render_to(scene, got);
    ck_assert_msg(tp_read(want, &b) == 0,
                  "%s: no golden image %s; render it with 'make golden' and look at it",
                  name, want);
    ck_assert_int_eq(tp_read(got, &a), 0);
    ck_assert_msg(a.width == b.width && a.height == b.height && a.channels == b.channels,
                  "%s: %dx%dx%d, golden %dx%dx%d", name, a.width, a.height,
                  a.channels, b.width, b.height, b.channels);
    over = compare(&a, &b, &maxd, diff);
    ck_assert_msg(maxd <= MAX_DIFF && over <= MAX_OVER2,
                  "%s: max difference %d, %.3f%% of pixels over 2; see %s and %s",
                  name, maxd, over * 100.0, got, diff);
    tp_free(&a);
    tp_free(&b);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("golden");
    ts_dir("golden", outdir, sizeof outdir);
    find_scenes();
    ts_add_loop(s, "scenes_match_golden_images",
                scene_matches_its_golden_image, 120, nscenes);
    return ts_run(s);
}
