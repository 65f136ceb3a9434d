/* scanlit(1): options, loading and exit status over the public API. */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include "cli.h"

enum {
    OPT_SHADING = 256, OPT_SAMPLES, OPT_SHARD, OPT_LIST, OPT_CHECK, OPT_STATS,
    OPT_PROGRESS, OPT_RESUME, OPT_VERSION, OPT_VIEW, OPT_PROBE, OPT_FIT, OPT_FORMAT,
    OPT_VALUES, OPT_MAX_MEMORY
};

static const char usage_text[] =
    "Usage: scanlit [OPTION]... FILE...\n"
    "Render JSON scene files (or job lists) with a scanline renderer to PNG or\n"
    "OpenEXR. A mesh file (.obj, .ply) is rendered framed and lit, to MODEL.png;\n"
    "- reads a scene from standard input.\n"
    "\n"
    "  -o, --output PATH     output of the one job given (.png or .exr; # for frames;\n"
    "                        - for standard output)\n"
    "      --format FORMAT   png (default) or exr: the format of -o -\n"
    "  -s, --size WxH        override render.width and render.height\n"
    "      --shading MODE    shading of every object: flat, gouraud, phong\n"
    "      --samples N       override render.samples (N x N per pixel)\n"
    "  -f, --frames A[-B]    render only these frames of each job\n"
    "  -D, --set PATH=VALUE  override one scene value; repeatable\n"
    "      --fit             frame every object: -D camera.fit=true\n"
    "  -j, --threads N       worker threads (default: online CPUs)\n"
    "      --shard K/N       render only share K of N of the frame list\n"
    "      --max-memory SIZE the most memory a run may take, e.g. 512M or 4G\n"
    "                        (default: half the physical memory; 0: no limit)\n"
    "      --list            print the output paths and exit\n"
    "  -M, --deps            print make rules for every output and exit\n"
    "      --check           validate every file, report every error, render nothing\n"
    "      --resume          skip frames whose output already exists\n"
    "      --stats           one line of figures per frame, peak memory at the end\n"
    "      --view VIEW       a false-colour view instead of the lit image: normal,\n"
    "                        depth, uv, lod, overdraw or edges (lit: the image)\n"
    "      --probe X,Y       print what makes pixel X,Y of each frame: polygon,\n"
    "                        normal, texture, each light's terms, the stored value\n"
    "      --progress        progress on standard error (default on a terminal)\n"
    "  -q, --quiet           errors only\n"
    "  -h, --help            this help\n"
    "      --version         the version\n"
    "      --values WHAT     the words an option takes, one a line, for shell\n"
    "                        completion: options, shading, view, format, or set\n"
    "                        (the -D paths of each FILE)\n"
    "\n"
    "Exit status: 0 success, 1 a frame failed, 2 usage error or invalid file,\n"
    "130 or 143 interrupted. See scanlit(1) and scanlit-scene(5).\n";

/* Whether messages are coloured, decided once. */
static int colour(void)
{
    static int on = -1;
    const char *no = getenv("NO_COLOR");
    if (on < 0) on = isatty(STDERR_FILENO) && !(no && *no);
    return on;
}

