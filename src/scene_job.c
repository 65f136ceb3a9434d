/* The jobs of a scene file: output pattern, frame range, and the render,
 * camera, ambient and set overrides, which give a job a tree of its own. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "scene_int.h"

#define COUNT(a) (sizeof(a) / sizeof(a)[0])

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
    out = malloc(n + (size_t)w + 6);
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
        if (scn_rd_int(c, f, p, "frames", 1, 1000000000, &b)) return -1;
        job->first = 1;
        job->last = b;
        return 0;
    }
    if (!cJSON_IsArray(f) || cJSON_GetArraySize(f) != 2)
        return scn_err(c, p, 0, "'frames' must be N or [first, last]");
    if (scn_rd_int(c, f->child, scn_joini(c, ep, sizeof ep, p, 0), "frames",
                   0, 1000000000, &a) ||
        scn_rd_int(c, f->child->next, scn_joini(c, ep, sizeof ep, p, 1),
                   "frames", 0, 1000000000, &b))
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
        job->output = default_output(scene, job->first, job->last);
        return job->output ? 0 : scn_err(c, path, 0, "out of memory");
    }
    scn_join(c, p, sizeof p, path, "output");
    n = strlen(out);
    if (n < 4 || (strcasecmp(out + n - 4, ".png") && strcasecmp(out + n - 4, ".exr")))
        return scn_err(c, p, 0, "'output' must end in .png or .exr");
    if (job->first != job->last && !strchr(out, '#'))
        return scn_err(c, p, 0, "'output' needs a run of '#' for the frame "
                       "number: the job has %d frames", job->last - job->first + 1);
    job->output = malloc(n + 1);
    if (!job->output) return scn_err(c, path, 0, "out of memory");
    memcpy(job->output, out, n + 1);
    return 0;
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
    if (!dst && !(dst = cJSON_AddObjectToObject(t->root, key))) return -1;
    if (!cJSON_IsObject(dst)) return 0;  /* reported with the scene's own */
    cJSON_ArrayForEach(m, src) {
        snprintf(tp, sizeof tp, "%s.%s", key, m->string);
        scn_join(c, p, sizeof p, path, tp);
        if (!(copy = cJSON_Duplicate(m, true))) return -1;
        if (scn_item(dst, m->string))
            cJSON_ReplaceItemInObjectCaseSensitive(dst, m->string, copy);
        else
            cJSON_AddItemToObject(dst, m->string, copy);
        if (scn_tree_add_origin_from(t, tp, &c->doc->base, p)) return -1;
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
    scn_origin_of(&c->doc->base, p, &org, src, sizeof src);
    if (org.kind == ORG_FILE) org.kind = ORG_MEMBER;
    for (m = set->child; m; m = m->next, k++) {
        char *val = cJSON_PrintUnformatted(m), *text;
        sl_error e;
        if (!val) return -1;
        text = malloc(strlen(m->string) + strlen(val) + 2);
        if (text) sprintf(text, "%s=%s", m->string, val);
        free(val);
        if (!text) return -1;
        org.member = k;
        if (scn_apply_set(t, text, &org, &e)) {
            scn_locate_origin(c->doc, &org, 1, &e);
            scn_push_unique(c->diag, &e);
            c->errors++;
        }
        free(text);
    }
    return 0;
}

/* Gives job a tree of its own when it overrides anything. Returns 0 or
 * -1 (out of memory). */
static int job_tree(scn_ctx *c, scn_doc *doc, const cJSON *v, const char *path,
                    scn_jobdef *job)
{
    scn_tree *t;
    job->tree = &doc->base;
    if (!scn_item(v, "render") && !scn_item(v, "camera") &&
        !scn_item(v, "ambient") && !scn_item(v, "set"))
        return 0;
    if (!(t = calloc(1, sizeof *t))) return -1;
    job->tree = t;
    t->owns_root = true;
    if (!(t->root = cJSON_Duplicate(doc->base.root, true)) ||
        scn_tree_copy_origins(t, &doc->base) ||
        merge_over(c, t, v, path, "render") || merge_over(c, t, v, path, "camera"))
        return -1;
    if (scn_item(v, "ambient")) {
        char p[256];
        cJSON *copy = cJSON_Duplicate(scn_item(v, "ambient"), true);
        if (!copy) return -1;
        if (scn_item(t->root, "ambient"))
            cJSON_ReplaceItemInObjectCaseSensitive(t->root, "ambient", copy);
        else
            cJSON_AddItemToObject(t->root, "ambient", copy);
        if (scn_tree_add_origin_from(t, "ambient", &doc->base,
                                     scn_join(c, p, sizeof p, path, "ambient")))
            return -1;
    }
    return apply_job_sets(c, t, v, path);
}

static int read_job(scn_ctx *c, scn_doc *doc, const cJSON *v, const char *path,
                    const char *scene, scn_jobdef *job)
{
    char p[256];
    job->first = job->last = 1;
    job->tree = &doc->base;
    if (!cJSON_IsObject(v)) {
        scn_err(c, path, 0, "an entry of 'jobs' must be an object");
        return 0;
    }
    scn_check_keys(c, v, path, "job", job_keys, COUNT(job_keys));
    if (scn_item(v, "scene"))
        scn_err(c, scn_join(c, p, sizeof p, path, "scene"), 1, "'scene' is for "
                "job lists (files with 'jobs' and no 'objects'), not for a scene's jobs");
    read_frames(c, v, path, job);
    read_output(c, v, path, scene, job);
    return job_tree(c, doc, v, path, job);
}

int scn_jobs_load(scn_doc *doc, const char *scene_path, sl_diag *diag)
{
    scn_ctx c;
    char p[256];
    const cJSON *jobs, *e;
    size_t n;
    memset(&c, 0, sizeof c);
    c.doc = doc;
    c.tree = &doc->base;
    c.diag = diag;
    c.no_anim = "jobs are not animated";
    jobs = scn_section(&c, doc->base.root, "jobs", false);
    n = jobs ? (size_t)cJSON_GetArraySize(jobs) : 0;
    if (n && !scn_item(doc->base.root, "objects")) {
        scn_err(&c, "jobs", 0, "job lists (files with 'jobs' and no 'objects') "
                "are not supported yet");
        return 0;
    }
    if (!(doc->jobs = calloc(n ? n : 1, sizeof *doc->jobs))) return -1;
    if (n == 0) {
        doc->njobs = 1;
        doc->jobs[0].first = doc->jobs[0].last = 1;
        doc->jobs[0].tree = &doc->base;
        doc->jobs[0].output = default_output(scene_path, 1, 1);
        return doc->jobs[0].output ? 0 : -1;
    }
    cJSON_ArrayForEach(e, jobs) {
        scn_jobdef *job = &doc->jobs[doc->njobs++];
        scn_joini(&c, p, sizeof p, "jobs", (int)doc->njobs - 1);
        if (read_job(&c, doc, e, p, scene_path, job)) return -1;
    }
    return 0;
}

void scn_jobs_free(scn_doc *doc)
{
    size_t i;
    for (i = 0; i < doc->njobs; i++) {
        free(doc->jobs[i].output);
        if (doc->jobs[i].tree != &doc->base) {
            scn_tree_free(doc->jobs[i].tree);
            free(doc->jobs[i].tree);
        }
    }
    free(doc->jobs);
}
