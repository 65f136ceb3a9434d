/* PNG reading and writing for the tests, straight through libpng, so that
 * tests check what a file really holds (tp_). */
#ifndef TESTPNG_H
#define TESTPNG_H

#include <stdint.h>

/* A decoded PNG: samples widened to 16 bits (8-bit values v become v), in
 * file order, channels per pixel as stored. */
typedef struct tp_image {
    int width, height, channels, bits;
    int has_srgb_chunk;
    uint16_t *data;
} tp_image;

/* Reads path; returns 0, or -1 when it is missing or not a PNG. */
int tp_read(const char *path, tp_image *im);
void tp_free(tp_image *im);

/* Writes an 8-bit RGB PNG of width*height*3 bytes; returns 0 or -1. */
int tp_write_rgb8(const char *path, int width, int height, const uint8_t *rgb);

/* A PNG as libpng writes it: rows top-down, packed as the file holds them
 * (samples under 8 bits several to a byte, 16-bit ones big-endian);
 * palette is npalette RGB triples for PNG_COLOR_TYPE_PALETTE, else NULL;
 * interlace is PNG_INTERLACE_NONE or PNG_INTERLACE_ADAM7. */
typedef struct tp_png {
    int width, height, color_type, bits, interlace;
    const uint8_t *data;
    const uint8_t *palette;
    int npalette;
} tp_png;

/* Writes p to path through libpng's low-level API; returns 0 or -1. */
int tp_write_png(const char *path, const tp_png *p);

/* Writes the signature and the IHDR of an 8-bit RGB PNG of width x height
 * and nothing after: a file cut short after its header. Returns 0 or -1. */
int tp_write_png_header(const char *path, unsigned width, unsigned height);

/* The contents of a small file into buf, NUL-terminated and truncated to
 * size; "" when it cannot be read. */
void tp_slurp(const char *path, char *buf, size_t size);

/* Writes text to the file at path, creating its directories. Returns 0,
 * or -1. */
int tp_write(const char *path, const char *text);

/* Runs a shell command, returns its exit status (-1 when it did not exit),
 * with its standard error in err (NUL-terminated, truncated to size). */
int tp_run(const char *cmd, char *err, size_t size);

/* Runs the shell script that fmt and its values make, in the folder dir,
 * under `set -e`; its standard output and error, together, go to out
 * (NUL-terminated, truncated to size). Returns its exit status (-1 when
 * it did not exit). */
int tp_sh(const char *dir, char *out, size_t size, const char *fmt, ...);

/* The number of times needle occurs in hay (overlapping ones too). */
int tp_count(const char *hay, const char *needle);

#endif
