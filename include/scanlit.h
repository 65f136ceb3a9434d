/*
 * scanlit — a scanline renderer for JSON scene files.
 *
 * The public C API. The command-line tool uses nothing else.
 *
 * Ownership: every object returned by a *_load / *_render function is owned
 * by the caller and released with the matching *_free. Errors are values:
 * functions report through an sl_error or an sl_diag passed by the caller,
 * never through globals, and never exit the process.
 *
 * Threads: the library keeps no state of its own between calls. Different
 * scenes may be loaded, rendered and written from different threads at
 * once, and one loaded scene may be rendered from many threads at once (it
 * is never modified after loading); an sl_diag or an sl_image is used by
 * one thread at a time.
 *
 * Structs the caller fills (sl_load_options, sl_render_options,
 * sl_run_options, sl_task, sl_cancel): initialise them whole, to zero
 * (`sl_render_options o = {0};`) or with designated initialisers, and then
 * set what you need. Fields are only ever added at the end, and a zero
 * field always means what the library did before that field existed, so
 * such code compiles and behaves the same against later headers. The
 * sizes of these structs are part of the binary interface: a release that
 * changes one changes the shared library's soname.
 *
 * Only sl_ and SL_ names are defined here and exported by the library.
 */
#ifndef SCANLIT_H
#define SCANLIT_H

#include <signal.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Marks what the shared library exports; everything else in it is
 * hidden. */
#if defined(__GNUC__) && __GNUC__ >= 4
#define SL_API __attribute__((visibility("default")))
#else
#define SL_API
#endif

#define SL_VERSION "0.1.0"

/* Limits of the scene format and of a run. */
#define SL_MAX_IMAGE_SIZE 16384 /* render.width and render.height */
#define SL_MAX_SAMPLES 8        /* render.samples */
#define SL_MAX_THREADS 256      /* threads of a run or a frame */

/* A note belongs to the error or warning before it: where what it is
 * about was named, for instance. */
enum sl_severity { SL_ERROR = 0, SL_WARNING = 1, SL_NOTE = 2 };

/* One diagnostic. line and column are 1-based, 0 when unknown; path is the
 * JSON path of the offending value ("materials.red.shininess"), "" when
 * none applies. */
typedef struct sl_error {
    int severity;
    char file[1024];
    int line;
    int column;
    char path[256];
    char message[768];
} sl_error;

/* A growing list of diagnostics, so that validation can report every error
 * it finds rather than only the first. */
typedef struct sl_diag {
    sl_error *items;
    size_t count;
    size_t cap;
} sl_diag;

SL_API void sl_diag_init(sl_diag *d);
SL_API void sl_diag_free(sl_diag *d);
/* Number of entries of severity SL_ERROR. */
SL_API size_t sl_diag_errors(const sl_diag *d);

/* Writes "FILE:LINE:COLUMN: error: MESSAGE" (parts that are unknown are
 * left out) into buf; returns what snprintf returns. */
SL_API int sl_error_format(const sl_error *e, char *buf, size_t size);

/* How to load a scene. Zero-initialised means "as the file says". */
typedef struct sl_load_options {
    const char *const *sets; /* "PATH=VALUE" overrides, applied in order */
    size_t nsets;
    const char *shading;     /* non-NULL: the shading of every object */
    /* What each of sets was given as ("--samples 9"), in place of a file
     * name in the messages about its value; NULL (or a NULL entry) for
     * "--set PATH=VALUE". */
    const char *const *set_names;
    /* Memory. Non-zero: the most the load may hold at once, in bytes,
     * memory_held (what the caller counts as taken already, other
     * scenes say) included; past it the load fails, a big allocation
     * with an error that names what needed the memory. */
    size_t max_memory;
    size_t memory_held;
    /* Threads a large mesh file is read on, and its normals worked out
     * on: 0 or 1 the calling thread alone, at most SL_MAX_THREADS. The
     * scene is the same on any number. */
    int threads;
} sl_load_options;

typedef struct sl_scene sl_scene;

/* Reads, overrides and validates the scene file at path and loads its
 * meshes. Scenes may be loaded on several threads at once. Returns NULL
 * when anything is wrong; every error found is added
 * to diag (warnings may be added on success too). One kind of error does
 * not stop the load: a mesh file that cannot be loaded fails only the
 * frames of the jobs that need it, so the scene is returned with that
 * error in diag, and sl_render fails for those jobs with it. */
