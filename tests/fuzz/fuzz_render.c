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

/* Renders f, its image clamped, when its meshes and lights are few
 * enough, and encodes it both ways. */
static void render_small(scn_frame *f)
{
    const img_sink sink = {discard, NULL};
    render_settings *r = &f->render;
    long long faces = 0;
    img_format fmt;
    sl_error err;
    img im;
    int i;
    if (r->width > FUZZ_SIDE) r->width = FUZZ_SIDE;
    if (r->height > FUZZ_SIDE) r->height = FUZZ_SIDE;
    if (r->samples > FUZZ_SAMPLES) r->samples = FUZZ_SAMPLES;
    for (i = 0; i < f->nobjects; i++) faces += f->objects[i].mesh->nfaces;
    if (faces > FUZZ_FACES || f->nlights > FUZZ_LIGHTS) return;
    if (render_frame(f, NULL, &im, NULL, &err) != 0) return;
    fmt.srgb = r->srgb;
    fmt.png_bits = r->png_bits;
    fmt.alpha = r->alpha;
    fmt.exr_float = r->exr_float;
    img_encode(&im, IMG_PNG, &fmt, 1, &sink, "fuzz.png", &err);
    img_encode(&im, IMG_EXR, &fmt, 1, &sink, "fuzz.exr", &err);
    img_free(&im);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_frames(data, size, FUZZ_JOBS, render_small);
    return 0;
}
