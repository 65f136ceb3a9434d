/* The PNG writer. The container (signature, IHDR, sRGB or gAMA, IDAT,
 * IEND) is written here and the image data deflated by zlib, in pieces
 * of whole rows, several at once on the caller's threads: libpng would
 * deflate one stream on one thread, which for a 1080p frame takes as long
 * as rendering it. Each piece is a raw deflate stream of its own, ended
 * on a byte boundary (Z_SYNC_FLUSH), the last with the final block
 * (Z_FINISH). Behind one zlib header and followed by the Adler-32 of the
 * whole, combined from the pieces', they are one valid zlib stream, each
 * piece one IDAT chunk. Pieces are cut by the row size alone, so the
 * bytes written do not depend on the number of threads. */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <zlib.h>
#include "array.h"
#include "image_io.h"
#include "mem.h"
#include "pool.h"

/* Filtered bytes per piece, about: pieces enough for two threads to share
 * a 640x480 frame, each long enough that starting deflate's window afresh
 * costs under 1% of the file. */
enum { PNG_PIECE_BYTES = 1 << 17 };

/* zlib level 1 with the Up filter: in batch work the time counts more
 * than the size. A 1080p frame of shaded spheres deflates in about half
 * the time of level 3 and a fifth of level 6, for a file some 10% larger
 * than level 3's and 30% larger than level 6's (Blender's default PNG
 * compression is about level 1 too). FLEVEL 0 in the
 * zlib header says "fastest" (RFC 1950). */
enum { PNG_LEVEL = 1, PNG_FILTER_UP = 2 };
static const unsigned char png_zlib_header[2] = {0x78, 0x01};

/* What deflates one piece at a time: its stream, the piece's deflated
 * bytes, three rows (the third one byte longer) (this one, the one above, filtered) and the piece's
 * Adler-32 and length. A slot is used by one piece at a time. */
typedef struct png_slot {
    z_stream z;
    int z_ready;
    unsigned char *out;
    size_t cap, len;
    unsigned char *rows;
    uLong adler;
    size_t raw;
    int failed;         /* a zlib error, Z_MEM_ERROR when out of memory */
} png_slot;

/* One image's encoding: the rows, how they are cut, and a slot for each
 * piece of a wave (the pieces deflated at once). */
typedef struct png_job {
    const img *im;
    const img_format *fmt;
    const img_srgb8 *srgb8;
    size_t rowbytes;    /* a row's samples, without its filter byte */
    int per_piece;      /* rows */
    int pieces;
    int first;          /* the wave's first piece */
    png_slot *slots;
} png_job;

static voidpf png_zalloc(voidpf opaque, uInt items, uInt size)
{
    (void)opaque;
    return mem_calloc(items, size);
}

static void png_zfree(voidpf opaque, voidpf p)
{
    (void)opaque;
    mem_free(p);
}

/* Converts one row of linear RGBA floats to PNG samples (img_png_level;
 * alpha is always linear). 16-bit samples are big-endian, as PNG stores
 * them. */
static void png_fill_row(const float *src, int width, const img_format *fmt,
                         const img_srgb8 *srgb8, unsigned char *row)
{
    int nch = fmt->alpha ? 4 : 3, x, c;
    float max = fmt->png_bits == 16 ? 65535.0f : 255.0f;
    for (x = 0; x < width; x++)
        for (c = 0; c < nch; c++) {
            float v = src[x * 4 + c];
            unsigned q = c < 3 ? img_png_level(v, fmt, srgb8) : img_quantise(v, max);
            if (fmt->png_bits == 16) *row++ = (unsigned char)(q >> 8);
            *row++ = (unsigned char)(q & 0xff);
        }
}

/* Row y of the image as PNG samples: its levels as they are (RGBA) or
 * without alpha, or its floats converted. */
static void png_row(const png_job *j, int y, unsigned char *row)
{
    const img *im = j->im;
    const unsigned char *src;
    int x;
    if (!im->levels) {
        png_fill_row(im->rgba + (size_t)y * (size_t)im->width * 4, im->width, j->fmt, j->srgb8, row);
        return;
    }
    src = im->levels + (size_t)y * im->stride;
    if (j->fmt->alpha) {
        memcpy(row, src, j->rowbytes);
        return;
    }
    for (x = 0; x < im->width; x++, src += 4, row += 3) memcpy(row, src, 3);
}

/* Deflates the n bytes at data into s's output, growing it, with flush
 * (Z_NO_FLUSH, Z_SYNC_FLUSH or Z_FINISH). Returns Z_OK, or a zlib error
 * (Z_MEM_ERROR when the output cannot grow). */