SL_API sl_scene *sl_scene_load(const char *path, const sl_load_options *opt,
                               sl_diag *diag);
/* The same for a scene held in memory: len bytes of text (copied; the
 * caller keeps it). name stands for the file in messages and gives the
 * default output name (its base name + ".png"); relative paths in the
 * text resolve against base_dir (NULL or "": the current directory). The
 * text is not among sl_scene_dep's files; what it includes is. */
SL_API sl_scene *sl_scene_load_string(const char *name, const char *text, size_t len,
                                      const char *base_dir, const sl_load_options *opt,
                                      sl_diag *diag);
SL_API void sl_scene_free(sl_scene *s);

/* The bytes the scene holds: what its load allocated and kept. */
SL_API size_t sl_scene_memory(const sl_scene *s);

/* One job of a scene: where its frames go, which frames it has and how
 * large they are. */
typedef struct sl_job_info {
    const char *output; /* may hold a run of '#' for the frame number */
    int first;
    int last;
    int width, height;  /* render.width and render.height of every frame */
} sl_job_info;

SL_API size_t sl_scene_job_count(const sl_scene *s);
/* Fills info for job i; returns 0, or -1 when i is out of range. */
SL_API int sl_scene_job(const sl_scene *s, size_t i, sl_job_info *info);

/* The i-th file the scene was made from (the file itself, its includes,
 * the scenes of a job list, the mesh files), as make should know it; NULL
 * past the end. Owned by the scene. */
SL_API const char *sl_scene_dep(const sl_scene *s, size_t i);

/* Called by sl_scene_paths with each path in turn. */
typedef void (*sl_path_fn)(void *ctx, const char *path);

/* Reads the scene file at path alone (not what it includes; nothing is
 * validated or loaded) and calls fn with ctx and the path of every value
 * it holds, as sl_load_options.sets and -D name them: object keys joined
 * by '.', array elements that are objects by their "name" when they have
 * one, else their index ("objects.ball.rotate", "lights.0.color"); other
 * arrays are one value. Containers come before what they hold, in the
 * file's order. Returns 0, or -1 with err filled when the file cannot be
 * read or is not JSON. */
SL_API int sl_scene_paths(const char *path, sl_path_fn fn, void *ctx, sl_error *err);

/* The name of shading mode i (0 flat, 1 gouraud, 2 phong), as scene
 * files and --shading write it; NULL past the last. */
SL_API const char *sl_shading_name(int i);

/* The name of light type i (0 point, 1 directional, 2 spot), as scene
 * files write it; NULL past the last. */
SL_API const char *sl_light_name(int i);

/* Expands the '#' run of pattern with frame, zero-padded to its length,
 * into buf. Returns 0, or -1 when buf is too small. */
SL_API int sl_output_path(const char *pattern, int frame, char *buf, size_t size);

/* Figures about one rendered frame. outside, clipped and culled count
 * the polygons left out for each reason, so that a frame showing nothing
 * can say why. */
typedef struct sl_stats {
    long long faces_in;       /* faces submitted (polygons of any size) */
    long long polygons_drawn; /* after culling and clipping */
    long long spans;
    long long samples;        /* samples shaded (passed the depth test):
                               * pixels times render.samples squared */
    double ms;
    long long outside;        /* behind the camera or beside its view */
    long long clipped;        /* nearer than near or beyond far */
    long long culled;         /* facing the way render.cull removes */
    /* Where the frame's time went, in milliseconds of wall clock: on the
     * thread that set the frame up, except fill, summed over the threads
     * that filled its bands (so with threads it can exceed ms). */
    double ms_evaluate;       /* the frame evaluated from the scene model */
    double ms_vertices;       /* vertices transformed to world and clip space */
    double ms_faces;          /* faces culled, rejected, lit (Gouraud: at their
                               * vertices, on first use), clipped, projected */
    double ms_table;          /* the edge table built */
    double ms_fill;           /* bands cleared, filled and shaded, resolved */
    double ms_write;          /* the image encoded and written (sl_run) */
    long long parts;          /* the parts the frame's geometry was made in:
                               * 1, or more for a large frame made a part at
                               * a time (scanlit(1), --stats) */
} sl_stats;

