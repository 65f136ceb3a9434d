/* The OpenEXR writer, on the OpenEXRCore C API: one scanline part, ZIP
 * compressed, written through a callback into memory, then to the sink
 * in one piece: the chunk offset table, which comes before the chunks,
 * is only written at the end, so the file cannot go out as it is made
 * when the sink is a pipe. Values are
 * linear and unclamped. The encoder's pack stage converts our floats to
 * half itself (user_data_type FLOAT into a HALF channel), rounding to
 * nearest even with inf, NaN and denormals kept (check_image pins this),
 * so no conversion code lives here. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "exr_c99.h"
#include "image_io.h"
#include "mem.h"

/* The most planes an image has: R G B A Z N.X N.Y N.Z. */
#define EXR_MAX_PLANES 8

/* The file as the encoder writes it, and where its first error message
 * goes. */
typedef struct exr_sink {
    unsigned char *data;
    size_t len, cap;
    char *msg;
    size_t size;
} exr_sink;

/* One channel of the file and the interleaved floats it is read from:
 * the value of pixel i is at base + i * stride bytes. */
typedef struct exr_plane {
    const char *name;
    exr_pixel_type_t type;
    const unsigned char *base;
    int32_t stride;
} exr_plane;

/* OpenEXR's error callback, silent. It is called with the context's
 * lock held where defining the file fails, and exr_get_user_data would
 * wait for that lock for ever: the message is the write callback's own,
 * or the result code's text. */
static void exr_quiet(exr_const_context_t ctxt, exr_result_t code,
                      const char *what)
{
    (void)ctxt;
    (void)code;
    (void)what;
}

/* The write callback: buffer at offset in the file in memory, which
 * grows to hold it. Returns sz, or -1 with the message in the sink when
 * out of memory. */
static int64_t exr_put(exr_const_context_t ctxt, void *ud, const void *buffer,
                       uint64_t sz, uint64_t offset,
                       exr_stream_error_func_ptr_t error_cb)
{
    exr_sink *s = ud;
    unsigned char *d = offset + sz <= SIZE_MAX
                           ? arr_grow(s->data, &s->cap, (size_t)(offset + sz), 1)
                           : NULL;
    (void)ctxt;
    (void)error_cb;
    if (!d) {
        if (!s->msg[0]) snprintf(s->msg, s->size, "out of memory");
        return -1;
    }
    s->data = d;
    if (offset > s->len) memset(d + s->len, 0, (size_t)offset - s->len);
    memcpy(d + offset, buffer, (size_t)sz);
    if (offset + sz > s->len) s->len = (size_t)(offset + sz);
    return (int64_t)sz;
}

static exr_plane exr_plane_of(const char *name, exr_pixel_type_t type,
                              const void *base, size_t stride)
{
    exr_plane p;
    p.name = name;
    p.type = type;
    p.base = base;
    p.stride = (int32_t)stride;
    return p;
}

/* Lists the channels im has, in any order: the part sorts them by name
 * and each is bound to its plane by name, not by position. */
static int exr_planes(const img *im, const img_format *fmt,
                      exr_plane out[EXR_MAX_PLANES])
{
    static const char *const rgba[4] = {"R", "G", "B", "A"};
    static const char *const nxyz[3] = {"N.X", "N.Y", "N.Z"};
    static const size_t nofs[3] = {offsetof(vec3, x), offsetof(vec3, y),
                                   offsetof(vec3, z)};
    exr_pixel_type_t colour = fmt->exr_float ? EXR_PIXEL_FLOAT : EXR_PIXEL_HALF;
    int n = 0, c;
    for (c = 0; c < 4; c++)
        out[n++] = exr_plane_of(rgba[c], colour, im->rgba + c,
                                4 * sizeof(float));
    if (im->depth)
        out[n++] = exr_plane_of("Z", EXR_PIXEL_FLOAT, im->depth,
                                sizeof(float));
    if (im->normal)
        for (c = 0; c < 3; c++)
            out[n++] = exr_plane_of(nxyz[c], EXR_PIXEL_FLOAT,
                                    (const unsigned char *)im->normal +
                                        nofs[c],
                                    sizeof(vec3));
    return n;
}

/* Declares the file's only part (so index 0 below): size, ZIP, channels;
 * then commits the header. */
