/* The OpenEXR texture decoder, on the OpenEXRCore C API reading the file
 * from memory: part 0, scanlines or level 0 of tiles, chunk by chunk with
 * one reused pipeline, the colour channels decoded as float straight into
 * level 0. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "exr_c99.h"
#include "mem.h"
#include "lim.h"
#include "texture_io.h"

/* The file, and the first error message OpenEXRCore gives, which names
 * the root cause; later ones are usually its consequences. */
typedef struct exr_src {
    const unsigned char *data;
    size_t len;
    char msg[256];
} exr_src;

/* Where the channels go. Channels we do not use still get a destination,
 * the scratch buffer: OpenEXRCore 3.1's fast unpackers do not all skip a
 * channel left without one. */
typedef struct exr_plan {
    int grey;                /* no R, G or B: Y goes to R, copied on after */
    unsigned char *scratch;  /* one chunk of one channel, or NULL if unused */
    const tex_level *l;
} exr_plan;

static void exr_on_error(exr_const_context_t ctxt, exr_result_t code,
                         const char *what)
{
    void *ud = NULL;
    exr_src *s;
    (void)code;
    if (exr_get_user_data(ctxt, &ud) != EXR_ERR_SUCCESS || !ud) return;
    s = ud;
    if (!s->msg[0]) snprintf(s->msg, sizeof s->msg, "%s", what);
}

/* Fills err with OpenEXRCore's first message, or the text of rv when it
 * gave none (its message for running out of memory names only a size);
 * returns -1. */
static int exr_fail(const char *path, const exr_src *src, exr_result_t rv,
                    sl_error *err)
{
    if (rv == EXR_ERR_OUT_OF_MEMORY)
        return err_set(err, path, 0, 0, "", "cannot decode OpenEXR: out of memory");
    return err_set(err, path, 0, 0, "", "cannot decode OpenEXR: %s",
                   src->msg[0] ? src->msg : exr_get_default_error_message(rv));
}

/* The read callback, as pread: what there is of sz bytes at offset. A
 * short count is how OpenEXRCore learns that a chunk lies past the end. */
static int64_t exr_take(exr_const_context_t ctxt, void *ud, void *buffer,
                        uint64_t sz, uint64_t offset,
                        exr_stream_error_func_ptr_t error_cb)
{
    const exr_src *s = ud;
    uint64_t n;
    (void)ctxt;
    (void)error_cb;
    if (offset >= s->len) return 0;
    n = s->len - offset < sz ? s->len - offset : sz;
    memcpy(buffer, s->data + offset, (size_t)n);
    return (int64_t)n;
}

/* The size callback, which lets OpenEXRCore check the chunk offsets. */
static int64_t exr_size(exr_const_context_t ctxt, void *ud)
{
    (void)ctxt;
    return (int64_t)((const exr_src *)ud)->len;
}

/* The texel component channel name fills, or -1 for none. */
static int exr_slot(const exr_plan *p, const char *name)
{
    if (p->grey) return strcmp(name, "Y") == 0 ? 0 : -1;
    if (strcmp(name, "R") == 0) return 0;
    if (strcmp(name, "G") == 0) return 1;
    if (strcmp(name, "B") == 0) return 2;
    return -1;
}

/* Chooses the channels: R, G and B, else Y. Returns 0 with p->grey set
 * and *unused the number of other channels, or -1 with err filled when
 * there is nothing to read or what there is is subsampled. */
static int exr_survey(const char *path, exr_const_context_t ctxt,
                      exr_plan *p, int *unused, sl_error *err)
{
    const exr_attr_chlist_t *list = NULL;
    int i, rgb = 0, y = 0;
    if (exr_get_channels(ctxt, 0, &list) != EXR_ERR_SUCCESS || !list)
        return err_set(err, path, 0, 0, "", "OpenEXR image without a channel list");
    for (i = 0; i < list->num_channels; i++) {
        const char *name = list->entries[i].name.str;
        rgb += !strcmp(name, "R") || !strcmp(name, "G") || !strcmp(name, "B");
        y += !strcmp(name, "Y");
    }
    if (!rgb && !y)
        return err_set(err, path, 0, 0, "", "OpenEXR image has no R, G, B or Y channel");
    p->grey = !rgb;
    *unused = 0;
    for (i = 0; i < list->num_channels; i++) {
        const exr_attr_chlist_entry_t *e = &list->entries[i];
        if (exr_slot(p, e->name.str) < 0) {
            ++*unused;
        } else if (e->x_sampling != 1 || e->y_sampling != 1) {
            return err_set(err, path, 0, 0, "",
                           "OpenEXR channel %s is subsampled; textures need every texel",
                           e->name.str);
        }
    }
    return 0;
}