typedef struct sl_image sl_image;

/* What a frame shows: the lit image, or a false-colour view of what the
 * scanline algorithm and the lighting equation see (scanlit(1), VIEWS):
 * world normals as n/2 + 1/2, depth (white nearest), uvs (fractional u
 * red, v green), the texture's level of detail, overdraw (writes per
 * pixel), and the spans' ends. Views are data: written without the sRGB
 * transfer. */
typedef enum sl_view {
    SL_VIEW_LIT, SL_VIEW_NORMAL, SL_VIEW_DEPTH, SL_VIEW_UV, SL_VIEW_LOD,
    SL_VIEW_OVERDRAW, SL_VIEW_EDGES, SL_VIEW_COUNT
} sl_view;

/* The name of view i as --view writes it ("lit", "normal", ...); NULL past
 * the last. */
SL_API const char *sl_view_name(int i);

/* The most lights a probe reports one by one. */
#define SL_PROBE_LIGHTS 16

/* One light's part of a probed colour (scanlit(1), PROBE): its ambient,
 * diffuse and specular terms, each already times att * spot (and the
 * ambient and diffuse terms times the texture colour), so that the three
 * add up to all that the light gives there. */
typedef struct sl_probe_light {
    int type;             /* 0 point, 1 directional, 2 spot (sl_light_name) */
    float ambient[3];     /* att spot T k_a I_pa */
    float diffuse[3];     /* att spot T k_d I_pd max(N.L, 0) */
    float specular[3];    /* att spot k_s I_ps s */
    float att;            /* 1 / (c + l d + q d^2); 1 for directional */
    float spot;           /* the spot factor; 1 for point and directional */
} sl_probe_light;

/* What one pixel of a rendered frame is made of: the caller sets x and y,
 * the render fills the rest. With render.samples n > 1 the pixel is the
 * mean of n x n samples; the probe explains sample (x n + n/2, y n + n/2),
 * the one nearest the centre, and gives the pixel's value beside it. What
 * is explained is the last write to that sample that passed the depth
 * test: what the image holds. */
typedef struct sl_probe {
    /* asked */
    int x, y;             /* the pixel, from the top-left, as viewers count */
    /* found */
    int width, height;    /* the image */
    int samples;          /* n */
    int sample_x, sample_y; /* the sample explained, in the n-times grid */
    int hit;              /* 1 when a polygon was drawn at the sample; 0
                           * the background: of what follows, only pixel
                           * and the stored values are filled */
    int object;           /* index in the scene's objects */
    const char *object_name; /* its name, owned by the scene; NULL: none */
    long face;            /* index of the polygon's face in the mesh */
    int shading;          /* 0 flat, 1 gouraud, 2 phong (sl_shading_name) */
    int back;             /* 1: a two-sided back face, lit with -N */
    float normal[3];      /* unit, world, the one lit with: flat the face
                           * normal; gouraud and phong the interpolated
                           * normal renormalised */
    float position[3];    /* world: flat the face's centroid; phong the
                           * interpolated position; gouraud the point of
                           * the polygon the sample sees, from its depth */
    int textured;
    float uv[2];          /* textured: the uv at the sample */
    float lod;            /* textured: the level of detail */
    float texel[3];       /* textured: T, the texture colour (linear) */
    /* The lighting equation at normal and position: */
    float emission[3];    /* k_e, unlit */
    float ambient[3];     /* T k_a times the scene's ambient */
    int nlights;          /* the frame's lights, all of them */
    sl_probe_light lights[SL_PROBE_LIGHTS]; /* the first nlights of them,
                           * SL_PROBE_LIGHTS at most */
    float sum[3];         /* emission + ambient + every light's terms,
                           * listed or not */
    /* What was written, linear: sample the colour the shader wrote into
     * the sample (flat, phong: sum, to float rounding; gouraud: the
     * colour interpolated from the vertices', which the equation at the
     * pixel only approximates); pixel the image's RGBA there (the mean of
     * the n x n samples; with a view, the view's colour). */
    float sample[3];
    float pixel[4];
    /* pixel's R, G and B as the files store them. PNG: levels of
     * png_bits bits (8 or 16) through the sRGB transfer when png_srgb,
     * else linear (the job's render.png_bits and render.encoding; views
     * are linear). OpenEXR: the value of the half nearest, or the float
     * itself when exr_float (render.exr_pixel). */
    unsigned png[3];
    int png_bits, png_srgb;
    float exr[3];
    int exr_float;
    int output_exr;       /* sl_run: 1 when the task's output is OpenEXR */
} sl_probe;

