#include <errno.h>
#include <png.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include "testpng.h"
#include "testsuite.h"

int tp_read(const char *path, tp_image *im)
{
    FILE *f;
    png_structp rd;
    png_infop info;
    png_bytepp volatile rows = NULL; /* volatile: survives libpng's longjmp */
    volatile int ok = -1;
    int y, x;
    size_t rowbytes;
    memset(im, 0, sizeof *im);
    if (!(f = fopen(path, "rb"))) return -1;
    rd = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = rd ? png_create_info_struct(rd) : NULL;
    if (!info || setjmp(png_jmpbuf(rd))) goto done;
    png_init_io(rd, f);
    png_read_info(rd, info);
    im->width = (int)png_get_image_width(rd, info);
    im->height = (int)png_get_image_height(rd, info);
    im->channels = png_get_channels(rd, info);
    im->bits = png_get_bit_depth(rd, info);
    im->has_srgb_chunk = png_get_valid(rd, info, PNG_INFO_sRGB) != 0;
    rowbytes = png_get_rowbytes(rd, info);
    rows = calloc((size_t)im->height, sizeof *rows);
    im->data = malloc((size_t)im->width * im->height * im->channels * sizeof *im->data);
    if (!rows || !im->data) goto done;
    for (y = 0; y < im->height; y++)
        if (!(rows[y] = malloc(rowbytes))) goto done;
    png_read_image(rd, rows);
    for (y = 0; y < im->height; y++)
        for (x = 0; x < im->width * im->channels; x++)
            im->data[(size_t)y * im->width * im->channels + x] =
                im->bits == 16 ? (uint16_t)(rows[y][2 * x] << 8 | rows[y][2 * x + 1])
                               : rows[y][x];
    ok = 0;
done:
    if (rows)
        for (y = 0; y < im->height; y++) free(rows[y]);
    free(rows);
    png_destroy_read_struct(&rd, &info, NULL);
    fclose(f);
    if (ok != 0) tp_free(im);
    return ok;
}

void tp_free(tp_image *im)
{
    free(im->data);
    im->data = NULL;
}

int tp_write_rgb8(const char *path, int width, int height, const uint8_t *rgb)
{
    png_image p;
    memset(&p, 0, sizeof p);
    p.version = PNG_IMAGE_VERSION;
    p.width = (png_uint_32)width;
    p.height = (png_uint_32)height;
    p.format = PNG_FORMAT_RGB;
    return png_image_write_to_file(&p, path, 0, rgb, 0, NULL) ? 0 : -1;
}

/* Header and palette, then rows when there are any. Runs under
 * png_write_to's setjmp. */
static void emit_png(png_structp wr, png_infop info, const tp_png *p,
                     png_bytepp rows)
{
    png_set_IHDR(wr, info, (png_uint_32)p->width, (png_uint_32)p->height,
                 p->bits, p->color_type, p->interlace,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (p->palette)
        png_set_PLTE(wr, info, (png_const_colorp)p->palette, p->npalette);
    png_write_info(wr, info);
    if (!rows) return;
    png_write_image(wr, rows);
    png_write_end(wr, info);
}

/* The setjmp boundary: no locals change after it. */
static int png_write_to(png_structp wr, png_infop info, const tp_png *p,
                        png_bytepp rows)
{
    if (setjmp(png_jmpbuf(wr))) return -1;
    emit_png(wr, info, p, rows);
    return 0;
}

/* Writes p, all of it when rows is given, else only up to the header. */
static int write_png(const char *path, const tp_png *p, png_bytepp rows)
{
    FILE *f = fopen(path, "wb");
    png_structp wr;
    png_infop info = NULL;
    int rc = -1;
    if (!f) return -1;
    wr = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    if (wr) info = png_create_info_struct(wr);
    if (info) {
        png_init_io(wr, f);
        rc = png_write_to(wr, info, p, rows);
    }
    png_destroy_write_struct(&wr, &info);
    return fclose(f) == 0 ? rc : -1;
}

int tp_write_png(const char *path, const tp_png *p)
{
    int channels = p->color_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4
                   : p->color_type == PNG_COLOR_TYPE_RGB     ? 3
                   : p->color_type == PNG_COLOR_TYPE_GA      ? 2
                                                              : 1;
    size_t rowbytes = ((size_t)p->width * channels * p->bits + 7) / 8;
    png_bytepp rows = malloc((size_t)p->height * sizeof *rows);
    int y, rc;
    if (!rows) return -1;
    for (y = 0; y < p->height; y++)
        rows[y] = (png_bytep)p->data + (size_t)y * rowbytes;
    rc = write_png(path, p, rows);
    free(rows);
    return rc;
}

int tp_write_png_header(const char *path, unsigned width, unsigned height)
{
    tp_png p;
    memset(&p, 0, sizeof p);
    p.width = (int)width;
    p.height = (int)height;
    p.color_type = PNG_COLOR_TYPE_RGB;
    p.bits = 8;
    return write_png(path, &p, NULL);
}

void tp_slurp(const char *path, char *buf, size_t size)
{
    FILE *f = fopen(path, "r");
    size_t n = f ? fread(buf, 1, size - 1, f) : 0;
    buf[n] = 0;
    if (f) fclose(f);
}

int tp_run(const char *cmd, char *err, size_t size)
{
    char full[8192], dir[512], path[600];
    int st;
    snprintf(path, sizeof path, "%s/stderr.txt", ts_dir("tmp", dir, sizeof dir));
    snprintf(full, sizeof full, "(%s) 2>%s", cmd, path);
    st = system(full);
    tp_slurp(path, err, size);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The output goes through a file in $BUILD/tests/tmp, as tp_run's does. */
int tp_sh(const char *dir, char *out, size_t size, const char *fmt, ...)
{
    char cmd[16384], script[8192], tmp[512], log[600];
    va_list ap;
    int st;
    va_start(ap, fmt);
    vsnprintf(script, sizeof script, fmt, ap);
    va_end(ap);
    snprintf(log, sizeof log, "%s/sh.txt", ts_dir("tmp", tmp, sizeof tmp));
    snprintf(cmd, sizeof cmd, "( cd '%s' || exit; set -e; %s ) >'%s' 2>&1", dir, script, log);
    st = system(cmd);
    tp_slurp(log, out, size);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int tp_count(const char *hay, const char *needle)
{
    int n = 0;
    for (; (hay = strstr(hay, needle)); hay++) n++;
    return n;
}

/* Creates every directory on the way to path, then the file. */
int tp_write(const char *path, const char *text)
{
    char buf[1024];
    char *p;
    FILE *f;
    snprintf(buf, sizeof buf, "%s", path);
    for (p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
        *p = '/';
    }
    if (!(f = fopen(path, "w"))) return -1;
    fputs(text, f);
    return fclose(f) == 0 ? 0 : -1;
}