static int png_deflate(png_slot *s, const unsigned char *data, size_t n, int flush)
{
    int rc;
    void *tmp;
    s->z.next_in = (Bytef *)data;
    s->z.avail_in = (uInt)n;
    do {
        if (s->cap - s->len < 64 && ARR_RESERVE(s->out, s->cap, s->len + PNG_PIECE_BYTES / 8, tmp))
            return Z_MEM_ERROR;
        s->z.next_out = s->out + s->len;
        s->z.avail_out = (uInt)(s->cap - s->len);
        rc = deflate(&s->z, flush);
        s->len = s->cap - s->z.avail_out;
        if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) return rc;
    } while (s->z.avail_out == 0 || s->z.avail_in > 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
    return Z_OK;
}

/* out = cur - above, byte by byte modulo 256, eight bytes at a time: the
 * high bit of each byte is taken out so that no borrow crosses into the
 * next byte, and put back by the exclusive or. */
static void png_up(unsigned char *out, const unsigned char *cur, const unsigned char *above,
                   size_t n)
{
    const uint64_t high = 0x8080808080808080u;
    size_t k = 0;
    for (; k + 8 <= n; k += 8) {
        uint64_t a, b, d;
        memcpy(&a, cur + k, 8);
        memcpy(&b, above + k, 8);
        d = ((a | high) - (b & ~high)) ^ ((a ^ ~b) & high);
        memcpy(out + k, &d, 8);
    }
    for (; k < n; k++) out[k] = (unsigned char)(cur[k] - above[k]);
}

/* Filters and deflates piece p into s: its rows, each the Up filter's
 * byte and differences from the row above (zeros above the first). */
static int png_piece(const png_job *j, int p, png_slot *s)
{
    size_t n = j->rowbytes;
    unsigned char *cur = s->rows, *above = cur + n, *filt = above + n, *swap;
    int y = p * j->per_piece, end = y + j->per_piece, rc = Z_OK;
    if (end > j->im->height) end = j->im->height;
    s->len = 0;
    s->raw = 0;
    s->adler = adler32(0L, Z_NULL, 0);
    if (!s->z_ready) {
        s->z.zalloc = png_zalloc;
        s->z.zfree = png_zfree;
        if ((rc = deflateInit2(&s->z, PNG_LEVEL, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY)) != Z_OK)
            return rc;
        s->z_ready = 1;
    } else if ((rc = deflateReset(&s->z)) != Z_OK) {
        return rc;
    }
    if (y > 0) png_row(j, y - 1, above);
    else memset(above, 0, n);
    for (; y < end && rc == Z_OK; y++) {
        png_row(j, y, cur);
        filt[0] = PNG_FILTER_UP;
        png_up(filt + 1, cur, above, n);
        s->adler = adler32(s->adler, filt, (uInt)(n + 1));
        s->raw += n + 1;
        rc = png_deflate(s, filt, n + 1,
                         y + 1 < end ? Z_NO_FLUSH : p + 1 == j->pieces ? Z_FINISH : Z_SYNC_FLUSH);
        swap = cur;
        cur = above;
        above = swap;
    }
    return rc;
}

/* pool_for's piece of a wave: pieces first+lo .. first+hi, slot lo .. hi. */
static void png_wave(void *ctx, size_t lo, size_t hi)
{
    png_job *j = ctx;
    size_t i;
    for (i = lo; i < hi; i++) j->slots[i].failed = png_piece(j, j->first + (int)i, &j->slots[i]);
}

/* The sink and what went wrong on it. */
typedef struct png_out {
    const img_sink *sink;
    int failed;         /* errno of the first failed write */
} png_out;

static void png_put(png_out *o, const void *data, size_t n)
{
    errno = 0;
    if (!o->failed && o->sink->write(o->sink->ctx, data, n) != 0) o->failed = errno ? errno : EIO;
}

