/* The scene loader (scn_): read the files, apply the overrides, read the
 * jobs, then validate by reading every job's tree the way a frame is
 * built, loading meshes on the way. Frames are later built by the same
 * readers from the same trees, with nothing to report. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_int.h"

static int push_oom(sl_diag *diag, const char *file)
{
    sl_error e;
    err_set(&e, file, 0, 0, NULL, "out of memory");
    err_push(diag, &e);
    return -1;
}

/* Applies opt's --set overrides in order; the first bad one stops the
 * load (later ones may depend on it). */
static int apply_sets(scn_doc *doc, const sl_load_options *opt, sl_diag *diag)
{
    char text[1024];
    scn_origin org = {NULL, ORG_SET, 0, text, 0};
    sl_error e;
    size_t i;
    for (i = 0; i < opt->nsets; i++) {
        snprintf(text, sizeof text, "--set %s", opt->sets[i]);
        if (scn_apply_set(&doc->base, opt->sets[i], &org, &e)) {
            snprintf(e.file, sizeof e.file, "%s", text);
            err_push(diag, &e);
            return -1;
        }
    }
    return 0;
}

/* opt->shading, checked like a shading key, into doc->shading. */
static int read_shading(scn_doc *doc, const char *shading, sl_diag *diag)
{
    char text[512];
    scn_tree t;
    scn_ctx c;
    cJSON *v = cJSON_CreateString(shading);
    int mode = -1, r;
    memset(&t, 0, sizeof t);
    memset(&c, 0, sizeof c);
    c.doc = doc;
    c.tree = &t;
    c.diag = diag;
    snprintf(text, sizeof text, "--shading %s", shading);
    if (!v || scn_tree_add_origin(&t, "", ORG_SET, 0, text, 0)) {
        cJSON_Delete(v);
        scn_tree_free(&t);
        return push_oom(diag, text);
    }
    r = scn_rd_enum(&c, v, "", "--shading", "shading", scn_shadings, 3, &mode);
    doc->shading = mode;
    cJSON_Delete(v);
    scn_tree_free(&t);
    return r;
}

static void ctx_init(scn_ctx *c, const scn_doc *doc, const scn_tree *t,
                     sl_diag *diag, int frame)
{
    memset(c, 0, sizeof *c);
    c->doc = doc;
    c->tree = t;
    c->diag = diag;
    c->frame = (float)frame;
}

/* Reads every job's tree at its first frame, loading meshes. Returns 0
 * (errors reported), or -1 when out of memory. */
static int validate_jobs(scn_doc *doc, sl_diag *diag, int *animated)
{
    size_t i, j;
    for (i = 0; i < doc->njobs; i++) {
        scn_jobdef *job = &doc->jobs[i];
        scn_frame f;
        scn_ctx c;
        sl_error e;
        for (j = 0; j < i; j++)
            if (doc->jobs[j].tree == job->tree && doc->jobs[j].first == job->first)
                break;
        if (j < i) {
            animated[i] = animated[j];
            continue;
        }
        ctx_init(&c, doc, job->tree, diag, job->first);
        c.loading = doc;
        if (scn_read_frame(&c, &f, &e)) {
            err_push(diag, &e);
            return -1;
        }
        scn_frame_free(&f);
        animated[i] = c.animated > 0;
    }
    return 0;
}

/* Animated values stay in range between keys, but values that constrain
 * each other (the camera's up and view direction, a spot's inner and
 * cutoff) may not: read every other frame of an animated job too, and
 * report the first frame that fails. */
static int check_frames(scn_doc *doc, sl_diag *diag, const int *animated)
{
    size_t i;
    int fr;
    for (i = 0; i < doc->njobs; i++) {
        const scn_jobdef *job = &doc->jobs[i];
        for (fr = job->first + 1; animated[i] && fr <= job->last; fr++) {
            sl_diag tmp;
            scn_frame f;
            scn_ctx c;
            sl_error e;
            sl_diag_init(&tmp);
            ctx_init(&c, doc, job->tree, &tmp, fr);
            if (scn_read_frame(&c, &f, &e)) {
                sl_diag_free(&tmp);
                err_push(diag, &e);
                return -1;
            }
            scn_frame_free(&f);
            if (sl_diag_errors(&tmp)) {
                size_t k = 0;
                while (tmp.items[k].severity != SL_ERROR) k++;
                e = tmp.items[k];
                snprintf(e.message + strlen(e.message),
                         sizeof e.message - strlen(e.message), " (at frame %d)", fr);
                sl_diag_free(&tmp);
                scn_push_unique(diag, &e);
                break;
            }
            sl_diag_free(&tmp);
        }
    }
    return 0;
}