void cli_message(const char *where, const char *kind, const char *fmt, ...)
{
    const char *hue = strcmp(kind, "error") == 0     ? "01;31"
                      : strcmp(kind, "warning") == 0 ? "01;35"
                                                     : "01;36";
    int c = colour();
    va_list ap;
    if (where[0] && c) fprintf(stderr, "\033[01m%s:\033[m ", where);
    else if (where[0]) fprintf(stderr, "%s: ", where);
    if (c) fprintf(stderr, "\033[%sm%s:\033[m ", hue, kind);
    else fprintf(stderr, "%s: ", kind);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* sl_error_format writes the location, when there is one, before
 * ": KIND: MESSAGE": that is what is left of its line without them. */
void cli_print_error(const sl_error *e)
{
    static const char *const kinds[] = {"error", "warning", "note"};
    const char *kind = kinds[e->severity == SL_WARNING ? 1 : e->severity == SL_NOTE ? 2 : 0];
    char line[4096];
    size_t len = (size_t)sl_error_format(e, line, sizeof line);
    size_t tail = strlen(kind) + 2 + strlen(e->message);
    size_t where = len < sizeof line && len >= tail + 2 ? len - tail - 2 : 0;
    line[where] = '\0';
    cli_message(line, kind, "%s", e->message);
}

void cli_usage_error(const char *fmt, const char *arg)
{
    char msg[4096];
    snprintf(msg, sizeof msg, fmt, arg);
    cli_message("scanlit", "error", "%s", msg);
    fprintf(stderr, "Try 'scanlit --help' for more information.\n");
}

/* Appends a copy of "PATH=VALUE", and of given, the option that carried
 * it as written, which messages about the value name. Returns 0, or -1
 * when out of memory. */
static int add_set(cli *c, const char *path, const char *value, const char *given)
{
    size_t n = strlen(path) + strlen(value) + 2;
    char **sets = realloc(c->sets, (c->nsets + 1) * sizeof *sets);
    char **names = sets ? realloc(c->set_names, (c->nsets + 1) * sizeof *names) : NULL;
    char *s = malloc(n), *g = strdup(given);
    if (sets) c->sets = sets;
    if (names) c->set_names = names;
    if (!names || !s || !g) {
        free(s);
        free(g);
        cli_usage_error("%s", "out of memory");
        return -1;
    }
    snprintf(s, n, "%s=%s", path, value);
    c->set_names[c->nsets] = g;
    c->sets[c->nsets++] = s;
    return 0;
}

/* Reads a whole decimal integer in lo..hi from s up to end (NULL: the end
 * of the string). Returns 0, or -1. */
static int read_int(const char *s, const char *end, long lo, long hi, long *v)
{
    char *stop;
    if (s == end || !*s || (*s != '-' && (*s < '0' || *s > '9'))) return -1;
    *v = strtol(s, &stop, 10);
    if (stop != (end ? end : s + strlen(s))) return -1;
    return *v < lo || *v > hi ? -1 : 0;
}

/* -s WxH becomes two overrides, so the scene validates the numbers. */
static int add_size(cli *c, const char *arg, const char *given)
{
    const char *x = strpbrk(arg, "xX");
    char w[32];
    long v;
    if (!x || read_int(arg, x, 0, 1000000000, &v) || read_int(x + 1, NULL, 0, 1000000000, &v)) {
        cli_usage_error("-s takes WIDTHxHEIGHT, e.g. 640x480, not '%s'", arg);
        return -1;
    }
    snprintf(w, sizeof w, "%.*s", (int)(x - arg), arg);
    return add_set(c, "render.width", w, given) || add_set(c, "render.height", x + 1, given)
               ? -1 : 0;
}

static int add_assignment(cli *c, const char *arg, const char *given)
{
    const char *eq = strchr(arg, '=');
    char path[512];
    if (!eq || eq == arg || (size_t)(eq - arg) >= sizeof path) {
        cli_usage_error("-D takes PATH=VALUE, e.g. camera.fov=30, not '%s'", arg);
        return -1;
    }
    snprintf(path, sizeof path, "%.*s", (int)(eq - arg), arg);
    return add_set(c, path, eq + 1, given);
}

static int set_frames(cli *c, const char *arg)
{
    const char *dash = strchr(arg + 1, '-');
    long a, b;
    if (read_int(arg, dash, -1000000000, 1000000000, &a) ||
        (dash && read_int(dash + 1, NULL, a, 1000000000, &b))) {
        cli_usage_error("-f takes FRAME or FIRST-LAST, e.g. 1-24, not '%s'", arg);
        return -1;
    }
    c->has_frames = 1;
    c->first = (int)a;
    c->last = dash ? (int)b : (int)a;
    return 0;
}

static int set_shard(cli *c, const char *arg)
{
    const char *slash = strchr(arg, '/');
    long k, n;
    if (!slash || read_int(slash + 1, NULL, 1, 1000000, &n) ||
        read_int(arg, slash, 1, n, &k)) {
        cli_usage_error("--shard takes K/N with 1 <= K <= N, e.g. 2/8, not '%s'", arg);
        return -1;
    }
    c->shard_k = (int)k;
    c->shard_n = (int)n;
    return 0;
}

/* --probe X,Y: the pixel is checked against the image once the frame's
 * size is known (the library fails the frame naming the size). */
static int set_probe(cli *c, const char *arg)
{
    const char *comma = strchr(arg, ',');
    char fmt[120];
    long x, y;
    if (!comma || read_int(arg, comma, 0, SL_MAX_IMAGE_SIZE - 1, &x) ||
        read_int(comma + 1, NULL, 0, SL_MAX_IMAGE_SIZE - 1, &y)) {
        snprintf(fmt, sizeof fmt, "--probe takes a pixel X,Y from 0,0 to %d,%d, e.g. 120,80, "
                 "not '%%s'", SL_MAX_IMAGE_SIZE - 1, SL_MAX_IMAGE_SIZE - 1);
        cli_usage_error(fmt, arg);
        return -1;
    }
    c->probe = 1;
    c->probe_x = (int)x;
    c->probe_y = (int)y;
    return 0;
}

static int set_threads(cli *c, const char *arg)
{
    char fmt[80];
    long n;
    if (read_int(arg, NULL, 1, SL_MAX_THREADS, &n)) {
        snprintf(fmt, sizeof fmt, "-j takes a number of threads from 1 to %d, not '%%s'",
                 SL_MAX_THREADS);
        cli_usage_error(fmt, arg);
        return -1;
    }
    c->threads = (int)n;
    return 0;
}

/* --max-memory SIZE: bytes, or a number with K, M, G or T (powers of
 * 1024, "KiB" and "KB" alike), a fraction allowed: "1.5G". */
static int set_max_memory(cli *c, const char *arg)
{
    static const char units[] = "KMGT";
    const char *u;
    char *end;
    double v = strtod(arg, &end), scale = 1;
    if (end != arg && *end && (u = strchr(units, toupper((unsigned char)*end))) != NULL) {
        scale = (double)(1ull << (10 * (u - units + 1)));
        end++;
        if ((*end == 'i' || *end == 'I') && (end[1] == 'B' || end[1] == 'b')) end += 2;
        else if (*end == 'B' || *end == 'b') end++;
    }
    if (end == arg || *end || !(v >= 0) || arg[0] < '0' || arg[0] > '9' ||
        v * scale >= 18446744073709551616.0) {
        cli_usage_error("--max-memory takes a size, e.g. 512M or 4G, not '%s'", arg);
        return -1;
    }
    c->max_memory = (size_t)(v * scale);
    c->has_max_memory = 1;
    return 0;
}

/* Half the physical memory, or no limit when it is not known. */
static size_t default_max_memory(void)
{
#ifdef _SC_PHYS_PAGES
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0) return (size_t)((double)pages * (double)size / 2);
#endif
    return 0;
}

