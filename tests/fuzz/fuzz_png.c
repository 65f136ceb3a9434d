/* libFuzzer target: the PNG texture decoder, sRGB or linear by the
 * input's last byte. */
#include "fuzz.h"
#include "texture_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    file_buf b = fuzz_buf(data, size);
    sl_error err;
    tex *t;
    if (!b.data) return 0;
    if (tex_png_decode("fuzz.png", &b, size && (data[size - 1] & 1), &t, &err) == 0)
        tex_free(t);
    file_free(&b);
    return 0;
}