/* Everything after the files are read: overrides, jobs, validation. */
static int load_rest(scn_doc *doc, const char *path, const sl_load_options *opt,
                     sl_diag *diag, size_t errors_before)
{
    int *animated = NULL, r = -1;
    if (apply_sets(doc, opt, diag)) return -1;
    if (opt->shading && read_shading(doc, opt->shading, diag)) return -1;
    if (scn_jobs_load(doc, path, diag)) return push_oom(diag, path);
    if (!(animated = calloc(doc->njobs, sizeof *animated)))
        return push_oom(diag, path);
    if (validate_jobs(doc, diag, animated)) goto done;
    scn_mesh_sort_refs(doc);
    if (sl_diag_errors(diag) == errors_before &&
        check_frames(doc, diag, animated))
        goto done;
    r = sl_diag_errors(diag) == errors_before ? 0 : -1;
done:
    free(animated);
    return r;
}

/* Where entry i of d sorts: its file (ranked by first mention since
 * from), then line and column. */
static int diag_before(const sl_diag *d, size_t from, size_t i, size_t j)
{
    const sl_error *a = &d->items[i], *b = &d->items[j];
    size_t ra = from, rb = from;
    while (strcmp(d->items[ra].file, a->file) != 0) ra++;
    while (strcmp(d->items[rb].file, b->file) != 0) rb++;
    if (ra != rb) return ra < rb;
    if (a->line != b->line) return a->line < b->line;
    return a->column < b->column;
}

/* Lists the entries added since from the way a compiler does: by file,
 * then position (a stable insertion sort: lists are short). */
static void sort_diag(sl_diag *d, size_t from)
{
    size_t i, j;
    for (i = from + 1; i < d->count; i++)
        for (j = i; j > from && diag_before(d, from, j, j - 1); j--) {
            sl_error t = d->items[j];
            d->items[j] = d->items[j - 1];
            d->items[j - 1] = t;
        }
}

scn_doc *scn_load(const char *path, const sl_load_options *opt, sl_diag *diag)
{
    static const sl_load_options none;
    size_t before = sl_diag_errors(diag), start = diag->count;
    scn_doc *doc = calloc(1, sizeof *doc);
    if (!doc) {
        push_oom(diag, path);
        return NULL;
    }
    doc->shading = -1;
    if (scn_src_load(doc, path, diag) ||
        load_rest(doc, path, opt ? opt : &none, diag, before)) {
        scn_free(doc);
        doc = NULL;
    }
    sort_diag(diag, start);
    return doc;
}

void scn_free(scn_doc *doc)
{
    size_t i;
    if (!doc) return;
    scn_jobs_free(doc);
    scn_mesh_free_all(doc);
    scn_tree_free(&doc->base);
    for (i = 0; i < doc->nfiles; i++) js_free(&doc->files[i]);
    free(doc->files);
    free(doc);
}

size_t scn_job_count(const scn_doc *doc)
{
    return doc->njobs;
}

int scn_job(const scn_doc *doc, size_t i, sl_job_info *info)
{
    if (i >= doc->njobs) return -1;
    info->output = doc->jobs[i].output;
    info->first = doc->jobs[i].first;
    info->last = doc->jobs[i].last;
    return 0;
}

int scn_frame_build(const scn_doc *doc, size_t job, int frame, scn_frame *out,
                    sl_error *err)
{
    scn_ctx c;
    memset(out, 0, sizeof *out);
    if (job >= doc->njobs)
        return err_set(err, NULL, 0, 0, NULL, "no job %zu", job + 1);
    ctx_init(&c, doc, doc->jobs[job].tree, NULL, frame);
    return scn_read_frame(&c, out, err);
}

void scn_frame_free(scn_frame *f)
{
    free(f->materials);
    free(f->lights);
    free(f->objects);
    memset(f, 0, sizeof *f);
}