/* The index of arg among the names name(0), name(1)... into *out; when
 * it is none of them, a message for option opt that lists them. */
static int pick_name(const char *opt, const char *arg, const char *(*name)(int), int *out)
{
    char fmt[160];
    size_t len = 0;
    int i;
    for (i = 0; name(i); i++)
        if (strcmp(arg, name(i)) == 0) {
            *out = i;
            return 0;
        }
    len += (size_t)snprintf(fmt, sizeof fmt, "%s takes", opt);
    for (i = 0; name(i) && len < sizeof fmt; i++)
        len += (size_t)snprintf(fmt + len, sizeof fmt - len, "%s %s",
                                i == 0 ? "" : name(i + 1) ? "," : " or", name(i));
    if (len < sizeof fmt) snprintf(fmt + len, sizeof fmt - len, ", not '%%s'");
    cli_usage_error(fmt, arg);
    return -1;
}

/* The name of sl_format i as --format writes it; NULL past the last. */
static const char *format_name(int i)
{
    static const char *const names[] = {"png", "exr"};
    return i == SL_FORMAT_PNG || i == SL_FORMAT_EXR ? names[i] : NULL;
}

/* --format png|exr. */
static int set_format(cli *c, const char *f)
{
    if (pick_name("--format", f, format_name, &c->format)) return -1;
    c->has_format = 1;
    return 0;
}