static exr_result_t exr_define(exr_context_t ctxt, const img *im,
                               const exr_plane *planes, int n)
{
    exr_result_t rv;
    int part, i;
    rv = exr_add_part(ctxt, NULL, EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(ctxt, part, im->width,
                                                 im->height,
                                                 EXR_COMPRESSION_ZIP);
    for (i = 0; i < n && rv == EXR_ERR_SUCCESS; i++)
        rv = exr_add_channel(ctxt, part, planes[i].name, planes[i].type,
                             EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    return rv == EXR_ERR_SUCCESS ? exr_write_header(ctxt) : rv;
}

/* Points every channel of the encoder at its plane, from scanline y on.
 * A channel without a plane would be a bug here: refuse it. */
static exr_result_t exr_bind(exr_encode_pipeline_t *enc, const img *im, int y,
                             const exr_plane *planes, int n)
{
    int c, i;
    for (c = 0; c < enc->channel_count; c++) {
        exr_coding_channel_info_t *ch = &enc->channels[c];
        for (i = 0; i < n && strcmp(planes[i].name, ch->channel_name); i++)
            continue;
        if (i == n) return EXR_ERR_INVALID_ARGUMENT;
        ch->user_pixel_stride = planes[i].stride;
        ch->user_line_stride = planes[i].stride * im->width;
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_bytes_per_element = sizeof(float);
        ch->encode_from_ptr = planes[i].base +
                              (size_t)y * (size_t)ch->user_line_stride;
    }
    return EXR_ERR_SUCCESS;
}

/* Encodes and writes the chunks top to bottom with one reused pipeline. */
static exr_result_t exr_emit(exr_context_t ctxt, const img *im,
                             const exr_plane *planes, int n)
{
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    exr_chunk_info_t chunk;
    exr_result_t rv;
    int32_t lines;
    int y, started = 0;
    rv = exr_get_scanlines_per_chunk(ctxt, 0, &lines);
    for (y = 0; rv == EXR_ERR_SUCCESS && y < im->height; y += lines) {
        rv = exr_write_scanline_chunk_info(ctxt, 0, y, &chunk);
        if (rv != EXR_ERR_SUCCESS) break;
        rv = started ? exr_encoding_update(ctxt, 0, &chunk, &enc)
                     : exr_encoding_initialize(ctxt, 0, &chunk, &enc);
        if (rv != EXR_ERR_SUCCESS) break;
        rv = exr_bind(&enc, im, y, planes, n);
        if (rv == EXR_ERR_SUCCESS && !started)
            rv = exr_encoding_choose_default_routines(ctxt, 0, &enc);
        started = 1;
        if (rv == EXR_ERR_SUCCESS) rv = exr_encoding_run(ctxt, 0, &enc);
    }
    if (started) exr_encoding_destroy(ctxt, &enc);
    return rv;
}

/* Owns one write context from start to finish, and the file in memory;
 * the context is finished (and its memory freed) on every path. */
int img_exr_write(const img *im, const img_format *fmt, const img_sink *out,
                  const char *name, char *msg, size_t size)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctxt = NULL;
    exr_plane planes[EXR_MAX_PLANES];
    exr_sink sink;
    exr_result_t rv, fin;
    int n = exr_planes(im, fmt, planes), e;
    memset(&sink, 0, sizeof sink);
    sink.msg = msg;
    sink.size = size;
    msg[0] = '\0';
    init.error_handler_fn = exr_quiet;
    init.user_data = &sink;
    init.write_fn = exr_put;
    init.alloc_fn = mem_malloc;
    init.free_fn = mem_free;
    /* OpenEXR wants a name even for a stream, where it names nothing */
    rv = exr_start_write(&ctxt, name[0] ? name : "image", EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS) rv = exr_define(ctxt, im, planes, n);
    if (rv == EXR_ERR_SUCCESS) rv = exr_emit(ctxt, im, planes, n);
    if (ctxt) {
        /* finish writes the chunk offset table: its failure counts too */
        fin = exr_finish(&ctxt);
        if (rv == EXR_ERR_SUCCESS) rv = fin;
    }
    if (rv == EXR_ERR_SUCCESS) {
        errno = 0;
        if (out->write(out->ctx, sink.data, sink.len) == 0) {
            mem_free(sink.data);
            return 0;
        }
        e = errno ? errno : EIO;
        if (strerror_r(e, msg, size) != 0) snprintf(msg, size, "write error");
    } else if (!msg[0]) {
        snprintf(msg, size, "%s", exr_get_default_error_message(rv));
    }
    mem_free(sink.data);
    return -1;
}