/* Points every channel of the chunk at its destination, the chunk's
 * corner being texel (x, y) of level 0, counted from the top-left. The
 * unused ones keep their own type, so nothing is converted for them. */
static void exr_bind(exr_decode_pipeline_t *dec, const exr_plan *p, int x, int y)
{
    int c;
    for (c = 0; c < dec->channel_count; c++) {
        exr_coding_channel_info_t *ch = &dec->channels[c];
        int slot = exr_slot(p, ch->channel_name);
        if (slot < 0) {
            ch->decode_to_ptr = p->scratch;
            ch->user_pixel_stride = ch->bytes_per_element;
            ch->user_line_stride = ch->width * ch->bytes_per_element;
            ch->user_data_type = ch->data_type;
            ch->user_bytes_per_element = ch->bytes_per_element;
            continue;
        }
        ch->decode_to_ptr = (uint8_t *)(p->l->rgb + 3 * ((size_t)y * (size_t)p->l->width +
                                                         (size_t)x) + slot);
        ch->user_pixel_stride = 3 * sizeof(float);
        ch->user_line_stride = 3 * (int32_t)sizeof(float) * p->l->width;
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_bytes_per_element = sizeof(float);
    }
}

/* Decodes one chunk whose corner is texel (x, y), first initialising the
 * pipeline when it is the first. The chunk's extent comes from the
 * header, which gave the level its size; it is checked all the same,
 * since the decoder writes wherever it is pointed. */
static exr_result_t exr_chunk(exr_const_context_t ctxt, exr_decode_pipeline_t *dec,
                              const exr_chunk_info_t *ci, int first,
                              const exr_plan *p, int x, int y)
{
    exr_result_t rv;
    if (ci->width > p->l->width - x || ci->height > p->l->height - y)
        return EXR_ERR_CORRUPT_CHUNK;
    rv = first ? exr_decoding_initialize(ctxt, 0, ci, dec)
               : exr_decoding_update(ctxt, 0, ci, dec);
    if (rv != EXR_ERR_SUCCESS) return rv;
    exr_bind(dec, p, x, y);
    if (first) rv = exr_decoding_choose_default_routines(ctxt, 0, dec);
    return rv == EXR_ERR_SUCCESS ? exr_decoding_run(ctxt, 0, dec) : rv;
}

/* The chunks of scanlines, from the data window's top row (top) down. */
static exr_result_t exr_scanlines(exr_const_context_t ctxt, exr_decode_pipeline_t *dec,
                                  const exr_plan *p, int top, int32_t lines)
{
    exr_result_t rv = EXR_ERR_SUCCESS;
    exr_chunk_info_t ci;
    int y;
    for (y = 0; rv == EXR_ERR_SUCCESS && y < p->l->height; y += lines) {
        rv = exr_read_scanline_chunk_info(ctxt, 0, top + y, &ci);
        if (rv == EXR_ERR_SUCCESS) rv = exr_chunk(ctxt, dec, &ci, y == 0, p, 0, y);
    }
    return rv;
}

/* The tiles of level 0, tw x th texels each, row by row of tiles. */
static exr_result_t exr_tiles(exr_const_context_t ctxt, exr_decode_pipeline_t *dec,
                              const exr_plan *p, uint32_t tw, uint32_t th)
{
    exr_result_t rv = EXR_ERR_SUCCESS;
    exr_chunk_info_t ci;
    int tx, ty;
    int nx = (int)(((uint64_t)p->l->width + tw - 1) / tw);
    int ny = (int)(((uint64_t)p->l->height + th - 1) / th);
    for (ty = 0; ty < ny && rv == EXR_ERR_SUCCESS; ty++)
        for (tx = 0; tx < nx && rv == EXR_ERR_SUCCESS; tx++) {
            rv = exr_read_tile_chunk_info(ctxt, 0, tx, ty, 0, 0, &ci);
            if (rv == EXR_ERR_SUCCESS)
                rv = exr_chunk(ctxt, dec, &ci, tx == 0 && ty == 0, p,
                               (int)(tx * tw), (int)(ty * th));
        }
    return rv;
}