static int set_shading(cli *c, const char *m)
{
    int i;
    if (pick_name("--shading", m, sl_shading_name, &i)) return -1;
    c->shading = m;
    return 0;
}

static int set_view(cli *c, const char *v)
{
    int i;
    if (pick_name("--view", v, sl_view_name, &i)) return -1;
    c->view = (sl_view)i;
    return 0;
}

static const struct option longs[] = {
    {"output", required_argument, NULL, 'o'},
    {"format", required_argument, NULL, OPT_FORMAT},
    {"size", required_argument, NULL, 's'},
    {"shading", required_argument, NULL, OPT_SHADING},
    {"samples", required_argument, NULL, OPT_SAMPLES},
    {"frames", required_argument, NULL, 'f'},
    {"set", required_argument, NULL, 'D'},
    {"fit", no_argument, NULL, OPT_FIT},
    {"threads", required_argument, NULL, 'j'},
    {"shard", required_argument, NULL, OPT_SHARD},
    {"max-memory", required_argument, NULL, OPT_MAX_MEMORY},
    {"list", no_argument, NULL, OPT_LIST},
    {"deps", no_argument, NULL, 'M'},
    {"check", no_argument, NULL, OPT_CHECK},
    {"resume", no_argument, NULL, OPT_RESUME},
    {"stats", no_argument, NULL, OPT_STATS},
    {"view", required_argument, NULL, OPT_VIEW},
    {"probe", required_argument, NULL, OPT_PROBE},
    {"progress", no_argument, NULL, OPT_PROGRESS},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, OPT_VERSION},
    {"values", required_argument, NULL, OPT_VALUES},
    {NULL, 0, NULL, 0}};

/* sl_path_fn of --values set: one path a line. */
static void print_path(void *ctx, const char *path)
{
    (void)ctx;
    printf("%s\n", path);
}

/* --values WHAT: what a shell completes, one word a line: every option
 * (short ones from longs, which is the one list of them), the names an
 * option takes, or the -D paths of the scene files given. Returns the
 * exit status. */
static int print_values(const cli *c)
{
    static const char *const lists[] = {"shading", "view", "format"};
    const char *(*const names[])(int) = {sl_shading_name, sl_view_name, format_name};
    size_t k;
    int i, status = 0;
    sl_error e;
    if (strcmp(c->values, "options") == 0) {
        for (i = 0; longs[i].name; i++)
            if (longs[i].val < 256) printf("-%c\n", longs[i].val);
        for (i = 0; longs[i].name; i++) printf("--%s\n", longs[i].name);
        return 0;
    }
    if (strcmp(c->values, "set") == 0) {
        for (i = 0; i < c->nfiles; i++)
            if (sl_scene_paths(c->files[i], print_path, NULL, &e) != 0) {
                cli_print_error(&e);
                status = EXIT_USAGE;
            }
        return status;
    }
    for (k = 0; k < sizeof lists / sizeof *lists; k++)
        if (strcmp(c->values, lists[k]) == 0) {
            for (i = 0; names[k](i); i++) printf("%s\n", names[k](i));
            return 0;
        }
    cli_usage_error("--values takes options, shading, view, format or set, not '%s'", c->values);
    return EXIT_USAGE;
}

/* The option getopt_long returned last, as the user wrote it: the word
 * of argv it was, and its value when that was the next word. */
