/* Where the values of a scene tree came from, and messages placed there:
 * includes move subtrees between files, overrides put values in that no
 * file holds, so a tree path is mapped back to a file position (or to the
 * override's text) only when a message needs it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "mem.h"
#include "scene_int.h"

/* A malloc'd copy of s, or NULL. */
static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = mem_malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* Whether path is pre or lies below it. */
static bool under(const char *pre, const char *path)
{
    size_t n = strlen(pre);
    if (n == 0) return true;
    return strncmp(pre, path, n) == 0 && (path[n] == '\0' || path[n] == '.');
}

/* Adds an origin entry (copies both strings). Returns 0, or -1 when out
 * of memory leaving t as it was. */
int scn_tree_add_origin(scn_tree *t, const char *tree_path, scn_org_kind kind,
                        size_t file, const char *src, int member)
{
    scn_origin o, *a = arr_grow(t->org, &t->caporg, t->norg + 1, sizeof *a);
    if (!a) return -1;
    t->org = a;
    o.tree = dup_str(tree_path);
    o.src = dup_str(src);
    if (!o.tree || !o.src) goto fail;
    o.kind = kind;
    o.file = file;
    o.member = member;
    t->org[t->norg++] = o;
    return 0;
fail:
    mem_free(o.tree);
    mem_free(o.src);
    return -1;
}

/* Copies src's origins after dst's. Returns 0 or -1 (out of memory). */
int scn_tree_copy_origins(scn_tree *dst, const scn_tree *src)
{
    size_t i;
    for (i = 0; i < src->norg; i++) {
        const scn_origin *o = &src->org[i];
        if (scn_tree_add_origin(dst, o->tree, o->kind, o->file, o->src,
                                o->member))
            return -1;
    }
    return 0;
}

/* Frees the origins, and the root when the tree owns it. */
void scn_tree_free(scn_tree *t)
{
    size_t i;
    for (i = 0; i < t->norg; i++) {
        mem_free(t->org[i].tree);
        mem_free(t->org[i].src);
    }
    mem_free(t->org);
    if (t->owns_root) cJSON_Delete(t->root);
    memset(t, 0, sizeof *t);
}

/* The entry covering path: the longest prefix, the later of equals (an
 * override comes after what it overrides). NULL: the tree's own file, at
 * the same path. */
static const scn_origin *find_origin(const scn_tree *t, const char *path)
{
    const scn_origin *best = NULL;
    size_t i, len = 0;
    for (i = 0; i < t->norg; i++) {
        size_t n = strlen(t->org[i].tree);
        if (under(t->org[i].tree, path) && (!best || n >= len)) {
            best = &t->org[i];
            len = n;
        }
    }
    return best;
}

int scn_origin_of(const scn_tree *t, const char *path, scn_origin *out,
                  char *buf, size_t size)
{
    const scn_origin *o = find_origin(t, path);
    const char *rest = o ? path + strlen(o->tree) : "";
    memset(out, 0, sizeof *out);
    out->src = buf;
    if (!o) {
        out->file = t->base_file;
        snprintf(buf, size, "%s", path);
        return 1;
    }
    out->kind = o->kind;
    out->file = o->file;
    out->member = o->member;
    if (o->kind != ORG_FILE) snprintf(buf, size, "%s", o->src);
    else if (!o->src[0]) snprintf(buf, size, "%s", rest + (rest[0] == '.'));
    else snprintf(buf, size, "%s%s", o->src, rest);
    return !rest[0];
}

int scn_tree_add_origin_from(scn_tree *t, const char *tree_path,
                             const scn_tree *from, const char *from_path)
{
    char buf[512];
    scn_origin o;
    scn_origin_of(from, from_path, &o, buf, sizeof buf);
    return scn_tree_add_origin(t, tree_path, o.kind, o.file, o.src, o.member);
}

void scn_locate_origin(const scn_loader *doc, const scn_origin *o, int want_key,
                       sl_error *e)
{
    const js_doc *d = &doc->files[o->file];
    if (o->kind == ORG_SET) {
        snprintf(e->file, sizeof e->file, "%s", o->src);
        e->line = e->column = 0;
        return;
    }
    snprintf(e->file, sizeof e->file, "%s", d->file);
    if (o->kind == ORG_MEMBER &&
        js_locate_member(d, o->src, o->member, want_key, &e->line, &e->column) == 0)
        return;
    js_locate(d, o->src, o->kind == ORG_FILE && want_key, &e->line, &e->column);
}

/* Fills e's file, line and column for the value at tree path; below a
 * job's set key, at that key's value. */
