/* The real meshes of ../shared/models render: each is framed by its
 * bounding box and rendered at 320x240 through the public API, every face
 * submitted and a fair share of the image covered. The images stay in
 * $BUILD/tests/models/ to be looked at. Skipped when the folder is absent
 * (a fresh clone has none). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "mesh.h"
#include "scanlit.h"
#include "testsuite.h"

#define MODELS "../shared/models"

/* The folders of the rendered images and of the scenes ($BUILD/tests/...),
 * and the project root the scenes name the models from. */
static char out[512], tmp[512], root[1024];

static const char *const models[] = {
    "stanford-bunny.obj", "teapot.obj", "suzanne.obj", "spot.obj", "cow.obj",
    "fandisk.obj", "beast.obj", "nefertiti.obj", "homer.obj", "igea.ply"};

/* Writes a scene that frames the mesh at path (centre c, radius r) seen
 * from the front-right and above, with culling off (some models are not
 * consistently oriented). */
static void write_scene(const char *scene, const char *path, vec3 c, float r)
{
    FILE *f = fopen(scene, "w");
    ck_assert_ptr_nonnull(f);
    fprintf(f,
            "{\"render\": {\"width\": 320, \"height\": 240, \"shading\": \"gouraud\", \"cull\": \"none\"},\n"
            " \"camera\": {\"position\": [%g, %g, %g], \"target\": [%g, %g, %g], \"fov\": 40,\n"
            "            \"near\": %g, \"far\": %g},\n"
            " \"lights\": [{\"type\": \"directional\", \"direction\": [-0.5, -0.7, -1]}],\n"
            " \"materials\": {\"clay\": {\"diffuse\": [0.8, 0.7, 0.6], \"two_sided\": true}},\n"
            " \"meshes\": {\"m\": {\"file\": \"%s\"}},\n"
            " \"objects\": [{\"mesh\": \"m\", \"material\": \"clay\"}]}\n",
            c.x + 1.2 * r, c.y + 0.8 * r, c.z + 2.4 * r, c.x, c.y, c.z, 0.01 * r, 10 * r, path);
    fclose(f);
}

START_TEST(model_renders_every_face)
{
    char path[512], scene[1024], png[1024], file[1536];
    const char *name = models[_i];
    mesh m;
    sl_error e;
    sl_diag d;
    sl_scene *s;
    sl_image *im;
    sl_stats st;
    vec3 lo = v3(INFINITY, INFINITY, INFINITY), hi = v3(-INFINITY, -INFINITY, -INFINITY);
    const float *px;
    uint32_t i;
    long covered = 0;
    snprintf(path, sizeof path, MODELS "/%s", name);
    ck_assert_msg(mesh_load_file(&m, path, 1, &e) == 0, "%s: %s", name, e.message);
    for (i = 0; i < m.nverts; i++) {
        lo = v3(fminf(lo.x, m.pos[i].x), fminf(lo.y, m.pos[i].y), fminf(lo.z, m.pos[i].z));
        hi = v3(fmaxf(hi.x, m.pos[i].x), fmaxf(hi.y, m.pos[i].y), fmaxf(hi.z, m.pos[i].z));
    }
    /* named from the root: a relative name would resolve against tmp */
    snprintf(file, sizeof file, "%s/" MODELS "/%s", root, name);
    snprintf(scene, sizeof scene, "%s/model-%s.json", tmp, name);
    write_scene(scene, file, v3_scale(v3_add(lo, hi), 0.5f), 0.5f * v3_len(v3_sub(hi, lo)));
    sl_diag_init(&d);
    s = sl_scene_load(scene, NULL, &d);
    ck_assert_msg(s != NULL, "%s: %s", name, d.count ? d.items[0].message : "?");
    im = sl_render(s, 0, 1, NULL, &st, &e);
    ck_assert_msg(im != NULL, "%s: %s", name, e.message);
    ck_assert_int_eq(st.faces_in, (long long)m.nfaces);
    px = sl_image_pixels(im);
    for (i = 0; i < 320 * 240; i++) covered += px[4 * i + 3] > 0.5f;
    /* a model framed by its bounding sphere covers well over 5% */
    ck_assert_msg(covered > 320 * 240 / 20, "%s covers %ld pixels", name, covered);
    snprintf(png, sizeof png, "%s/%.*s.png", out, (int)(strrchr(name, '.') - name), name);
    ck_assert_int_eq(sl_image_write(im, png, &e), 0);
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
    mesh_free(&m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("models");
    struct stat st;
    int n = (int)(sizeof models / sizeof *models);
    if (!getcwd(root, sizeof root)) return 1;
    ts_dir("models", out, sizeof out);
    ts_dir("tmp", tmp, sizeof tmp);
    if (stat(MODELS, &st) == 0)
        ts_add_loop(s, "models_render", model_renders_every_face, 60, n);
    else
        ts_skip("models_render", n, MODELS " not found");
    return ts_run(s);
}
