/* Writes the example scenes' textures (make textures): a checkerboard for
 * the aliasing picture and a latitude-longitude grid for the sphere, as
 * 8-bit sRGB PNG files in the folder given.
 *
 *   make_textures DIR
 *
 * They are made, not drawn, so that anyone can make them again: the PNGs
 * in git are this program's output. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>

/* Writes the w x h RGB image px (rows top-down) to path; 0 or -1. */
static int write_png(const char *path, int w, int h, const unsigned char *px)
{
    FILE *f = fopen(path, "wb");
    png_structp png = f ? png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL) : NULL;
    png_infop info = png ? png_create_info_struct(png) : NULL;
    volatile int ok = 0;
    int y;
    if (info && !setjmp(png_jmpbuf(png))) {
        png_init_io(png, f);
        png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_set_compression_level(png, 9);
        png_write_info(png, info);
        for (y = 0; y < h; y++) png_write_row(png, px + (size_t)y * (size_t)w * 3);
        png_write_end(png, NULL);
        ok = 1;
    }
    png_destroy_write_struct(&png, &info);
    if (f && fclose(f) != 0) ok = 0;
    if (!ok) fprintf(stderr, "make_textures: cannot write %s\n", path);
    return ok ? 0 : -1;
}

static void put(unsigned char *px, int w, int x, int y, int r, int g, int b)
{
    unsigned char *p = px + ((size_t)y * (size_t)w + (size_t)x) * 3;
    p[0] = (unsigned char)r;
    p[1] = (unsigned char)g;
    p[2] = (unsigned char)b;
}

/* 256 x 256 texels, 8 x 8 squares of black and white: fine enough that a
 * plane receding to the horizon aliases without filtering. */
static int checker(const char *dir)
{
    enum { N = 256, SQ = 32 };
    static unsigned char px[N * N * 3];
    char path[1024];
    int x, y;
    for (y = 0; y < N; y++)
        for (x = 0; x < N; x++) {
            int v = ((x / SQ) + (y / SQ)) % 2 ? 235 : 20;
            put(px, N, x, y, v, v, v);
        }
    snprintf(path, sizeof path, "%s/checker.png", dir);
    return write_png(path, N, N, px);
}

/* 512 x 256 texels: a warm-to-cool band per latitude, lines every 30
 * degrees of longitude and 30 of latitude, the prime meridian red, so
 * that a sphere shows where u and v run and where the seam is. */
static int latlong(const char *dir)
{
    enum { W = 512, H = 256 };
    static unsigned char px[W * H * 3];
    char path[1024];
    int x, y;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            int band = y * 6 / H;
            int r = 60 + 30 * (5 - band), g = 90 + 20 * band, b = 80 + 28 * band;
            if (x % (W / 12) < 3 || y % (H / 6) < 3) r = g = b = 245;
            if (x < 4 || x >= W - 4) r = 230, g = 30, b = 30;
            put(px, W, x, y, r, g, b);
        }
    snprintf(path, sizeof path, "%s/latlong.png", dir);
    return write_png(path, W, H, px);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: make_textures DIR\n");
        return 2;
    }
    return checker(argv[1]) || latlong(argv[1]) ? 1 : 0;
}