/* The largest chunk, w x h texels, as the part is stored (0 for a size
 * that makes no sense). */
static exr_result_t exr_chunk_size(exr_const_context_t ctxt, exr_storage_t storage,
                                   const tex_level *l, uint32_t *w, uint32_t *h)
{
    exr_tile_level_mode_t levels;
    exr_tile_round_mode_t round;
    int32_t lines = 0;
    exr_result_t rv;
    if (storage == EXR_STORAGE_TILED)
        return exr_get_tile_descriptor(ctxt, 0, w, h, &levels, &round);
    rv = exr_get_scanlines_per_chunk(ctxt, 0, &lines);
    *w = (uint32_t)l->width;
    *h = lines > 0 ? (uint32_t)lines : 0;
    return rv;
}

/* Decodes every chunk of level 0 of part 0 into p->l, the scratch buffer
 * (when some channel is unused) no bigger than the image. */
static exr_result_t exr_decode_all(exr_const_context_t ctxt, exr_storage_t storage,
                                   exr_plan *p, int top, int unused)
{
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    exr_result_t rv;
    uint32_t w, h;
    rv = exr_chunk_size(ctxt, storage, p->l, &w, &h);
    if (rv != EXR_ERR_SUCCESS) return rv;
    if (w == 0 || h == 0) return EXR_ERR_INVALID_ATTR;
    if (unused) {
        size_t cols = w < (uint32_t)p->l->width ? w : (size_t)p->l->width;
        size_t rows = h < (uint32_t)p->l->height ? h : (size_t)p->l->height;
        if (!(p->scratch = mem_malloc(cols * rows * sizeof(float)))) return EXR_ERR_OUT_OF_MEMORY;
    }
    rv = storage == EXR_STORAGE_TILED ? exr_tiles(ctxt, &dec, p, w, h)
                                      : exr_scanlines(ctxt, &dec, p, top, (int32_t)h);
    exr_decoding_destroy(ctxt, &dec);
    mem_free(p->scratch);
    p->scratch = NULL;
    return rv;
}

/* A grey image was decoded into R alone. */
static void exr_spread_grey(const tex_level *l)
{
    size_t i, n = (size_t)l->width * (size_t)l->height;
    for (i = 0; i < n; i++) l->rgb[3 * i + 1] = l->rgb[3 * i + 2] = l->rgb[3 * i];
}

/* A texel that is not finite (OpenEXR holds NaN and infinity) would make
 * every pixel it is sampled into, and the mip levels above it, NaN:
 * refused, naming the first, counted from the top-left. 0, or -1 with
 * err filled. */
static int exr_check_finite(const char *path, const tex_level *l, sl_error *err)
{
    size_t i, n = (size_t)l->width * (size_t)l->height * 3;
    for (i = 0; i < n; i++)
        if (!isfinite(l->rgb[i]))
            return err_set(err, path, 0, 0, "", "texel (%zu, %zu) is %s: a texture must be finite",
                           i / 3 % (size_t)l->width, i / 3 / (size_t)l->width,
                           isnan(l->rgb[i]) ? "NaN" : "infinite");
    return 0;
}

/* The most bytes of image data one byte of a part compressed as c gives
 * (RLE makes at most 128 of 2), or 0 when no bound is known here (PIZ,
 * PXR24, B44, DWA: left to the decoder, which stops at the file's end). */
static unsigned exr_ratio(exr_compression_t c)
{
    switch (c) {
    case EXR_COMPRESSION_NONE: return 1;
    case EXR_COMPRESSION_RLE:
    case EXR_COMPRESSION_ZIPS:
    case EXR_COMPRESSION_ZIP: return LIM_DEFLATE_RATIO;
    default: return 0;
    }
}

/* Refuses a header whose level 0 of w x h, with every channel it lists,
 * needs more chunks than len bytes have room for in their offset table,
 * or more data than len bytes compressed as it says can hold, before
 * anything is allocated for it. 0, or -1 with err filled. */
