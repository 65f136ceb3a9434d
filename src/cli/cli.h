/* The command-line tool: its options (main.c) and the run over every
 * frame of every file (run.c). It uses only the public API. */
#ifndef SL_CLI_H
#define SL_CLI_H

#include <time.h>
#include "scanlit.h"

enum { EXIT_FRAME_FAILED = 1, EXIT_USAGE = 2 };

/* The options as given. */
typedef struct cli {
    const char *output;
    const char *shading;
    char **sets;        /* owned "PATH=VALUE" strings, in command-line order */
    char **set_names;   /* owned: the option that gave each, as written */
    size_t nsets;
    int threads;        /* 0: online CPUs */
    size_t max_memory;  /* --max-memory, or half the physical memory; 0: none */
    int has_max_memory;
    int has_frames, first, last; /* --frames */
    int shard_k, shard_n;
    int check, list, deps, stats, quiet, resume;
    sl_view view;       /* --view */
    int probe, probe_x, probe_y; /* --probe */
    int format, has_format; /* --format: an sl_format, for -o - */
    int progress;       /* 1 on, 0 off, -1 when standard error is a terminal */
    const char *values; /* --values WHAT */
    char **files;
    int nfiles;
} cli;

/* Whether path names a mesh file (.obj or .ply), which is rendered with
 * the scene that cli.md implies for it. */
int cli_is_mesh_file(const char *path);

/* What FILE file is called in messages and default outputs: "stdin" for
 * "-", the scene read from standard input. */
const char *cli_scene_name(const char *file);

/* Whether -o - sends the image to standard output. */
int cli_to_stdout(const cli *c);

/* The threads -j asks for, or when it is not given the online CPUs (at
 * most SL_MAX_THREADS). */
int cli_threads(const cli *c);

/* A mesh file's implied scene is text the user never saw: an error that
 * loading or rendering file placed in it loses its line and column.
 * Returns 1 when e was so placed. */
int cli_unplace(sl_error *e, const char *file);

#if defined(__GNUC__)
#define CLI_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define CLI_PRINTF(a, b)
#endif

/* Writes "WHERE: KIND: MESSAGE" and a newline on standard error (no
 * "WHERE: " when where is ""), kind being "error", "warning" or "note",
 * coloured as gcc colours them (the location bold, the kind bold red,
 * magenta or cyan) when standard error is a terminal and NO_COLOR is not
 * set to something. */
void cli_message(const char *where, const char *kind, const char *fmt, ...)
    CLI_PRINTF(3, 4);

/* A diagnostic of the library, through cli_message. */
void cli_print_error(const sl_error *e);

/* ---- progress.c: progress and figures of a run (prog_) ---- */

/* Frames in flight at once that the live line follows. */
#define PROG_FLIGHT 64

typedef struct prog_flight {
    int busy;
    size_t index;
    double fraction;    /* of its bands done */
} prog_flight;

typedef struct prog {
    size_t total, rendered, skipped, failed;
    int live;           /* a live line on standard error, a terminal */
    int lines;          /* one line per frame (--progress off a terminal) */
    int stats;          /* --stats lines, in frame order, and a summary */
    struct timespec start;
    double drawn;       /* seconds since start when the line was drawn */
    int dirty;          /* the live line is on the terminal, unended */
    prog_flight flight[PROG_FLIGHT];
    char **pending;     /* stats lines by task index, "" for none */
    size_t next;        /* the next to print */
    sl_stats sum;
} prog;

/* Starts g for total frames. Returns 0, or -1 when out of memory. */
int prog_init(prog *g, size_t total, int live, int lines, int stats);
/* Task index has done of its total bands. */
void prog_band(prog *g, size_t index, int done, int total);
/* Task r (output) finished: rendered, skipped or failed. */
void prog_frame(prog *g, const char *output, const sl_task_result *r);
/* Ends the live line before another message goes to standard error. */
void prog_interrupt_line(prog *g);
/* The last line, with the total time, and the --stats summary. */
void prog_finish(prog *g);
void prog_free(prog *g);

/* Writes "scanlit: error: " and the message, and the hint to --help. */
void cli_usage_error(const char *fmt, const char *arg);

/* Whether the options given go with --probe: 0, or -1 on a usage error
 * (reported). */
int cli_check_probe(const cli *c);
/* Prints what the probe p found in frame of output, as scanlit(1) says
 * under PROBE, on standard output. */
void cli_print_probe(const sl_probe *p, const char *output, int frame);

/* Checks every output of every frame of the loaded scenes, then renders
 * them, lists them or prints their make rules as c asks (--check: none
 * of these); loaded holds what loading each scene reported (and
 * printed). Returns the exit status. */
int cli_run(const cli *c, sl_scene *const *scenes, const sl_diag *loaded);

#endif
