/* The jobs of a scene file, or of a job list: output pattern, frame
 * range, and the render, camera, ambient and set overrides, which give a
 * job a view tree of its own that shares everything they leave alone; a
 * job list's jobs name their scenes, each loaded once (their own jobs are
 * not used: the list says what to render). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "array.h"
#include "mem.h"
#include "file.h"
#include "scene_int.h"

#define COUNT(a) (sizeof(a) / sizeof(a)[0])
/* Frame numbers go up to a million: far more than anyone renders, and few
 * enough that an animated job can be checked at every frame at load. */
#define MAX_FRAME 1000000

static const char *const job_keys[] = {"scene", "output", "frames", "render",
                                       "camera", "ambient", "set"};

/* The scene's base name + ".png", in the current directory; a job of
 * several frames gets "-" and a '#' run as wide as its last frame number
 * (at least 4): the format asks for a '#' whenever there are several. */
static char *default_output(const char *scene, int first, int last)
{
    const char *base = strrchr(scene, '/'), *dot;
    char digits[16], *out;
    int w = first == last ? 0 : snprintf(digits, sizeof digits, "%d", last);
    size_t n;
    base = base ? base + 1 : scene;
    dot = strrchr(base, '.');
    n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    if (w && w < 4) w = 4;
    out = mem_malloc(n + (size_t)w + 6);
    if (out)
        sprintf(out, "%.*s%s%.*s.png", (int)n, base, w ? "-" : "", w, "##########");
    return out;
}

/* frames: N (1..N) or [first, last]. */
static int read_frames(scn_ctx *c, const cJSON *v, const char *path,
                       scn_jobdef *job)
{
    char p[256], ep[256];
    const cJSON *f = scn_item(v, "frames");
    int a, b;
    if (!f) return 0;
    scn_join(c, p, sizeof p, path, "frames");
    if (cJSON_IsNumber(f)) {
        if (scn_rd_int(c, f, p, "frames", 1, MAX_FRAME, &b)) return -1;
        job->first = 1;
        job->last = b;
        return 0;
    }
    if (!cJSON_IsArray(f) || cJSON_GetArraySize(f) != 2)
        return scn_err(c, p, 0, "'frames' must be N or [first, last]");
    if (scn_rd_int(c, f->child, scn_joini(c, ep, sizeof ep, p, 0), "frames",
                   0, MAX_FRAME, &a) ||
        scn_rd_int(c, f->child->next, scn_joini(c, ep, sizeof ep, p, 1),
                   "frames", 0, MAX_FRAME, &b))
        return -1;
    if (a > b)
        return scn_err(c, p, 0, "'frames' [%d, %d]: the first frame is after the last", a, b);
    job->first = a;
    job->last = b;
    return 0;
}

/* output: .png or .exr, with a '#' run when the job has several frames. */
static int read_output(scn_ctx *c, const cJSON *v, const char *path,
                       const char *scene, scn_jobdef *job)
{
    char p[256];
    const char *out = NULL;
    size_t n;
    if (scn_get_string(c, v, path, "output", &out)) return -1;
    if (!out) {
        job->output = scn_keep(c->loading->model, default_output(scene, job->first, job->last));
        return job->output ? 0 : scn_err(c, path, 0, "out of memory");
    }
    scn_join(c, p, sizeof p, path, "output");
    n = strlen(out);
    if (n < 4 || (strcasecmp(out + n - 4, ".png") && strcasecmp(out + n - 4, ".exr")))
        return scn_err(c, p, 0, "'output' must end in .png or .exr");
    if (job->first != job->last && !strchr(out, '#'))
        return scn_err(c, p, 0, "'output' needs a run of '#' for the frame "
                       "number: the job has %d frames", job->last - job->first + 1);
    job->output = scn_keep(c->loading->model, mem_strdup(out));
    return job->output ? 0 : scn_err(c, path, 0, "out of memory");
}

/* Puts a copy of each member of the job's section over the tree's. */
static int merge_over(scn_ctx *c, scn_tree *t, const cJSON *v, const char *path,
                      const char *key)
{
    char p[256], tp[256];
    const cJSON *src = scn_item(v, key), *m;
    cJSON *dst = scn_item(t->root, key), *copy;
    scn_join(c, p, sizeof p, path, key);
    if (!src || scn_need_object(c, src, p, key)) return 0;
    if (dst && js_own_path(t->root, key) == 0) dst = scn_item(t->root, key);
    else if (dst) return -1;
    if (!dst && !(dst = cJSON_AddObjectToObject(t->root, key))) return -1;
    if (!cJSON_IsObject(dst)) return 0;  /* reported with the scene's own */
    cJSON_ArrayForEach(m, src) {
        snprintf(tp, sizeof tp, "%s.%s", key, m->string);
        scn_join(c, p, sizeof p, path, tp);
        if (!(copy = cJSON_Duplicate(m, true)) || scn_put(dst, m->string, copy))
            return -1;
        if (scn_tree_add_origin_from(t, tp, c->tree, p)) return -1;
    }
    return 0;
}