static int exr_check_data(const char *path, exr_const_context_t ctxt, long long w,
                          long long h, size_t len, sl_error *err)
{
    const exr_attr_chlist_t *list = NULL;
    exr_compression_t comp;
    unsigned long long bytes = 0;
    unsigned ratio;
    int32_t chunks;
    int i;
    /* whatever the compression, each chunk has its 8-byte entry in the
     * offset table after the header */
    if (exr_get_chunk_count(ctxt, 0, &chunks) == EXR_ERR_SUCCESS &&
        (unsigned long long)chunks * 8u > len)
        return err_set(err, path, 0, 0, "",
                       "texture is %lld x %lld texels in %ld chunks, more than an OpenEXR "
                       "file of %zu bytes can hold", w, h, (long)chunks, len);
    if (exr_get_compression(ctxt, 0, &comp) != EXR_ERR_SUCCESS || !(ratio = exr_ratio(comp)) ||
        exr_get_channels(ctxt, 0, &list) != EXR_ERR_SUCCESS || !list)
        return 0;
    for (i = 0; i < list->num_channels; i++) {
        const exr_attr_chlist_entry_t *e = &list->entries[i];
        if (e->x_sampling > 0 && e->y_sampling > 0)
            bytes += (unsigned long long)(w / e->x_sampling) * (unsigned long long)(h / e->y_sampling) *
                     (e->pixel_type == EXR_PIXEL_HALF ? 2u : 4u);
    }
    if (bytes > (unsigned long long)ratio * len)
        return err_set(err, path, 0, 0, "",
                       "texture is %lld x %lld texels, %llu bytes of image data, more than an "
                       "OpenEXR file of %zu bytes can hold", w, h, bytes, len);
    return 0;
}

/* Checks part 0 (storage, size, channels, data enough for its size)
 * before allocating, then decodes it into a new chain, every texel
 * finite. Returns 0 with *out set, or -1 with err filled and nothing
 * allocated. */
static int exr_read_part(const char *path, exr_const_context_t ctxt,
                         const exr_src *src, tex **out, sl_error *err)
{
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    exr_plan plan;
    exr_result_t rv;
    tex *t;
    int unused = 0;
    if ((rv = exr_get_storage(ctxt, 0, &storage)) != EXR_ERR_SUCCESS ||
        (rv = exr_get_data_window(ctxt, 0, &dw)) != EXR_ERR_SUCCESS)
        return exr_fail(path, src, rv, err);
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
        return err_set(err, path, 0, 0, "", "deep OpenEXR images are not textures");
    if (tex_check_size(path, (long long)dw.max.x - dw.min.x + 1,
                       (long long)dw.max.y - dw.min.y + 1, err) != 0 ||
        exr_survey(path, ctxt, &plan, &unused, err) != 0 ||
        exr_check_data(path, ctxt, (long long)dw.max.x - dw.min.x + 1,
                       (long long)dw.max.y - dw.min.y + 1, src->len, err) != 0)
        return -1;
    if (!(t = tex_alloc(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1, 0)))
        return err_set(err, path, 0, 0, "", "out of memory");
    plan.scratch = NULL;
    plan.l = &t->level[0];
    rv = exr_decode_all(ctxt, storage, &plan, dw.min.y, unused);
    if (rv != EXR_ERR_SUCCESS) {
        tex_free(t);
        return exr_fail(path, src, rv, err);
    }
    if (exr_check_finite(path, plan.l, err) != 0) {
        tex_free(t);
        return -1;
    }
    if (plan.grey) exr_spread_grey(plan.l);
    *out = t;
    return 0;
}

/* Owns the read context, which is finished (its memory freed) on every
 * path. */
int tex_exr_decode(const char *path, const file_buf *f, tex **out,
                   sl_error *err)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctxt = NULL;
    exr_src src;
    exr_result_t rv;
    int rc;
    *out = NULL;
    src.data = (const unsigned char *)f->data;
    src.len = f->len;
    src.msg[0] = '\0';
    init.error_handler_fn = exr_on_error;
    init.user_data = &src;
    init.read_fn = exr_take;
    init.size_fn = exr_size;
    init.alloc_fn = mem_malloc;
    init.free_fn = mem_free;
    rv = exr_start_read(&ctxt, path, &init);
    if (rv == EXR_ERR_SUCCESS)
        rc = exr_read_part(path, ctxt, &src, out, err);
    else
        rc = exr_fail(path, &src, rv, err);
    if (ctxt) exr_finish(&ctxt);
    return rc;
}
