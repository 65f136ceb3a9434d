/* The scene loader (scn_): read the files, apply the overrides, read the
 * jobs, compile every job's tree into the model (validating it and
 * loading its assets on the way), check what animation could break, then
 * free every tree: the model is all that remains. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "lim.h"
#include "mem.h"
#include "scene_int.h"

/* opt->shading, checked like a shading key, into doc->shading. */
static int read_shading(scn_loader *doc, const char *shading, sl_diag *diag)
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
    doc->model->shading = mode;
    cJSON_Delete(v);
    scn_tree_free(&t);
    return r;
}

/* A reading of tree t of doc; diag NULL reports nothing. */
static void ctx_init(scn_ctx *c, scn_loader *doc, const scn_tree *t,
                     sl_diag *diag)
{
    memset(c, 0, sizeof *c);
    c->doc = c->loading = doc;
    c->tree = t;
    c->diag = diag;
}

/* Compiles scene's tree into its view, once. Returns 0 (errors
 * reported), or -1 when out of memory. */
static int compile_scene(scn_loader *doc, scn_scene *scene, sl_diag *diag)
{
    scn_ctx c;
    if (scene->compiled) return 0;
    scene->compiled = true;
    ctx_init(&c, doc, &scene->tree, diag);
    return scn_compile_view(&c, NULL, &scene->view);
}

/* Compiles every job's view: its scene's, or for a job with overrides
 * one that shares what they leave alone. Returns 0 (errors reported), or
 * -1 when out of memory. */
static int compile_jobs(scn_loader *doc, sl_diag *diag)
{
    size_t i;
    for (i = 0; i < doc->model->njobs; i++) {
        const scn_jobsrc *src = &doc->jobs[i];
        scn_view *v = &doc->model->jobs[i].view;
        scn_ctx c;
        if (!src->scene) continue;  /* its scene could not be read: reported */
        if (compile_scene(doc, src->scene, diag)) return -1;
        *v = src->scene->view;
        if (!src->owns_tree) continue;
        ctx_init(&c, doc, src->tree, diag);
        if (scn_compile_view(&c, src->scene, v)) return -1;
    }
    return 0;
}

static bool has_curve(const scn_value *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (v[i].curve) return true;
    return false;
}

/* Whether the camera or a light of v is animated: their values constrain
 * each other, so every frame must be checked. */
static bool constrained_animated(const scn_view *v)
{
    const scn_camera_def *cam = &v->camera;
    const scn_value camv[] = {cam->position, cam->target, cam->up, cam->fov,
                              cam->height, cam->near, cam->far};
    int i;
    if (has_curve(camv, sizeof camv / sizeof camv[0])) return true;
    for (i = 0; i < v->nlights; i++) {
        const scn_light_def *l = &v->lights[i];
        const scn_value lv[] = {l->direction, l->attenuation, l->cutoff, l->inner};
        if (has_curve(lv, sizeof lv / sizeof lv[0])) return true;
    }
    return false;
}

/* Whether job i is checked already: an earlier job with the same tree and
 * frames. */
static bool checked_before(const scn_loader *doc, size_t i)
{
    const scn_jobdef *jobs = doc->model->jobs;
    size_t j;
    for (j = 0; j < i; j++)
        if (doc->jobs[j].tree == doc->jobs[i].tree && jobs[j].first == jobs[i].first &&
            jobs[j].last == jobs[i].last)
            return true;
    return false;
}

/* Checks job i at every frame after its first, reporting the first frame
 * that fails. */
static void check_later_frames(scn_loader *doc, size_t i, sl_diag *diag)
{
    const scn_jobdef *job = &doc->model->jobs[i];
    int fr;
    for (fr = job->first + 1; fr <= job->last; fr++) {
        sl_diag tmp;
        scn_ctx c;
        sl_error e;
        size_t k = 0;
        sl_diag_init(&tmp);
        ctx_init(&c, doc, doc->jobs[i].tree, &tmp);
        if (!scn_check_view(&c, &job->view, (float)fr)) {
            sl_diag_free(&tmp);
            continue;
        }
        while (tmp.items[k].severity != SL_ERROR) k++;
        e = tmp.items[k];
        snprintf(e.message + strlen(e.message),
                 sizeof e.message - strlen(e.message), " (at frame %d)", fr);
        sl_diag_free(&tmp);
        scn_push_unique(diag, &e);
        return;
    }
}

/* Animated values stay in range between keys, but values that constrain
 * each other (the camera's up and view direction, a spot's inner and
 * cutoff) may not: they are checked at a job's first frame, and when
 * animated at every other frame too. */
static void check_jobs(scn_loader *doc, sl_diag *diag)
{
    size_t i;
    for (i = 0; i < doc->model->njobs; i++) {
        const scn_jobdef *job = &doc->model->jobs[i];
        scn_ctx c;
        if (!doc->jobs[i].scene || checked_before(doc, i)) continue;
        ctx_init(&c, doc, doc->jobs[i].tree, diag);
        if (scn_check_view(&c, &job->view, (float)job->first) == 0 &&
            constrained_animated(&job->view))
            check_later_frames(doc, i, diag);
    }
}

/* A scene without lights is lit by ambient light and emission alone,
 * which is seldom what its author meant: each such scene (not each of
 * its jobs) gets a warning. */
static void warn_unlit(scn_loader *doc, sl_diag *diag)
{
    size_t i;
    for (i = 0; i < doc->model->njobs; i++) {
        scn_ctx c;
        if (doc->model->jobs[i].view.nlights > 0) continue;
        ctx_init(&c, doc, doc->jobs[i].tree, diag);
        scn_warn(&c, "lights", 1, "no lights: only 'ambient' and the materials' "
                 "'emission' light the scene, so its objects look flat");
    }
}