/* The job's "set": each key an override path, each value its value.
 * What a key sets is reported at that key (or at the override that made
 * the job). */
static int apply_job_sets(scn_ctx *c, scn_tree *t, const cJSON *v,
                          const char *path)
{
    char p[256], src[512];
    const cJSON *set = scn_item(v, "set"), *m;
    scn_origin org;
    int k = 0;
    scn_join(c, p, sizeof p, path, "set");
    if (!set || scn_need_object(c, set, p, "set")) return 0;
    scn_origin_of(c->tree, p, &org, src, sizeof src);
    if (org.kind == ORG_FILE) org.kind = ORG_MEMBER;
    for (m = set->child; m; m = m->next, k++) {
        char *val = cJSON_PrintUnformatted(m), *text;
        sl_error e;
        if (!val) return -1;
        text = mem_malloc(strlen(m->string) + strlen(val) + 2);
        if (text) sprintf(text, "%s=%s", m->string, val);
        cJSON_free(val);
        if (!text) return -1;
        org.member = k;
        if (scn_apply_set(t, text, &org, &e)) {
            scn_locate_origin(c->doc, &org, 1, &e);
            scn_push_unique(c->diag, &e);
            c->errors++;
        }
        mem_free(text);
    }
    return 0;
}

/* Gives job its scene's tree, or when it overrides anything a view of
 * that tree that owns only what the overrides change. Returns 0 or -1
 * (out of memory). */
static int job_tree(scn_ctx *c, scn_scene *scene, const cJSON *v,
                    const char *path, scn_jobsrc *job)
{
    scn_tree *t;
    job->scene = scene;
    job->tree = &scene->tree;
    if (!scn_item(v, "render") && !scn_item(v, "camera") &&
        !scn_item(v, "ambient") && !scn_item(v, "set"))
        return 0;
    if (!(t = mem_calloc(1, sizeof *t))) return -1;
    job->tree = t;
    job->owns_tree = true;
    t->owns_root = true;
    t->base_file = scene->tree.base_file;
    if (!(t->root = js_view(scene->tree.root)) ||
        scn_tree_copy_origins(t, &scene->tree) ||
        merge_over(c, t, v, path, "render") || merge_over(c, t, v, path, "camera"))
        return -1;
    if (scn_item(v, "ambient")) {
        char p[256];
        cJSON *copy = cJSON_Duplicate(scn_item(v, "ambient"), true);
        if (!copy || scn_put(t->root, "ambient", copy)) return -1;
        if (scn_tree_add_origin_from(t, "ambient", c->tree,
                                     scn_join(c, p, sizeof p, path, "ambient")))
            return -1;
    }
    return apply_job_sets(c, t, v, path);
}

/* The scene of a job list's job, loaded (with opt's overrides) the first
 * time a job names it. Returns 0 with *out set, or NULL and 0 when it is
 * unusable (reported), or -1 when loading must stop. */
static int list_scene(scn_ctx *c, const char *file, const char *path,
                      const sl_load_options *opt, scn_scene **out)
{
    scn_loader *doc = c->loading;
    char *real = mem_realpath(file);
    scn_scene *sc, **a;
    size_t i;
    *out = NULL;
    if (!real) {
        int e = errno;
        char hint[512], msg[256];
        scn_err(c, path, 0, "cannot read scene '%s': %s%s", file, file_reason(e, msg, sizeof msg),
                scn_missing_hint(file, e, hint, sizeof hint));
        return 0;
    }
    for (i = 0; i < doc->nscenes; i++)
        if (strcmp(doc->scenes[i]->real, real) == 0) break;
    if (i < doc->nscenes) {
        mem_free(real);
        *out = doc->scenes[i]->usable ? doc->scenes[i] : NULL;
        return 0;
    }
    a = arr_grow(doc->scenes, &doc->capscenes, doc->nscenes + 1, sizeof *a);
    sc = a ? mem_calloc(1, sizeof *sc) : NULL;
    if (a) doc->scenes = a;
    if (!sc) {
        mem_free(real);
        return scn_err(c, path, 0, "out of memory");
    }
    sc->real = real;
    doc->scenes[doc->nscenes++] = sc;
    if (scn_src_load(doc, file, NULL, 0, &sc->tree, c->diag)) return -1;
    if (scn_is_job_list(sc->tree.root)) {
        scn_err(c, path, 0, "'%s' is a job list, not a scene", file);
        return 0;
    }
    if (scn_apply_sets(&sc->tree, opt, c->diag)) return -1;
    sc->usable = true;
    *out = sc;
    return 0;
}

