/* embed: renders the first frame of a scene file into a buffer of its
 * own and prints one pixel of it, as a program that wants images in
 * memory would.
 *
 *     cc embed.c $(pkg-config --cflags --libs scanlit) -o embed
 *     ./embed embed.json 32 24
 *     pixel 32,24: 204 28 28 255
 */
#include <scanlit.h>
#include <stdio.h>
#include <stdlib.h>

/* Prints e on standard error: "FILE:LINE:COLUMN: error: MESSAGE". */
static void print_error(const sl_error *e)
{
    char line[4096];
    sl_error_format(e, line, sizeof line);
    fprintf(stderr, "%s\n", line);
}

int main(int argc, char **argv)
{
    sl_diag diag;
    sl_scene *scene;
    sl_job_info job;
    sl_render_options opt = {0};
    sl_error err;
    unsigned char *pixels, *p;
    size_t i;
    int x, y, status = 1;
    if (argc != 4) {
        fprintf(stderr, "usage: embed SCENE X Y\n");
        return 2;
    }
    x = atoi(argv[2]);
    y = atoi(argv[3]);
    sl_diag_init(&diag);
    scene = sl_scene_load(argv[1], NULL, &diag);
    for (i = 0; i < diag.count; i++) print_error(&diag.items[i]);
    sl_diag_free(&diag);
    if (!scene) return 1;
    sl_scene_job(scene, 0, &job);
    if (x < 0 || y < 0 || x >= job.width || y >= job.height) {
        fprintf(stderr, "embed: %d,%d is outside the %dx%d frame\n", x, y, job.width,
                job.height);
        sl_scene_free(scene);
        return 2;
    }
    /* Rows of 4 bytes a pixel, packed: the stride is the row's size. */
    pixels = malloc((size_t)job.width * (size_t)job.height * 4);
    opt.threads = 2;
    if (!pixels) {
        fprintf(stderr, "embed: out of memory\n");
    } else if (sl_render_into(scene, 0, job.first, &opt, SL_PIXELS_RGBA8, pixels, job.width,
                              job.height, (size_t)job.width * 4, NULL, &err) != 0) {
        print_error(&err);
    } else {
        p = pixels + ((size_t)y * (size_t)job.width + (size_t)x) * 4;
        printf("pixel %d,%d: %u %u %u %u\n", x, y, p[0], p[1], p[2], p[3]);
        status = 0;
    }
    free(pixels);
    sl_scene_free(scene);
    return status;
}