/* The names of the files read, kept by the model for make (text given
 * in memory is no file). Returns 0 or -1 (out of memory). */
static int keep_files(scn_loader *doc)
{
    scn_doc *model = doc->model;
    size_t i;
    if (!(model->files = mem_calloc(doc->nfiles ? doc->nfiles : 1, sizeof *model->files)))
        return -1;
    for (i = doc->text_dir ? 1 : 0; i < doc->nfiles; i++)
        if (!(model->files[model->nfiles++] = mem_strdup(doc->files[i].file))) return -1;
    return 0;
}

/* Everything after the files are read: overrides, jobs, compilation,
 * checks. Returns 0, or -1 when anything was wrong (reported). */
static int load_rest(scn_loader *doc, const char *path, const sl_load_options *opt,
                     sl_diag *diag, size_t errors_before)
{
    /* A job list's overrides are for its scenes. */
    if (!scn_is_job_list(doc->base.tree.root) &&
        scn_apply_sets(&doc->base.tree, opt, diag))
        return -1;
    if (opt->shading && read_shading(doc, opt->shading, diag)) return -1;
    if (scn_jobs_load(doc, path, opt, diag) || compile_jobs(doc, diag) || keep_files(doc))
        return scn_push_oom(diag, path);
    if (sl_diag_errors(diag) - doc->deferred == errors_before) check_jobs(doc, diag);
    if (sl_diag_errors(diag) - doc->deferred > errors_before) return -1;
    /* a warning would only be noise beside a mesh file that failed */
    if (sl_diag_errors(diag) == errors_before) warn_unlit(doc, diag);
    return 0;
}

/* Where entry i of d sorts against entry j: its file (ranked by first
 * mention since from), then line and column. */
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
 * then position, each with the notes that follow it (a stable insertion
 * sort of the entries' starts: lists are short). */
static void sort_diag(sl_diag *d, size_t from)
{
    size_t n = d->count - from, *start = mem_malloc((n + 1) * sizeof *start);
    sl_error *sorted = mem_malloc((n ? n : 1) * sizeof *sorted);
    size_t i, j, k = 0, m = 0;
    /* nothing added is nothing to sort, and items may still be NULL,
     * which even a memcpy of 0 bytes must not be given */
    if (n && start && sorted) {
        for (i = from; i < d->count; i++)
            if (i == from || d->items[i].severity != SL_NOTE) start[k++] = i;
        for (i = 1; i < k; i++)
            for (j = i; j > 0 && diag_before(d, from, start[j], start[j - 1]); j--) {
                size_t t = start[j];
                start[j] = start[j - 1];
                start[j - 1] = t;
            }
        for (i = 0; i < k; i++)
            for (j = start[i]; j == start[i] || (j < d->count && d->items[j].severity == SL_NOTE); j++)
                sorted[m++] = d->items[j];
        if (m) memcpy(d->items + from, sorted, m * sizeof *sorted); /* items may be NULL */
    }
    mem_free(start);
    mem_free(sorted);
}

/* Frees what only loading needed: the trees and the files' text. */
static void loader_free(scn_loader *doc)
{
    size_t i;
    scn_jobs_free(doc);
    scn_tree_free(&doc->base.tree);
    for (i = 0; i < doc->nfiles; i++) js_free(&doc->files[i]);
    mem_free(doc->files);
    mem_free(doc->specs);
    mem_free(doc->spec_slots);
    mem_free(doc->text_dir);
}

/* dir as scn_file_dir gives it: "" for none, else with a trailing '/'
 * (malloc'd; NULL when out of memory). */
static char *as_dir(const char *dir)
{
    size_t n = dir ? strlen(dir) : 0;
    char *d = mem_malloc(n + 2);
    if (!d) return NULL;
    if (n) memcpy(d, dir, n);
    if (n && dir[n - 1] != '/') d[n++] = '/';
    d[n] = '\0';
    return d;
}

/* Loads the file at path, or when text is non-NULL its len bytes named
 * path, whose relative paths resolve against dir. */
static scn_doc *load(const char *path, const char *text, size_t len,
                     const char *dir, const sl_load_options *opt, sl_diag *diag)
{
    static const sl_load_options none;
    size_t before = sl_diag_errors(diag), start = diag->count;
    scn_loader doc;
    int failed;
    js_init();
    memset(&doc, 0, sizeof doc);
    if (!(doc.model = mem_calloc(1, sizeof *doc.model)) ||
        (text && !(doc.text_dir = as_dir(dir)))) {
        mem_free(doc.model);
        scn_push_oom(diag, path);
        return NULL;
    }
    doc.model->shading = -1;
    ast_init(&doc.model->assets, scn_free_asset);
    doc.model->assets.threads = !opt || opt->threads < 1       ? 1
                                : opt->threads > LIM_THREADS_MAX ? LIM_THREADS_MAX
                                                                 : opt->threads;
    failed = scn_src_load(&doc, path, text, len, &doc.base.tree, diag) ||
             load_rest(&doc, path, opt ? opt : &none, diag, before);
    loader_free(&doc);
    if (failed) {
        scn_free(doc.model);
        doc.model = NULL;
    }
    sort_diag(diag, start);
    return doc.model;
}

scn_doc *scn_load(const char *path, const sl_load_options *opt, sl_diag *diag)
{
    return load(path, NULL, 0, NULL, opt, diag);
}

scn_doc *scn_load_text(const char *name, const char *text, size_t len,
                       const char *dir, const sl_load_options *opt,
                       sl_diag *diag)
{
    return load(name, text, len, dir, opt, diag);
}
