/* libFuzzer target: the OpenEXR texture decoder. */
#include "fuzz.h"
#include "texture_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    file_buf b = fuzz_buf(data, size);
    sl_error err;
    tex *t;
    if (!b.data) return 0;
    if (tex_exr_decode("fuzz.exr", &b, &t, &err) == 0) tex_free(t);
    file_free(&b);
    return 0;
}
