/* Reading OpenEXR files back through OpenEXRCore, for the tests. */
#include <check.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "testexr.h"

exr_context_t tx_open(const char *path)
{
    exr_context_t ctxt = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    ck_assert_int_eq(exr_start_read(&ctxt, path, &init), EXR_ERR_SUCCESS);
    return ctxt;
}

/* Decodes channel name of part 0 into out (width * height elements of
 * elem bytes, as type): HALF gives the raw half bits. The other channels
 * are decoded into a scratch buffer: OpenEXRCore 3.1's fast unpackers do
 * not all honour a NULL decode_to_ptr. */
void tx_channel(exr_context_t ctxt, const char *name,
                        exr_pixel_type_t type, void *out, int elem)
{
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    exr_attr_box2i_t dw;
    int32_t lines, y, width;
    int c, found = 0;
    size_t plane;
    uint8_t *junk;
    ck_assert_int_eq(exr_get_data_window(ctxt, 0, &dw), EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_get_scanlines_per_chunk(ctxt, 0, &lines),
                     EXR_ERR_SUCCESS);
    width = dw.max.x - dw.min.x + 1;
    plane = (size_t)width * (size_t)(dw.max.y - dw.min.y + 1) * 4;
    junk = malloc(plane * 8);
    ck_assert_ptr_nonnull(junk);
    for (y = dw.min.y; y <= dw.max.y; y += lines) {
        exr_chunk_info_t ci;
        size_t row0 = (size_t)(y - dw.min.y) * (size_t)width * elem;
        ck_assert_int_eq(exr_read_scanline_chunk_info(ctxt, 0, y, &ci),
                         EXR_ERR_SUCCESS);
        ck_assert_int_eq(y == dw.min.y
                             ? exr_decoding_initialize(ctxt, 0, &ci, &dec)
                             : exr_decoding_update(ctxt, 0, &ci, &dec),
                         EXR_ERR_SUCCESS);
        ck_assert_int_le(dec.channel_count, 8);
        for (c = 0; c < dec.channel_count; c++) {
            exr_coding_channel_info_t *ch = &dec.channels[c];
            int mine = strcmp(ch->channel_name, name) == 0;
            found |= mine;
            ch->decode_to_ptr = (mine ? (uint8_t *)out : junk + c * plane) +
                                row0;
            ch->user_pixel_stride = elem;
            ch->user_line_stride = elem * width;
            ch->user_data_type = (uint16_t)type;
            ch->user_bytes_per_element = (int16_t)elem;
        }
        ck_assert_msg(found, "no channel %s", name);
        if (y == dw.min.y)
            ck_assert_int_eq(exr_decoding_choose_default_routines(ctxt, 0,
                                                                  &dec),
                             EXR_ERR_SUCCESS);
        ck_assert_int_eq(exr_decoding_run(ctxt, 0, &dec), EXR_ERR_SUCCESS);
    }
    exr_decoding_destroy(ctxt, &dec);
    free(junk);
}