static const char *option_given(char **argv, char *buf, size_t size)
{
    const char *last = argv[optind - 1];
    if (optarg && last == optarg && optind >= 2)
        snprintf(buf, size, "%s %s", argv[optind - 2], optarg);
    else
        snprintf(buf, size, "%s", last);
    return buf;
}

/* Handles one option; returns 0 to go on, 1 when it answered (--help,
 * --version), -1 on a usage error (already reported). */
static int take_option(cli *c, int ch, char **argv)
{
    char given[1024];
    switch (ch) {
    case 'o': c->output = optarg; return 0;
    case OPT_FORMAT: return set_format(c, optarg);
    case 's': return add_size(c, optarg, option_given(argv, given, sizeof given));
    case OPT_SHADING: return set_shading(c, optarg);
    case OPT_SAMPLES:
        return add_set(c, "render.samples", optarg, option_given(argv, given, sizeof given));
    case 'f': return set_frames(c, optarg);
    case 'D': return add_assignment(c, optarg, option_given(argv, given, sizeof given));
    case OPT_FIT: return add_set(c, "camera.fit", "true", option_given(argv, given, sizeof given));
    case 'j': return set_threads(c, optarg);
    case OPT_SHARD: return set_shard(c, optarg);
    case OPT_MAX_MEMORY: return set_max_memory(c, optarg);
    case OPT_LIST: c->list = 1; return 0;
    case 'M': c->deps = 1; return 0;
    case OPT_CHECK: c->check = 1; return 0;
    case OPT_RESUME: c->resume = 1; return 0;
    case OPT_STATS: c->stats = 1; return 0;
    case OPT_VIEW: return set_view(c, optarg);
    case OPT_PROBE: return set_probe(c, optarg);
    case OPT_PROGRESS: c->progress = 1; return 0;
    case 'q': c->quiet = 1; c->progress = 0; return 0;
    case 'h': fputs(usage_text, stdout); return 1;
    case OPT_VERSION: printf("scanlit %s\n", SL_VERSION); return 1;
    case OPT_VALUES: c->values = optarg; return 0;
    case ':':
        cli_usage_error("option '%s' needs a value", argv[optind - 1]);
        return -1;
    default:
        cli_usage_error("unknown option '%s'", argv[optind - 1]);
        return -1;
    }
}

int cli_to_stdout(const cli *c)
{
    return c->output && strcmp(c->output, "-") == 0;
}

int cli_threads(const cli *c)
{
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    return c->threads        ? c->threads
           : cpus < 1         ? 1
           : cpus > SL_MAX_THREADS ? SL_MAX_THREADS
                                   : (int)cpus;
}

/* -o - and what goes with it: --format only with it, and when the image
 * is rendered, no terminal to receive it and no --stats lines to mix
 * with it. Returns 0, or -1 (reported). */
static int check_stdout(const cli *c)
{
    const char *why = NULL;
    int renders = !c->check && !c->list && !c->deps;
    if (c->has_format && !cli_to_stdout(c))
        why = "--format is the format of -o -; a file's extension gives its own";
    else if (cli_to_stdout(c) && renders && isatty(STDOUT_FILENO))
        why = "-o - writes the image to standard output, which is a terminal: "
              "redirect it to a file or a pipe";
    else if (cli_to_stdout(c) && renders && c->stats)
        why = "--stats prints on standard output, where -o - writes the image";
    if (why) cli_usage_error("%s", why);
    return why ? -1 : 0;
}

/* Fills c from argv. Returns 0 to go on, 1 when --help or --version was
 * answered, 2 for --values (which needs no file), -1 on a usage error
 * (already reported). */
static int parse_args(cli *c, int argc, char **argv)
{
    int ch, r;
    c->progress = -1;
    opterr = 0;
    while ((ch = getopt_long(argc, argv, ":o:s:f:D:j:Mqh", longs, NULL)) != -1)
        if ((r = take_option(c, ch, argv)) != 0) return r;
    if (!c->has_max_memory) c->max_memory = default_max_memory();
    c->files = argv + optind;
    c->nfiles = argc - optind;
    if (c->values) return 2;
    if (c->nfiles == 0) {
        cli_usage_error("%s", "no scene file given");
        return -1;
    }
    return cli_check_probe(c) || check_stdout(c) ? -1 : 0;
}

