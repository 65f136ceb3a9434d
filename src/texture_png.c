/* The PNG texture decoder: libpng reading the file from memory. libpng
 * reports errors by longjmp; the jump is confined to png_decode, and all
 * that decoding allocates hangs off the png_job of tex_png_decode, which
 * frees it on every path, so nothing can leak across the jump. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "lim.h"
#include "error.h"
#include "mem_png.h"
#include "texture_io.h"

/* One decode: the file, where libpng has read to, the first error, and
 * what has been allocated so far. */
typedef struct png_job {
    const unsigned char *data;
    size_t len, pos;
    int srgb;
    char msg[256];
    png_bytepp rows;   /* into level 0's codes, top-down */
    tex *t;
} png_job;

/* libpng's error callback: keeps the reason and jumps back to png_decode
 * (returning would make libpng abort). */
static void png_fail(png_structp png, png_const_charp what)
{
    png_job *j = png_get_error_ptr(png);
    snprintf(j->msg, sizeof j->msg, "%s", what);
    png_longjmp(png, 1);
}

/* Warnings are not errors, and the library never prints. */
static void png_quiet(png_structp png, png_const_charp what)
{
    (void)png;
    (void)what;
}

/* libpng's read callback. A file that ends early is an error at once:
 * libpng would otherwise decode whatever the buffer held. */
static void png_take(png_structp png, png_bytep out, size_t n)
{
    png_job *j = png_get_io_ptr(png);
    if (n > j->len - j->pos) png_error(png, "the file ends before the image does");
    memcpy(out, j->data + j->pos, n);
    j->pos += n;
}

static unsigned long be32(const unsigned char *p)
{
    return (unsigned long)p[0] << 24 | (unsigned long)p[1] << 16 |
           (unsigned long)p[2] << 8 | p[3];
}

/* The samples of each pixel of an IHDR colour type (0 for an unknown one,
 * which libpng refuses). */
static unsigned png_channels(unsigned colour_type)
{
    switch (colour_type) {
    case 0: case 3: return 1;
    case 4: return 2;
    case 2: return 3;
    case 6: return 4;
    default: return 0;
    }
}

/* The size the header declares, checked before libpng allocates anything,
 * so the message is ours and says what the size is: within the limits,
 * and no more image data than the file can hold (the data is deflated,
 * which makes at most LIM_DEFLATE_RATIO bytes of each). A file whose
 * first chunk is not IHDR is left to libpng, which refuses it. */
static int png_check_header(const char *path, const png_job *j, sl_error *err)
{
    unsigned long w, h;
    unsigned long long bits;
    if (j->len < 26 || memcmp(j->data + 12, "IHDR", 4) != 0) return 0;
    w = be32(j->data + 16);
    h = be32(j->data + 20);
    if (tex_check_size(path, (long long)w, (long long)h, err) != 0) return -1;
    bits = (unsigned long long)w * h * j->data[24] * png_channels(j->data[25]);
    if (bits / 8 > (unsigned long long)LIM_DEFLATE_RATIO * j->len)
        return err_set(err, path, 0, 0, "",
                       "texture is %lu x %lu texels, %llu bytes of image data, more than a "
                       "PNG file of %zu bytes can hold", w, h, bits / 8, j->len);
    return 0;
}

/* Refuses a chunk that says it holds more than the rest of the file
 * before libpng, which reads an ancillary chunk whole into memory, asks
 * for that much. IDAT, which libpng streams, is left to it (a file cut
 * in its image data says so). 0, or -1 with err filled. */
static int png_check_chunks(const char *path, const png_job *j, sl_error *err)
{
    size_t pos = 8;
    while (pos + 8 <= j->len && memcmp(j->data + pos + 4, "IEND", 4) != 0) {
        unsigned long n = be32(j->data + pos);
        size_t left = j->len - pos - 8;
        if (n > left && memcmp(j->data + pos + 4, "IDAT", 4) != 0)
            return err_set(err, path, 0, 0, "",
                           "a PNG chunk at byte %zu says it holds %lu bytes, more than the "
                           "%zu left in the file", pos, n, left);
        if (n > left) break;
        pos += 12 + (size_t)n;
    }
    return 0;
}