/* A request to stop rendering, shared by the caller and the renders it
 * is given to. Zero-initialised (`sl_cancel c = {0};`) it asks nothing;
 * after sl_cancel_request the renders that watch it stop soon. Set from
 * any thread, or from a signal handler: sl_cancel_request is
 * async-signal-safe (one lock-free atomic store). Read only through
 * sl_cancel_reason. */
typedef struct sl_cancel {
    volatile sig_atomic_t reason;
} sl_cancel;

/* Asks the renders watching c to stop, for reason (non-zero, a signal
 * number for instance; 0 is taken as 1). Async-signal-safe. */
SL_API void sl_cancel_request(sl_cancel *c, int reason);
/* The reason given to sl_cancel_request, or 0 when none was asked (or
 * since sl_cancel_clear). */
SL_API int sl_cancel_reason(const sl_cancel *c);
/* Withdraws the request, so that c can be given to new renders. */
SL_API void sl_cancel_clear(sl_cancel *c);

/* How to render one frame. Zero-initialised: one thread, no cancelling,
 * the lit image, no probe. */
typedef struct sl_render_options {
    int threads;                           /* bands rendered at once */
    const sl_cancel *cancel;               /* non-NULL: stop soon once requested */
    sl_view view;
    /* Non-NULL: explain pixel (probe->x, probe->y) by filling *probe. The
     * pixels rendered are the same either way. */
    sl_probe *probe;
    /* Non-NULL: called after each band is filled with the bands done so
     * far and their number, one call at a time, from the thread that
     * filled it: progress within a long frame. */
    void (*band_done)(void *ctx, int done, int total);
    void *band_ctx;
    /* Memory. Non-zero: the most the frame may hold at once, in bytes,
     * the scene's own (sl_scene_memory) included (see
     * sl_load_options.max_memory). */
    size_t max_memory;
} sl_render_options;

/* Renders frame of job. opt and stats may be NULL. Returns NULL and fills
 * err on failure (out of memory, cancelled, a probe pixel outside the
 * image: nothing is rendered then); the scene is never modified,
 * so several frames may be rendered at once from one scene. The pixels do
 * not depend on the number of threads. */
SL_API sl_image *sl_render(const sl_scene *s, size_t job, int frame,
                           const sl_render_options *opt, sl_stats *stats,
                           sl_error *err);

/* The layouts sl_render_into writes. SL_PIXELS_RGBA8: 4 bytes a pixel,
 * R, G, B, A, the levels an 8-bit RGBA PNG of the frame holds (sRGB for
 * the lit image unless render.encoding is "linear"; views are linear;
 * alpha linear). SL_PIXELS_RGBA_FLOAT: 4 floats a pixel, the linear
 * values sl_image_pixels gives. Colours are premultiplied by coverage, as
 * in the files. */
enum sl_pixel_format { SL_PIXELS_RGBA8 = 0, SL_PIXELS_RGBA_FLOAT = 1 };

/* Renders frame of job, as sl_render does, into the caller's pixels:
 * width x height pixels of format (enum sl_pixel_format), row 0 at the
 * top, row y at pixels + y * stride bytes (stride at least width times
 * the pixel's size; float rows must stay float-aligned). width and height
 * must be the frame's (sl_job_info). Returns 0, or -1 with err filled
 * (as sl_render, or a buffer that does not fit the frame); on failure the
 * pixels may be unchanged or partly written. */
SL_API int sl_render_into(const sl_scene *s, size_t job, int frame,
                          const sl_render_options *opt, int format, void *pixels,
                          int width, int height, size_t stride, sl_stats *stats,
                          sl_error *err);

/* Writes the image to path: PNG or OpenEXR by the extension, with the
 * encoding the job's render settings asked for. The file is written to a
 * temporary name in the same directory (".NAME.tmp-HOST-PID-XXXXXX"),
 * flushed to disk, renamed into place, and the directory flushed; missing
 * directories are created. Returns 0, or -1 with err filled. */