static void print_diag(const sl_diag *d, int quiet)
{
    size_t i;
    int shown = 1;
    for (i = 0; i < d->count; i++) {
        /* a note goes with the entry before it */
        if (d->items[i].severity != SL_NOTE) shown = !quiet || d->items[i].severity != SL_WARNING;
        if (shown) cli_print_error(&d->items[i]);
    }
}

int cli_is_mesh_file(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && (strcasecmp(path + n - 4, ".obj") == 0 ||
                     strcasecmp(path + n - 4, ".ply") == 0);
}

/* The scene of cli.md's "Rendering a mesh file" for the mesh file at
 * path (as given: relative to the current directory, or absolute), its
 * name a JSON string. Returns it malloc'd, or NULL when out of memory. */
static char *implied_scene(const char *path)
{
    static const char head[] =
        "{\"render\": {\"shading\": \"phong\"},\n"
        " \"camera\": {\"position\": [0.45, 0.35, 1], \"target\": [0, 0, 0], \"fov\": 35, \"fit\": true},\n"
        " \"ambient\": 0.12,\n"
        " \"materials\": {\"default\": {\"diffuse\": 0.8, \"specular\": 0.3, \"shininess\": 40}},\n"
        " \"meshes\": {\"model\": {\"file\": \"";
    static const char tail[] =
        "\"}},\n"
        " \"lights\": [{\"type\": \"directional\", \"direction\": [-0.5, -0.7, -0.5]},\n"
        "            {\"type\": \"directional\", \"direction\": [0.6, -0.2, 0.4], \"diffuse\": 0.25, \"specular\": 0}],\n"
        " \"objects\": [{\"mesh\": \"model\", \"material\": \"default\"}]}\n";
    char *text = malloc(sizeof head + 6 * strlen(path) + sizeof tail), *t;
    if (!text) return NULL;
    t = text + sprintf(text, "%s", head);
    for (; *path; path++) {
        unsigned char ch = (unsigned char)*path;
        if (ch < 0x20) t += sprintf(t, "\\u%04x", ch);
        else if (ch == '"' || ch == '\\') t += sprintf(t, "\\%c", ch);
        else *t++ = (char)ch;
    }
    sprintf(t, "%s", tail);
    return text;
}

/* The mesh file's own messages have no column: only the implied scene's
 * have one. */
int cli_unplace(sl_error *e, const char *file)
{
    if (!cli_is_mesh_file(file) || strcmp(e->file, file) != 0 || e->column == 0) return 0;
    e->line = e->column = 0;
    return 1;
}

/* Unplaces what loading file reported; a note that only pointed into
 * the implied scene goes. */
static void unplace_implied(sl_diag *d, const char *file)
{
    size_t i, k = 0;
    for (i = 0; i < d->count; i++)
        if (!cli_unplace(&d->items[i], file) || d->items[i].severity != SL_NOTE)
            d->items[k++] = d->items[i];
    d->count = k;
}

const char *cli_scene_name(const char *file)
{
    return strcmp(file, "-") == 0 ? "stdin" : file;
}

/* All of standard input, malloc'd, its length in *len; NULL when it
 * cannot be read or memory runs out (reported). */
