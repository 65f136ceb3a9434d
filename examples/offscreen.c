/* offscreen: what a program that drew offscreen pictures with OSMesa
 * can do instead. It builds a scene as text in memory (here a coloured
 * tetrahedron from its vertices and faces, as a program would from its
 * own mesh), renders it and encodes a PNG into memory; no file is read
 * or written by the library. The PNG is then written to the path given,
 * or only described when none is.
 *
 *     cc offscreen.c $(pkg-config --cflags --libs scanlit) -o offscreen
 *     ./offscreen tetra.png
 *     offscreen: 96x96 PNG, 1034 bytes in memory, written to tetra.png
 */
#include <scanlit.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A growing block of memory that sl_image_encode writes into. */
typedef struct membuf {
    unsigned char *data;
    size_t len, cap;
} membuf;

/* sl_write_fn: appends the n bytes at data to the membuf ctx. */
static int put_mem(void *ctx, const void *data, size_t n)
{
    membuf *m = ctx;
    if (m->len + n > m->cap) {
        size_t cap = m->cap ? m->cap : 4096;
        unsigned char *p;
        while (cap < m->len + n) cap *= 2;
        if (!(p = realloc(m->data, cap))) return -1; /* errno is ENOMEM */
        m->data = p;
        m->cap = cap;
    }
    memcpy(m->data + m->len, data, n);
    m->len += n;
    return 0;
}

/* The scene, with size pixels a side, into buf. */
static void make_scene(char *buf, size_t size, int px)
{
    snprintf(buf, size,
             "{\"render\": {\"width\": %d, \"height\": %d, \"samples\": 2,"
             "              \"shading\": \"flat\", \"background\": [1, 1, 1]},\n"
             " \"camera\": {\"position\": [1.5, 1.2, 2.5], \"target\": [0, 0, 0], \"fit\": true},\n"
             " \"materials\": {\"paint\": {\"diffuse\": [0.2, 0.5, 0.9]}},\n"
             " \"lights\": [{\"type\": \"directional\", \"direction\": [-1, -2, -1.5]}],\n"
             " \"objects\": [{\"material\": \"paint\", \"mesh\": {\n"
             "     \"positions\": [[1, 1, 1], [-1, -1, 1], [-1, 1, -1], [1, -1, -1]],\n"
             "     \"faces\": [[0, 1, 3], [0, 2, 1], [0, 3, 2], [1, 2, 3]]}}]}\n",
             px, px);
}

int main(int argc, char **argv)
{
    char text[2048];
    sl_diag diag;
    sl_scene *scene;
    sl_image *img = NULL;
    sl_error err;
    membuf png = {NULL, 0, 0};
    FILE *f;
    size_t i;
    int status = 1;
    make_scene(text, sizeof text, 96);
    sl_diag_init(&diag);
    /* The name stands for a file in messages; nothing is read from disk,
     * so there is no base directory to give. */
    scene = sl_scene_load_string("offscreen.json", text, strlen(text), NULL, NULL, &diag);
    for (i = 0; i < diag.count; i++) {
        sl_error_format(&diag.items[i], text, sizeof text);
        fprintf(stderr, "%s\n", text);
    }
    sl_diag_free(&diag);
    if (!scene) return 1;
    if (!(img = sl_render(scene, 0, 1, NULL, NULL, &err)) ||
        sl_image_encode(img, SL_FORMAT_PNG, put_mem, &png, &err) != 0) {
        fprintf(stderr, "offscreen: %s\n", err.message);
    } else if (argc > 1 && (!(f = fopen(argv[1], "wb")) ||
                            (fwrite(png.data, 1, png.len, f) != png.len) + fclose(f) != 0)) {
        fprintf(stderr, "offscreen: cannot write %s\n", argv[1]);
    } else {
        printf("offscreen: %dx%d PNG, %zu bytes in memory%s%s\n", sl_image_width(img),
               sl_image_height(img), png.len, argc > 1 ? ", written to " : "",
               argc > 1 ? argv[1] : "");
        status = 0;
    }
    free(png.data);
    sl_image_free(img);
    sl_scene_free(scene);
    return status;
}