static void locate(const scn_loader *doc, const scn_tree *t, const char *path,
                   int want_key, sl_error *e)
{
    char buf[512];
    scn_origin o;
    int exact = scn_origin_of(t, path, &o, buf, sizeof buf);
    scn_locate_origin(doc, &o, want_key && (exact || o.kind != ORG_MEMBER), e);
}

int scn_push_oom(sl_diag *d, const char *file)
{
    sl_error e;
    err_set(&e, file, 0, 0, NULL, "out of memory");
    err_push(d, &e);
    return -1;
}

int scn_push_unique(sl_diag *d, const sl_error *e)
{
    size_t i;
    for (i = 0; i < d->count; i++) {
        const sl_error *o = &d->items[i];
        if (o->severity == e->severity && o->line == e->line &&
            o->column == e->column && strcmp(o->file, e->file) == 0 &&
            strcmp(o->message, e->message) == 0)
            return 0;
    }
    return err_push(d, e);
}

/* Formats the message and pushes it, placed where path came from. */
static void report(scn_ctx *c, int severity, const char *path, int want_key,
                   const char *fmt, va_list ap)
{
    sl_error e;
    char msg[sizeof e.message];
    vsnprintf(msg, sizeof msg, fmt, ap);
    err_set(&e, NULL, 0, 0, path, "%s", msg);
    e.severity = severity;
    locate(c->doc, c->tree, path, want_key, &e);
    scn_push_unique(c->diag, &e);
}

void scn_place(scn_ctx *c, const char *path, sl_error *out, const char *fmt, ...)
{
    va_list ap;
    char msg[sizeof out->message];
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    err_set(out, NULL, 0, 0, path, "%s", msg);
    locate(c->doc, c->tree, path, 0, out);
}

int scn_err(scn_ctx *c, const char *path, int want_key, const char *fmt, ...)
{
    va_list ap;
    c->errors++;
    if (!c->diag) return -1;
    va_start(ap, fmt);
    report(c, SL_ERROR, path, want_key, fmt, ap);
    va_end(ap);
    return -1;
}

void scn_warn(scn_ctx *c, const char *path, int want_key, const char *fmt, ...)
{
    va_list ap;
    if (!c->diag) return;
    va_start(ap, fmt);
    report(c, SL_WARNING, path, want_key, fmt, ap);
    va_end(ap);
}

void scn_note(scn_ctx *c, const char *path, const char *fmt, ...)
{
    va_list ap;
    if (!c->diag) return;
    va_start(ap, fmt);
    report(c, SL_NOTE, path, 0, fmt, ap);
    va_end(ap);
}

/* ---- overrides ---- */

/* Drops the origins at or below path: the override replaced them. */
static void drop_origins(scn_tree *t, const char *path)
{
    size_t i, j = 0;
    for (i = 0; i < t->norg; i++) {
        if (under(path, t->org[i].tree)) {
            mem_free(t->org[i].tree);
            mem_free(t->org[i].src);
        } else {
            t->org[j++] = t->org[i];
        }
    }
    t->norg = j;
}

int scn_apply_set(scn_tree *t, const char *assignment, const scn_origin *org,
                  sl_error *err)
{
    char path[256];
    js_resolve_path(t->root, assignment, path, sizeof path);
    /* Includes are merged before overrides apply: a new list would be
     * silently ignored. */
    if (strcmp(path, "include") == 0 || strncmp(path, "include.", 8) == 0)
        return err_set(err, NULL, 0, 0, "include", "'include' cannot be "
                       "overridden: files are included before overrides apply");
    /* A job's view tree owns what the override changes first. */
    if (js_own_path(t->root, path))
        return err_set(err, NULL, 0, 0, NULL, "out of memory");
    if (js_set(t->root, assignment, err)) return -1;
    drop_origins(t, path);
    if (scn_tree_add_origin(t, path, org->kind, org->file, org->src, org->member))
        return err_set(err, NULL, 0, 0, NULL, "out of memory");
    return 0;
}

int scn_apply_sets(scn_tree *t, const sl_load_options *opt, sl_diag *diag)
{
    char text[1024];
    scn_origin org = {NULL, ORG_SET, 0, text, 0};
    sl_error e;
    size_t i;
    for (i = 0; i < opt->nsets; i++) {
        if (opt->set_names && opt->set_names[i])
            snprintf(text, sizeof text, "%s", opt->set_names[i]);
        else
            snprintf(text, sizeof text, "--set %s", opt->sets[i]);
        if (scn_apply_set(t, opt->sets[i], &org, &e)) {
            snprintf(e.file, sizeof e.file, "%s", text);
            err_push(diag, &e);
            return -1;
        }
    }
    return 0;
}