static void png_be32(unsigned char *p, unsigned long v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* A chunk of type whose data are the n spans of part/len, one after the
 * other, with its length and CRC. */
static void png_chunk(png_out *o, const char *type, const unsigned char *const *part,
                      const size_t *len, int n)
{
    unsigned char head[8], crc[4];
    uLong c = crc32(0L, Z_NULL, 0);
    size_t total = 0;
    int i;
    for (i = 0; i < n; i++) total += len[i];
    png_be32(head, (unsigned long)total);
    memcpy(head + 4, type, 4);
    c = crc32(c, head + 4, 4);
    png_put(o, head, 8);
    for (i = 0; i < n; i++) {
        c = crc32(c, part[i], (uInt)len[i]);
        png_put(o, part[i], len[i]);
    }
    png_be32(crc, c);
    png_put(o, crc, 4);
}

/* A chunk of one span. */
static void png_chunk1(png_out *o, const char *type, const unsigned char *data, size_t n)
{
    png_chunk(o, type, &data, &n, 1);
}

/* Signature, header and the colour space: sRGB (perceptual intent), or
 * gAMA 1.0 so that viewers know the samples are linear. */
static void png_head(png_out *o, const img *im, const img_format *fmt)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char srgb[1] = {0};
    unsigned char ihdr[13], gama[4];
    png_put(o, sig, sizeof sig);
    png_be32(ihdr, (unsigned long)im->width);
    png_be32(ihdr + 4, (unsigned long)im->height);
    ihdr[8] = (unsigned char)fmt->png_bits;
    ihdr[9] = fmt->alpha ? 6 : 2;   /* RGBA, RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    png_chunk1(o, "IHDR", ihdr, sizeof ihdr);
    if (fmt->srgb) {
        png_chunk1(o, "sRGB", srgb, sizeof srgb);
    } else {
        png_be32(gama, 100000);
        png_chunk1(o, "gAMA", gama, sizeof gama);
    }
}

/* Deflates the pieces wave by wave, as many at once as there are
 * threads, and writes each wave's IDAT chunks in order: the zlib header
 * before the first piece, the combined Adler-32 after the last. Returns
 * 0, or a zlib error. */
static int png_body(png_job *j, int wave, png_out *o)
{
    uLong adler = adler32(0L, Z_NULL, 0);
    unsigned char tail[4];
    int i;
    for (j->first = 0; j->first < j->pieces && !o->failed; j->first += wave) {
        int n = j->pieces - j->first < wave ? j->pieces - j->first : wave;
        pool_for(wave, (size_t)n, 1, png_wave, j);
        for (i = 0; i < n; i++) {
            const png_slot *s = &j->slots[i];
            const unsigned char *part[3];
            size_t len[3];
            int k = 0, last = j->first + i + 1 == j->pieces;
            if (s->failed) return s->failed;
            adler = adler32_combine(adler, s->adler, (z_off_t)s->raw);
            if (j->first + i == 0) {
                part[k] = png_zlib_header;
                len[k++] = sizeof png_zlib_header;
            }
            part[k] = s->out;
            len[k++] = s->len;
            if (last) {
                png_be32(tail, adler);
                part[k] = tail;
                len[k++] = sizeof tail;
            }
            png_chunk(o, "IDAT", part, len, k);
        }
    }
    return Z_OK;
}

/* Owns the slots and their streams for one write; all are released on
 * every path. */
int img_png_write(const img *im, const img_format *fmt, int threads, const img_sink *out,
                  char *msg, size_t size)
{
    png_job j;
    png_out o = {out, 0};
    int wave, i, rc = Z_MEM_ERROR;
    if (fmt->png_bits != 8 && fmt->png_bits != 16) {
        snprintf(msg, size, "PNG bit depth must be 8 or 16, not %d", fmt->png_bits);
        return -1;
    }
    memset(&j, 0, sizeof j);
    j.im = im;
    j.fmt = fmt;
    j.srgb8 = img_srgb8_for(fmt);
    j.rowbytes = (size_t)im->width * (fmt->alpha ? 4 : 3) * (size_t)(fmt->png_bits / 8);
    j.per_piece = PNG_PIECE_BYTES / (j.rowbytes + 1) > 0 ? (int)(PNG_PIECE_BYTES / (j.rowbytes + 1)) : 1;
    j.pieces = (im->height + j.per_piece - 1) / j.per_piece;
    wave = threads < 1 ? 1 : threads < j.pieces ? threads : j.pieces;
    if ((j.slots = mem_calloc((size_t)wave, sizeof *j.slots))) {
        for (i = 0; i < wave && (j.slots[i].rows = mem_malloc(3 * j.rowbytes + 1)); i++) continue;
        if (i == wave) {
            png_head(&o, im, fmt);
            rc = png_body(&j, wave, &o);
            png_chunk(&o, "IEND", NULL, NULL, 0);
        }
        for (i = 0; i < wave; i++) {
            if (j.slots[i].z_ready) deflateEnd(&j.slots[i].z);
            mem_free(j.slots[i].rows);
            mem_free(j.slots[i].out);
        }
        mem_free(j.slots);
    }
    if (rc != Z_OK) {
        snprintf(msg, size, "%s", rc == Z_MEM_ERROR ? "out of memory" : "zlib failed");
        return -1;
    }
    if (o.failed && strerror_r(o.failed, msg, size) != 0) snprintf(msg, size, "write failed");
    return o.failed ? -1 : 0;
}