SL_API int sl_image_write(const sl_image *img, const char *path, sl_error *err);

/* The formats sl_image_encode writes. */
enum sl_format { SL_FORMAT_PNG = 0, SL_FORMAT_EXR = 1 };

/* Where sl_image_encode sends an image: write takes the n bytes at data,
 * all of them, after those sent before, and returns 0, or -1 with errno
 * set (its reason goes into the error). */
typedef int (*sl_write_fn)(void *ctx, const void *data, size_t n);

/* Encodes the image as format (SL_FORMAT_PNG or SL_FORMAT_EXR) with the
 * encoding the job's render settings asked for, as sl_image_write would,
 * and sends it to write with ctx: the same bytes the file would hold.
 * PNG goes out as it is made; OpenEXR is made whole in memory first (its
 * chunk offset table goes before the chunks but is known last). Returns
 * 0, or -1 with err filled. */
SL_API int sl_image_encode(const sl_image *img, int format, sl_write_fn write,
                           void *ctx, sl_error *err);

/* Checks, before any rendering, that sl_image_write could write an image
 * to path: its extension names a format, it is not a directory, and its
 * directory exists or can be made and takes new files (a temporary file
 * is made in the deepest directory that exists, and removed). Nothing it
 * makes stays. Returns 0, or -1 with err filled, naming the directory at
 * fault. */
SL_API int sl_output_check(const char *path, sl_error *err);

SL_API int sl_image_width(const sl_image *img);
SL_API int sl_image_height(const sl_image *img);
/* Linear RGBA floats, row 0 at the top, width*height*4 of them. */
SL_API const float *sl_image_pixels(const sl_image *img);
SL_API void sl_image_free(sl_image *img);

/* One frame of a batch: what to render and where it goes (output is
 * owned by the caller). */
typedef struct sl_task {
    const sl_scene *scene;
    size_t job;
    int frame;
    const char *output;
} sl_task;

/* What became of one task. */
typedef struct sl_task_result {
    size_t index;       /* into the task array */
    int failed;         /* 0, or 1 with error filled */
    int skipped;        /* 1 when resume found the output already there */
    sl_error error;
    sl_stats stats;
    /* With sl_run_options.probe, the probe of this task's frame (NULL when
     * it failed or was skipped); valid until the done callback returns. */
    const sl_probe *probe;
} sl_task_result;

typedef struct sl_run_options {
    int threads;        /* 0: the number of online CPUs */
    int resume;         /* skip tasks whose output file exists */
    const sl_cancel *cancel; /* non-NULL: stop soon once requested */
    sl_view view;       /* what every frame shows */
    /* Called once for each finished task, never two at a time, on one of
     * the run's threads, after the task's file is in place. */
    void (*done)(void *ctx, const sl_task_result *r);
    void *ctx;
    /* Non-zero: probe pixel (probe_x, probe_y) of every frame, reported
     * to done in sl_task_result.probe; a frame the pixel is outside of
     * fails with an error that names the image's size. */
    int probe, probe_x, probe_y;
    /* Non-NULL: called as the bands of task index are filled (see
     * sl_render_options.band_done), never two at a time and never while
     * done runs. */
    void (*frame_progress)(void *ctx, size_t index, int done, int total);
    /* Memory. Non-zero: the most the run may hold at once, in bytes,
     * the memory of the tasks' scenes included; a task that needs more
     * fails (see sl_load_options.max_memory). */
    size_t max_memory;
} sl_run_options;

/* Renders and writes every task, frames in parallel and each frame in
 * bands, so that the cores stay busy whether there is one frame or many;
 * opt may be NULL (every CPU, no resume, no cancelling, no callback).
 * A task that fails does not stop the others. Returns the number of tasks
 * that failed, or -1 when the run was cancelled (tasks not started then
 * are not reported). The bytes written do not depend on threads. First
 * it removes from the tasks' output directories the temporary files of
 * runs on this machine whose process is gone (see sl_image_write). */
SL_API long sl_run(const sl_task *tasks, size_t n, const sl_run_options *opt);

#ifdef __cplusplus
}
#endif

#endif