static char *read_stdin(size_t *len)
{
    size_t cap = 0, n = 0;
    char *buf = NULL, *b;
    do {
        if (n == cap) {
            cap = cap ? 2 * cap : 65536;
            if (!(b = realloc(buf, cap))) {
                free(buf);
                cli_usage_error("%s", "out of memory");
                return NULL;
            }
            buf = b;
        }
        n += fread(buf + n, 1, cap - n, stdin);
    } while (!feof(stdin) && !ferror(stdin));
    if (ferror(stdin)) {
        cli_message("scanlit", "error", "cannot read the scene from standard input: %s",
                    strerror(errno));
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

/* Loads file: a scene or job list, "-" for one from standard input (its
 * relative paths from the current directory), or a mesh file with its
 * implied scene. NULL when it is invalid (reported in diag, or here when
 * it cannot be read or memory runs out). */
static sl_scene *load_file(const char *file, const sl_load_options *opt,
                           sl_diag *diag)
{
    int mesh = cli_is_mesh_file(file);
    size_t len = 0;
    sl_scene *s;
    char *text;
    if (!mesh && strcmp(file, "-") != 0) return sl_scene_load(file, opt, diag);
    text = mesh ? implied_scene(file) : read_stdin(&len);
    if (!text) {
        if (mesh) cli_usage_error("%s", "out of memory");
        return NULL;
    }
    s = sl_scene_load_string(cli_scene_name(file), text, mesh ? strlen(text) : len, NULL, opt,
                             diag);
    free(text);
    unplace_implied(diag, file);
    return s;
}

/* Loads every file, printing every error into diags[i]; all or nothing.
 * Returns 0, or -1 when any file was invalid. */
static int load_all(const cli *c, sl_scene **scenes, sl_diag *diags)
{
    sl_load_options opt = {0};
    int i, bad = 0;
    opt.sets = (const char *const *)c->sets;
    opt.set_names = (const char *const *)c->set_names;
    opt.nsets = c->nsets;
    opt.shading = c->shading;
    opt.max_memory = c->max_memory;
    opt.threads = cli_threads(c);
    for (i = 0; i < c->nfiles; i++) {
        /* the scenes loaded before count against --max-memory */
        scenes[i] = load_file(c->files[i], &opt, &diags[i]);
        if (scenes[i]) opt.memory_held += sl_scene_memory(scenes[i]);
        print_diag(&diags[i], c->quiet);
        /* A mesh file that cannot be read fails only its jobs' frames,
         * but --check is there to find it. */
        bad |= scenes[i] == NULL || (c->check && sl_diag_errors(&diags[i]) > 0);
    }
    return bad ? -1 : 0;
}

/* One malloc arena for the whole process (glibc's M_ARENA_MAX): the
 * memory a scene's loading frees (file text, JSON trees) is then what the
 * render workers reuse for their frames' scratch, rather than each worker
 * thread faulting in fresh pages in an arena of its own while that memory
 * lies idle. The library allocates little outside loading and a frame's
 * setup, so the workers do not queue on the one arena's lock. */
static void cli_one_arena(void)
{
#if defined(__GLIBC__) && defined(M_ARENA_MAX)
    (void)mallopt(M_ARENA_MAX, 1);
#endif
}

int main(int argc, char **argv)
{
    cli c;
    sl_scene **scenes = NULL;
    sl_diag *diags = NULL;
    int i, status = EXIT_USAGE, r;
    cli_one_arena();
    memset(&c, 0, sizeof c);
    r = parse_args(&c, argc, argv);
    if (r == 2) {
        status = print_values(&c);
        goto done;
    }
    if (r != 0) {
        status = r > 0 ? 0 : EXIT_USAGE;
        goto done;
    }
    scenes = calloc((size_t)c.nfiles, sizeof *scenes);
    diags = calloc((size_t)c.nfiles, sizeof *diags);
    if (!scenes || !diags) {
        cli_usage_error("%s", "out of memory");
        goto done;
    }
    if (load_all(&c, scenes, diags) != 0) goto done;
    status = cli_run(&c, scenes, diags);
done:
    for (i = 0; scenes && i < c.nfiles; i++) sl_scene_free(scenes[i]);
    for (i = 0; diags && i < c.nfiles; i++) sl_diag_free(&diags[i]);
    free(scenes);
    free(diags);
    for (i = 0; i < (int)c.nsets; i++) {
        free(c.sets[i]);
        free(c.set_names[i]);
    }
    free(c.sets);
    free(c.set_names);
    return status;
}
