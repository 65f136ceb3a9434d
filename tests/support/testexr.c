/* Reading OpenEXR files back through OpenEXRCore, and writing small ones,
 * for the tests. */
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


/* Points each channel of the encoder at its plane, from the chunk's
 * corner (x, y) on. */
static void bind_planes(exr_encode_pipeline_t *enc, int width,
                        const tx_plane *planes, int n, int x, int y)
{
    int c, i;
    for (c = 0; c < enc->channel_count; c++) {
        exr_coding_channel_info_t *ch = &enc->channels[c];
        for (i = 0; i < n && strcmp(planes[i].name, ch->channel_name); i++)
            continue;
        ck_assert_int_lt(i, n);
        ch->encode_from_ptr =
            (const uint8_t *)(planes[i].data + (size_t)y * width + x);
        ch->user_pixel_stride = sizeof(float);
        ch->user_line_stride = (int32_t)sizeof(float) * width;
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_bytes_per_element = sizeof(float);
    }
}

/* Encodes the chunk ci, whose corner is (x, y), with enc; the first
 * chunk initialises enc. */
static void write_chunk(exr_context_t ctxt, exr_encode_pipeline_t *enc,
                        exr_chunk_info_t *ci, int first, int width,
                        const tx_plane *planes, int n, int x, int y)
{
    ck_assert_int_eq(first ? exr_encoding_initialize(ctxt, 0, ci, enc)
                           : exr_encoding_update(ctxt, 0, ci, enc),
                     EXR_ERR_SUCCESS);
    bind_planes(enc, width, planes, n, x, y);
    if (first)
        ck_assert_int_eq(exr_encoding_choose_default_routines(ctxt, 0, enc),
                         EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_encoding_run(ctxt, 0, enc), EXR_ERR_SUCCESS);
}

void tx_write(const char *path, int width, int height, const tx_plane *planes,
              int n, int tile)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    exr_context_t ctxt = NULL;
    exr_chunk_info_t ci;
    int part, i, x, y;
    int32_t lines;
    ck_assert_int_eq(exr_start_write(&ctxt, path, EXR_WRITE_FILE_DIRECTLY, &init),
                     EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_add_part(ctxt, NULL, tile ? EXR_STORAGE_TILED : EXR_STORAGE_SCANLINE,
                                  &part),
                     EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_initialize_required_attr_simple(ctxt, part, width, height,
                                                         EXR_COMPRESSION_ZIP),
                     EXR_ERR_SUCCESS);
    if (tile)
        ck_assert_int_eq(exr_set_tile_descriptor(ctxt, part, (uint32_t)tile, (uint32_t)tile,
                                                 EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN),
                         EXR_ERR_SUCCESS);
    for (i = 0; i < n; i++)
        ck_assert_int_eq(exr_add_channel(ctxt, part, planes[i].name, planes[i].type,
                                         EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
                         EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_write_header(ctxt), EXR_ERR_SUCCESS);
    if (tile) {
        for (y = 0; y < height; y += tile)
            for (x = 0; x < width; x += tile) {
                ck_assert_int_eq(exr_write_tile_chunk_info(ctxt, 0, x / tile, y / tile, 0, 0,
                                                           &ci),
                                 EXR_ERR_SUCCESS);
                write_chunk(ctxt, &enc, &ci, x == 0 && y == 0, width, planes, n, x, y);
            }
    } else {
        ck_assert_int_eq(exr_get_scanlines_per_chunk(ctxt, 0, &lines), EXR_ERR_SUCCESS);
        for (y = 0; y < height; y += lines) {
            ck_assert_int_eq(exr_write_scanline_chunk_info(ctxt, 0, y, &ci),
                             EXR_ERR_SUCCESS);
            write_chunk(ctxt, &enc, &ci, y == 0, width, planes, n, 0, y);
        }
    }
    exr_encoding_destroy(ctxt, &enc);
    ck_assert_int_eq(exr_finish(&ctxt), EXR_ERR_SUCCESS);
}