/* IEC 61966-2-1, in double: exact to well below a float's precision. */
static double srgb_decode(double e)
{
    return e <= 0.04045 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
}

/* The linear value of each of the 2^bits sample values into value: the
 * table that level 0's codes stand for. */
static void sample_values(int bits, int srgb, float *value)
{
    size_t n = (size_t)1 << bits, v;
    for (v = 0; v < n; v++) {
        double e = (double)v / (double)(n - 1);
        value[v] = (float)(srgb ? srgb_decode(e) : e);
    }
}

/* Whether this machine stores the low byte of a 16-bit value first. */
static int little_endian(void)
{
    const uint16_t one = 1;
    return *(const unsigned char *)&one == 1;
}

/* Everything libpng does, under png_decode's setjmp: palette and grey
 * below 8 bits expanded, tRNS to alpha, grey to RGB, alpha stripped, 16
 * bits kept in this machine's byte order, the passes of an interlaced
 * image combined. What is left is three 8- or 16-bit samples a pixel,
 * level 0's codes as they are: libpng decodes into them. */
static void png_read_all(png_structp png, png_infop info, png_job *j)
{
    png_uint_32 width, height, y;
    int bits;
    tex_level *l;
    png_read_info(png, info);
    png_set_expand(png);
    png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    if (little_endian()) png_set_swap(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    width = png_get_image_width(png, info);
    height = png_get_image_height(png, info);
    bits = png_get_bit_depth(png, info);
    if ((bits != 8 && bits != 16) || png_get_channels(png, info) != 3 ||
        png_get_rowbytes(png, info) != 3 * (size_t)width * (size_t)(bits / 8))
        png_error(png, "no RGB of 8 or 16 bits after the transforms");
    j->rows = mem_malloc(height * sizeof *j->rows);
    j->t = tex_alloc((int)width, (int)height, bits);
    if (!j->rows || !j->t) png_error(png, "out of memory");
    l = &j->t->level[0];
    sample_values(bits, j->srgb, l->value);
    for (y = 0; y < height; y++)
        j->rows[y] = bits == 8 ? l->code8 + 3 * (size_t)y * width
                               : (png_bytep)(l->code16 + 3 * (size_t)y * width);
    png_read_image(png, j->rows);
}

/* The setjmp boundary. It has no locals that change after setjmp, so
 * nothing here can be clobbered by the jump. */
static int png_decode(png_structp png, png_infop info, png_job *j)
{
    if (setjmp(png_jmpbuf(png))) return -1;
    png_read_all(png, info, j);
    return 0;
}

/* Owns the libpng structures and the job's buffers; the texture goes to
 * the caller on success and is freed otherwise. libpng's own limits are
 * set to ours too, in case the header check did not see the IHDR. */
int tex_png_decode(const char *path, const file_buf *f, int srgb, tex **out,
                   sl_error *err)
{
    png_job j;
    png_structp png;
    png_infop info = NULL;
    int rc = -1;
    *out = NULL;
    memset(&j, 0, sizeof j);
    j.data = (const unsigned char *)f->data;
    j.len = f->len;
    j.srgb = srgb;
    if (png_check_header(path, &j, err) != 0 || png_check_chunks(path, &j, err) != 0) return -1;
    png = png_create_read_struct_2(PNG_LIBPNG_VER_STRING, &j, png_fail, png_quiet,
                                   NULL, mem_png_malloc, mem_png_free);
    if (png) info = png_create_info_struct(png);
    if (!png || !info) {
        snprintf(j.msg, sizeof j.msg, "out of memory");
    } else {
        png_set_read_fn(png, &j, png_take);
        png_set_user_limits(png, LIM_TEXTURE_MAX, LIM_TEXTURE_MAX);
        rc = png_decode(png, info, &j);
    }
    png_destroy_read_struct(&png, &info, NULL);
    mem_free(j.rows);
    if (rc == 0) {
        *out = j.t;
        return 0;
    }
    tex_free(j.t);
    return err_set(err, path, 0, 0, "", "cannot decode PNG: %s", j.msg);
}