/* A job list's job: its scene, frames, output and overrides. */
static int read_list_job(scn_ctx *c, const cJSON *v, const char *path,
                         const sl_load_options *opt, scn_jobdef *job,
                         scn_jobsrc *src)
{
    char p[256];
    const char *name = NULL;
    char *dir, *file;
    scn_scene *scene = NULL;
    int r = 0;
    if (scn_get_string(c, v, path, "scene", &name) || !name) {
        if (!name) scn_err(c, path, 0, "a job in a job list needs 'scene'");
        return 0;
    }
    dir = scn_file_dir(c->doc, 0); /* the job list is the file loaded */
    file = dir ? scn_path_join(dir, name) : NULL;
    mem_free(dir);
    if (!file) return scn_err(c, path, 0, "out of memory");
    r = list_scene(c, file, scn_join(c, p, sizeof p, path, "scene"), opt, &scene);
    if (r == 0) read_output(c, v, path, file, job);
    if (r == 0 && scene) r = job_tree(c, scene, v, path, src);
    mem_free(file);
    return r;
}

/* One job: frames and output, then in a scene its overrides of the
 * scene, in a job list its scene too. */
static int read_job(scn_ctx *c, const cJSON *v, const char *path,
                    const char *file, const sl_load_options *opt, bool list,
                    scn_jobdef *job, scn_jobsrc *src)
{
    char p[256];
    job->first = job->last = 1;
    src->scene = list ? NULL : &c->loading->base;
    src->tree = list ? NULL : &c->loading->base.tree;
    if (!cJSON_IsObject(v)) {
        scn_err(c, path, 0, "an entry of 'jobs' must be an object");
        return 0;
    }
    scn_check_keys(c, v, path, "job", job_keys, COUNT(job_keys));
    read_frames(c, v, path, job);
    if (list) return read_list_job(c, v, path, opt, job, src);
    if (scn_item(v, "scene"))
        scn_err(c, scn_join(c, p, sizeof p, path, "scene"), 1, "'scene' is for "
                "job lists (files with 'jobs' and no 'objects'), not for a scene's jobs");
    read_output(c, v, path, file, job);
    return job_tree(c, &c->loading->base, v, path, src);
}

bool scn_is_job_list(const cJSON *root)
{
    const cJSON *jobs = scn_item(root, "jobs");
    return cJSON_IsArray(jobs) && jobs->child && !scn_item(root, "objects");
}

int scn_jobs_load(scn_loader *doc, const char *path, const sl_load_options *opt,
                  sl_diag *diag)
{
    static const char *const list_keys[] = {"scanlit", "jobs"};
    scn_doc *model = doc->model;
    scn_ctx c;
    char p[256];
    const cJSON *jobs, *e;
    bool list = scn_is_job_list(doc->base.tree.root);
    size_t n;
    memset(&c, 0, sizeof c);
    c.doc = c.loading = doc;
    c.tree = &doc->base.tree;
    c.diag = diag;
    c.no_anim = "jobs are not animated";
    if (list) {
        scn_check_keys(&c, doc->base.tree.root, "", "job list", list_keys, 2);
        scn_check_version(&c, doc->base.tree.root);
    }
    jobs = scn_section(&c, doc->base.tree.root, "jobs", false);
    n = jobs ? (size_t)cJSON_GetArraySize(jobs) : 0;
    if (!(model->jobs = mem_calloc(n ? n : 1, sizeof *model->jobs)) ||
        !(doc->jobs = mem_calloc(n ? n : 1, sizeof *doc->jobs)))
        goto oom;
    if (n == 0) {
        model->njobs = 1;
        model->jobs[0].first = model->jobs[0].last = 1;
        doc->jobs[0].scene = &doc->base;
        doc->jobs[0].tree = &doc->base.tree;
        model->jobs[0].output = scn_keep(model, default_output(path, 1, 1));
        return model->jobs[0].output ? 0 : -1;
    }
    cJSON_ArrayForEach(e, jobs) {
        size_t i = model->njobs++;
        scn_joini(&c, p, sizeof p, "jobs", (int)i);
        if (read_job(&c, e, p, path, opt, list, &model->jobs[i], &doc->jobs[i])) return -1;
    }
    return 0;
oom:
    scn_err(&c, "", 0, "out of memory");
    return -1;
}

void scn_jobs_free(scn_loader *doc)
{
    size_t i;
    for (i = 0; doc->jobs && i < doc->model->njobs; i++)
        if (doc->jobs[i].owns_tree) {
            scn_tree_free(doc->jobs[i].tree);
            mem_free(doc->jobs[i].tree);
        }
    mem_free(doc->jobs);
    doc->jobs = NULL;
    for (i = 0; i < doc->nscenes; i++) {
        scn_tree_free(&doc->scenes[i]->tree);
        mem_free(doc->scenes[i]->real);
        mem_free(doc->scenes[i]);
    }
    mem_free(doc->scenes);
    doc->scenes = NULL;
}
