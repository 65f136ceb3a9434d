/* libFuzzer target: a whole small render of a fuzzed scene (fuzz.h): the
 * first frame of each of the first jobs at most FUZZ_SIDE pixels a side
 * and FUZZ_SAMPLES samples, skipped when its meshes have more than
 * FUZZ_FACES faces or it has more than FUZZ_LIGHTS lights, so that no input
 * costs long; then encoded as PNG and OpenEXR into nothing. */
#include "fuzz.h"
#include "image.h"
#include "render.h"

#define FUZZ_SIDE 48
#define FUZZ_SAMPLES 2
#define FUZZ_FACES 20000
#define FUZZ_LIGHTS 16
#define FUZZ_JOBS 2

static int discard(void *ctx, const void *data, size_t n)
{
    (void)ctx;
    (void)data;
    (void)n;
    return 0;
}

/* Whether f is small enough to render, after its image is clamped. */
static int small_enough(scn_frame *f)
{
    long long faces = 0;
    int i;
    render_settings *r = &f->render;
    if (r->width > FUZZ_SIDE) r->width = FUZZ_SIDE;
    if (r->height > FUZZ_SIDE) r->height = FUZZ_SIDE;
    if (r->samples > FUZZ_SAMPLES) r->samples = FUZZ_SAMPLES;
    for (i = 0; i < f->nobjects; i++) faces += f->objects[i].mesh->nfaces;
    return faces <= FUZZ_FACES && f->nlights <= FUZZ_LIGHTS;
}

static void render_one(const scn_frame *f)
{
    const img_sink sink = {discard, NULL};
    img_format fmt;
    sl_error err;
    img im;
    if (render_frame(f, NULL, &im, NULL, &err) != 0) return;
    fmt.srgb = f->render.srgb;
    fmt.png_bits = f->render.png_bits;
    fmt.alpha = f->render.alpha;
    fmt.exr_float = f->render.exr_float;
    img_encode(&im, IMG_PNG, &fmt, &sink, "fuzz.png", &err);
    img_encode(&im, IMG_EXR, &fmt, &sink, "fuzz.exr", &err);
    img_free(&im);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sl_diag diag;
    scn_doc *doc;
    sl_diag_init(&diag);
    doc = fuzz_scene(data, size, &diag);
    if (doc) {
        size_t j, n = scn_job_count(doc);
        for (j = 0; j < n && j < FUZZ_JOBS; j++) {
            sl_job_info info;
            scn_frame f;
            sl_error err;
            if (scn_job(doc, j, &info) != 0 ||
                scn_frame_build(doc, j, info.first, &f, &err) != 0)
                continue;
            if (small_enough(&f)) render_one(&f);
            scn_frame_free(&f);
        }
    }
    scn_free(doc);
    sl_diag_free(&diag);
    return 0;
}
