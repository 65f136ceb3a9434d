/* The scene loader (scn_): read the files, apply the overrides, read the
 * jobs, then validate by reading every job's tree the way a frame is
 * built, loading meshes on the way. Frames are later built by the same
 * readers from the same trees, with nothing to report. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_int.h"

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
        return scn_push_oom(diag, text);
    }
    r = scn_rd_enum(&c, v, "", "--shading", "shading", scn_shadings, 3, &mode);
    doc->shading = mode;
    cJSON_Delete(v);
    scn_tree_free(&t);
    return r;
}

/* A reading of tree t of doc at frame; diag NULL reports nothing. */
static void ctx_init(scn_ctx *c, const scn_doc *doc, const scn_tree *t,
                     sl_diag *diag, int frame)
{
    memset(c, 0, sizeof *c);
    c->doc = doc;
    c->tree = t;
    c->diag = diag;
    c->frame = (float)frame;
}

/* Reads every job's tree at its first frame, loading meshes, and notes
 * which jobs animate values that constrain each other. Returns 0 (errors reported), or -1 when out of
 * memory. */
static int validate_jobs(scn_doc *doc, sl_diag *diag)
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
            job->animated = doc->jobs[j].animated;
            continue;
        }
        ctx_init(&c, doc, job->tree, diag, job->first);
        c.loading = doc;
        if (scn_read_frame(&c, &f, &e)) {
            err_push(diag, &e);
            return -1;
        }
        scn_frame_free(&f);
        ctx_init(&c, doc, job->tree, NULL, job->first);
        scn_read_constrained(&c);
        job->animated = c.animated > 0;
    }
    return 0;
}

/* Animated values stay in range between keys, but values that constrain
 * each other (the camera's up and view direction, a spot's inner and
 * cutoff) may not: read those at every other frame of an animated job
 * too, and report the first frame that fails. */
static void check_frames(const scn_doc *doc, sl_diag *diag)
{
    size_t i;
    int fr;
    for (i = 0; i < doc->njobs; i++) {
        const scn_jobdef *job = &doc->jobs[i];
        for (fr = job->first + 1; job->animated && fr <= job->last; fr++) {
            sl_diag tmp;
            scn_ctx c;
            sl_error e;
            size_t k = 0;
            sl_diag_init(&tmp);
            ctx_init(&c, doc, job->tree, &tmp, fr);
            scn_read_constrained(&c);
            if (!sl_diag_errors(&tmp)) {
                sl_diag_free(&tmp);
                continue;
            }
            while (tmp.items[k].severity != SL_ERROR) k++;
            e = tmp.items[k];
            snprintf(e.message + strlen(e.message),
                     sizeof e.message - strlen(e.message), " (at frame %d)", fr);
            sl_diag_free(&tmp);
            scn_push_unique(diag, &e);
            break;
        }
    }
}

/* Everything after the files are read: overrides, jobs, validation.
 * Returns 0, or -1 when anything was wrong (reported). */
static int load_rest(scn_doc *doc, const char *path, const sl_load_options *opt,
                     sl_diag *diag, size_t errors_before)
{
    /* A job list's overrides are for its scenes. */
    if (!scn_is_job_list(doc->base.root) && scn_apply_sets(&doc->base, opt, diag))
        return -1;
    if (opt->shading && read_shading(doc, opt->shading, diag)) return -1;
    if (scn_jobs_load(doc, path, opt, diag) || validate_jobs(doc, diag)) return -1;
    scn_mesh_sort_refs(doc);
    if (sl_diag_errors(diag) - doc->deferred == errors_before) check_frames(doc, diag);
    return sl_diag_errors(diag) - doc->deferred > errors_before ? -1 : 0;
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
        scn_push_oom(diag, path);
        return NULL;
    }
    doc->shading = -1;
    if (scn_src_load(doc, path, &doc->base, diag) ||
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

const char *scn_dep(const scn_doc *doc, size_t i)
{
    size_t k;
    if (i < doc->nfiles) return doc->files[i].file;
    i -= doc->nfiles;
    for (k = 0; k < doc->nmeshes; k++)
        if (doc->meshes[k].file && i-- == 0) return doc->meshes[k].file;
    return NULL;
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
