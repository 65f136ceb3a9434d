/* Typed values of a scene tree: numbers, colours, vectors (maybe
 * animated: read into curves), integers, flags, strings, enums and key
 * checks. Each reader validates and compiles in one pass. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "image.h"
#include "mem.h"
#include "scene_int.h"

const scn_kind SCN_NUMBER = {1, false, "a number", false};
const scn_kind SCN_COLOUR = {3, true, "a colour: a number, [r, g, b] or \"#rrggbb\"", true};
const scn_kind SCN_VEC3 = {3, false, "a vec3: [x, y, z]", false};
const scn_kind SCN_SCALE = {3, true, "a number or [x, y, z]", false};

static const char *const anim_keys[] = {"keys", "ease"};
static const char *const eases[] = {"linear", "smooth"};

cJSON *scn_item(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

int scn_put(cJSON *obj, const char *key, cJSON *item)
{
    cJSON *old = scn_item(obj, key);
    if (!cJSON_AddItemToObject(obj, key, item)) {
        cJSON_Delete(item);
        return -1;
    }
    if (old) cJSON_Delete(cJSON_DetachItemViaPointer(obj, old));
    return 0;
}

const char *scn_join(const scn_ctx *c, char *buf, size_t size,
                     const char *path, const char *key)
{
    if (!c->diag) buf[0] = '\0';
    else if (!path[0]) snprintf(buf, size, "%s", key);
    else snprintf(buf, size, "%s.%s", path, key);
    return buf;
}

const char *scn_joini(const scn_ctx *c, char *buf, size_t size,
                      const char *path, int index)
{
    char key[16];
    snprintf(key, sizeof key, "%d", index);
    return scn_join(c, buf, size, path, key);
}

const char *scn_fmt_num(char buf[32], double v)
{
    if (v == floor(v) && fabs(v) < 1e15) snprintf(buf, 32, "%.0f", v);
    else snprintf(buf, 32, "%g", v);
    return buf;
}

bool scn_is_float(const cJSON *v)
{
    return cJSON_IsNumber(v) && fabs(v->valuedouble) <= FLT_MAX;
}

const char *scn_fmt_list(char *buf, size_t size, const char *const *names,
                         size_t n)
{
    size_t i, len = 0;
    buf[0] = '\0';
    for (i = 0; i < n && len < size; i++) {
        const char *sep = i == 0 ? "" : i + 1 == n ? " or " : ", ";
        int w = snprintf(buf + len, size - len, "%s%s", sep, names[i]);
        if (w < 0) break;
        len += (size_t)w;
    }
    return buf;
}

/* A string is quoted up to about this many bytes, then cut with "...". */
#define DESCRIBE_STRING 20
/* A name (a key, an enum's value) is shown up to about this many bytes. */
#define NAME_SHOWN 40

const char *scn_shorten(char *buf, size_t size, const char *s, size_t keep)
{
    size_t n = 0;
    char *q;
    /* cut at a character boundary */
    while (s[n] && (n < keep || ((unsigned char)s[n] & 0xC0) == 0x80)) n++;
    snprintf(buf, size, "%.*s%s", (int)n, s, s[n] ? "..." : "");
    /* a control character would break the message's line */
    for (q = buf; *q; q++)
        if ((unsigned char)*q < ' ') *q = ' ';
    return buf;
}

const char *scn_describe(char *buf, const cJSON *v)
{
    char ns[32], cut[DESCRIBE_STRING + 8];
    int size = cJSON_GetArraySize(v);
    if (cJSON_IsString(v)) {
        snprintf(buf, SCN_DESCRIBE, "the string \"%s\"",
                 scn_shorten(cut, sizeof cut, v->valuestring, DESCRIBE_STRING));
        return buf;
    }
    if (cJSON_IsNumber(v)) snprintf(buf, SCN_DESCRIBE, "%s", scn_fmt_num(ns, v->valuedouble));
    else if (cJSON_IsArray(v) && size == 0) snprintf(buf, SCN_DESCRIBE, "an empty array");
    else if (cJSON_IsArray(v))
        snprintf(buf, SCN_DESCRIBE, "an array of %d value%s", size, size == 1 ? "" : "s");
    else if (cJSON_IsObject(v)) snprintf(buf, SCN_DESCRIBE, "an object");
    else snprintf(buf, SCN_DESCRIBE, "%s", cJSON_IsTrue(v) ? "true" : cJSON_IsFalse(v) ? "false" : "null");
    return buf;
}

/* The range as words: "1..16384", "> 0 and < 180", ">= 0". */
static const char *fmt_range(char *buf, size_t size, const scn_range *r)
{
    char lo[32], hi[32];
    int has_lo = isfinite(r->lo), has_hi = isfinite(r->hi);
    scn_fmt_num(lo, r->lo);
    scn_fmt_num(hi, r->hi);
    if (has_lo && has_hi && !r->open) snprintf(buf, size, "%s..%s", lo, hi);
    else if (has_lo && has_hi)
        snprintf(buf, size, "%s %s and %s %s", r->open & 1 ? ">" : ">=", lo,
                 r->open & 2 ? "<" : "<=", hi);
    else if (has_lo) snprintf(buf, size, "%s %s", r->open & 1 ? ">" : ">=", lo);
    else snprintf(buf, size, "%s %s", r->open & 2 ? "<" : "<=", hi);
    return buf;
}

/* Whether v is within r (NULL: anything). */
static bool in_range(const scn_range *r, double v)
{
    if (!r) return true;
    if (r->open & 1 ? v <= r->lo : v < r->lo) return false;
    return r->open & 2 ? v < r->hi : v <= r->hi;
}

/* One finite number in range into *out; the message says `values` for a
 * component of a vector. */
static int rd_number(scn_ctx *c, const cJSON *v, const char *path,
                     const char *name, const scn_range *r, bool component,
                     float *out)
{
    char rs[96], ns[32];
    if (!isfinite(v->valuedouble))
        return scn_err(c, path, 0, "'%s' must be a finite number, not %s", name,
                       scn_fmt_num(ns, v->valuedouble));
    if (!scn_is_float(v))
        return scn_err(c, path, 0, "'%s'%s must be at most %g in size, not %s", name,
                       component ? " values" : "", FLT_MAX, scn_fmt_num(ns, v->valuedouble));
    if (!in_range(r, v->valuedouble))
        return scn_err(c, path, 0, "'%s'%s must be %s, not %s", name,
                       component ? " values" : "", fmt_range(rs, sizeof rs, r),
                       scn_fmt_num(ns, v->valuedouble));
    *out = (float)v->valuedouble;
    return 0;
}

/* "#rrggbb" or "#rgb" (hex digits in either case), each digit of the
 * short form standing for two, as sRGB: the linear colour into rgb.
 * Returns 0, or -1 when s is neither. */
static int rd_hex(const char *s, float *rgb)
{
    size_t n = strlen(s), w = n == 4 ? 1 : 2, i;
    if (s[0] != '#' || (n != 4 && n != 7) || strspn(s + 1, "0123456789abcdefABCDEF") != n - 1)
        return -1;
    for (i = 0; i < 3; i++) {
        char digits[3] = {0};
        unsigned long v;
        memcpy(digits, s + 1 + i * w, w);
        v = strtoul(digits, NULL, 16) * (w == 1 ? 17 : 1);
        rgb[i] = img_srgb_decode((float)v / 255.0f);
    }
    return 0;
}

/* A value of kind k that is not animated. */
static int rd_plain(scn_ctx *c, const cJSON *v, const char *path,
                    const char *name, const scn_kind *k, const scn_range *r,
                    float *out)
{
    char what[SCN_DESCRIBE];
    float tmp[4];
    int i = 0, bad = 0;
    const cJSON *e;
    if (cJSON_IsNumber(v) && (k->n == 1 || k->splat)) {
        if (rd_number(c, v, path, name, r, k->n > 1, &tmp[0])) return -1;
        for (i = 1; i < k->n; i++) tmp[i] = tmp[0];
    } else if (k->hex && cJSON_IsString(v) && rd_hex(v->valuestring, tmp) == 0) {
        /* a colour has no range to check */
    } else if (k->n > 1 && cJSON_IsArray(v) && cJSON_GetArraySize(v) == k->n) {
        cJSON_ArrayForEach(e, v) {
            if (!cJSON_IsNumber(e))
                return scn_err(c, path, 0, "'%s' must be %s; entry %d is %s", name, k->what,
                               i, scn_describe(what, e));
            bad |= rd_number(c, e, path, name, r, true, &tmp[i++]);
        }
        if (bad) return -1;
    } else {
        return scn_err(c, path, 0, "'%s' must be %s, not %s", name, k->what,
                       scn_describe(what, v));
    }
    memcpy(out, tmp, (size_t)k->n * sizeof *out);
    return 0;
}

/* One key [frame, value] of an animation into *frame and val. */
static int rd_key(scn_ctx *c, const cJSON *key, const char *path,
                  const char *name, const scn_kind *k, const scn_range *r,
                  double *frame, float *val)
{
    char vp[256], what[SCN_DESCRIBE];
    const cJSON *f = cJSON_GetArrayItem(key, 0);
    if (!cJSON_IsArray(key) || cJSON_GetArraySize(key) != 2 ||
        !cJSON_IsNumber(f) || !isfinite(f->valuedouble))
        return scn_err(c, path, 0, "an animation key must be [frame, value], not %s",
                       scn_describe(what, key));
    *frame = f->valuedouble;
    return rd_plain(c, key->child->next, scn_joini(c, vp, sizeof vp, path, 1),
                    name, k, r, val);
}

/* A curve of nkeys keys of n numbers in one block, kept by the model
 * being loaded; NULL when out of memory. */
static scn_curve *new_curve(scn_ctx *c, int n, size_t nkeys)
{
    size_t fb = nkeys * sizeof(double), vb = nkeys * (size_t)n * sizeof(float);
    scn_curve *cv = scn_keep(c->loading->model, mem_malloc(sizeof *cv + fb + vb));
    if (!cv) return NULL;
    cv->n = n;
    cv->nkeys = 0;
    cv->frames = (double *)(void *)(cv + 1);
    cv->values = (float *)(void *)(cv->frames + nkeys);
    return cv;
}

/* Reads the keys of an animation into cv (NULL: check only). */
static int rd_keys(scn_ctx *c, const cJSON *keys, const char *kp,
                   const char *name, const scn_kind *k, const scn_range *r,
                   scn_curve *cv, float *first)
{
    char ip[256], fs[32], ps[32];
    const cJSON *key;
    float cur[4];
    double kf = 0.0, pf = 0.0;
    int i = 0, bad = 0, have = 0;
    for (key = keys->child; key; key = key->next, i++) {
        scn_joini(c, ip, sizeof ip, kp, i);
        if (rd_key(c, key, ip, name, k, r, &kf, cur)) { bad = 1; continue; }
        if (have && kf <= pf) {
            bad |= scn_err(c, ip, 0, "animation keys must be in increasing "
                           "frame order (frame %s after %s)",
                           scn_fmt_num(fs, kf), scn_fmt_num(ps, pf));
            continue;
        }
        if (!have) memcpy(first, cur, (size_t)k->n * sizeof *cur);
        if (cv) {
            cv->frames[cv->nkeys] = kf;
            memcpy(cv->values + cv->nkeys++ * (size_t)k->n, cur,
                   (size_t)k->n * sizeof *cur);
        }
        pf = kf;
        have = 1;
    }
    return bad || !have ? -1 : 0;
}

/* {"keys": [[frame, value], ...], "ease": ...} into a curve. */
static int rd_anim(scn_ctx *c, const cJSON *v, const char *path,
                   const char *name, const scn_kind *k, const scn_range *r,
                   scn_value *out)
{
    char kp[256], what[SCN_DESCRIBE];
    const cJSON *keys = scn_item(v, "keys");
    scn_curve *cv = NULL;
    scn_value res;
    int how = 0, bad = 0;
    if (c->no_anim)
        return scn_err(c, path, 0, "'%s' cannot be animated (%s)", name,
                       c->no_anim);
    c->animated++;
    bad |= scn_check_keys(c, v, path, "animation", anim_keys, 2) != 0;
    bad |= scn_get_enum(c, v, path, "ease", "ease", eases, 2, &how);
    scn_join(c, kp, sizeof kp, path, "keys");
    if (!keys) return scn_err(c, path, 0, "an animation needs 'keys'");
    if (!cJSON_IsArray(keys) || !keys->child)
        return scn_err(c, kp, 0, "'keys' must be a non-empty array of [frame, value], not %s",
                       scn_describe(what, keys));
    if (c->loading &&
        !(cv = new_curve(c, k->n, (size_t)cJSON_GetArraySize(keys))))
        return scn_err(c, path, 0, "out of memory");
    memset(&res, 0, sizeof res);
    if (rd_keys(c, keys, kp, name, k, r, cv, res.v) || bad) return -1;
    if (cv) cv->ease = how;
    res.curve = cv;
    *out = res;
    return 0;
}

int scn_rd_value(scn_ctx *c, const cJSON *v, const char *path,
                 const char *name, const scn_kind *k, const scn_range *r,
                 scn_value *out)
{
    scn_value res;
    if (cJSON_IsObject(v)) return rd_anim(c, v, path, name, k, r, out);
    memset(&res, 0, sizeof res);
    if (rd_plain(c, v, path, name, k, r, res.v)) return -1;
    *out = res;
    return 0;
}

int scn_get_value(scn_ctx *c, const cJSON *obj, const char *path,
                  const char *key, const scn_kind *k, const scn_range *r,
                  scn_value *out)
{
    char p[256];
    const cJSON *v = scn_item(obj, key);
    if (!v) return 0;
    return scn_rd_value(c, v, scn_join(c, p, sizeof p, path, key), key, k, r,
                        out);
}

int scn_get_num(scn_ctx *c, const cJSON *obj, const char *path,
                const char *key, const scn_range *r, scn_value *out)
{
    return scn_get_value(c, obj, path, key, &SCN_NUMBER, r, out);
}

int scn_get_const(scn_ctx *c, const cJSON *obj, const char *path,
                  const char *key, const scn_kind *k, const scn_range *r,
                  float *out)
{
    scn_value v;
    if (!scn_item(obj, key)) return 0;
    if (scn_get_value(c, obj, path, key, k, r, &v)) return -1;
    memcpy(out, v.v, (size_t)k->n * sizeof *out);
    return 0;
}

/* An animation where only a plain value may be: -1 (reported) or 0. */
static int animated_here(scn_ctx *c, const cJSON *v, const char *path,
                         const char *name)
{
    if (!cJSON_IsObject(v) || !scn_item(v, "keys")) return 0;
    if (c->no_anim)
        return scn_err(c, path, 0, "'%s' cannot be animated (%s)", name, c->no_anim);
    return scn_err(c, path, 0, "'%s' cannot be animated", name);
}

int scn_rd_int(scn_ctx *c, const cJSON *v, const char *path, const char *name,
               int lo, int hi, int *out)
{
    char ns[32], what[SCN_DESCRIBE];
    double d = v->valuedouble;
    if (animated_here(c, v, path, name)) return -1;
    if (!cJSON_IsNumber(v) || !isfinite(d) || d != floor(d))
        return scn_err(c, path, 0, "'%s' must be an integer, not %s", name,
                       scn_describe(what, v));
    if (d < lo || d > hi)
        return scn_err(c, path, 0, "'%s' must be %d..%d, not %s", name, lo, hi,
                       scn_fmt_num(ns, d));
    *out = (int)d;
    return 0;
}

int scn_get_int(scn_ctx *c, const cJSON *obj, const char *path,
                const char *key, int lo, int hi, int *out)
{
    char p[256];
    const cJSON *v = scn_item(obj, key);
    if (!v) return 0;
    return scn_rd_int(c, v, scn_join(c, p, sizeof p, path, key), key, lo, hi,
                      out);
}

int scn_get_bool(scn_ctx *c, const cJSON *obj, const char *path,
                 const char *key, bool *out)
{
    char p[256], what[SCN_DESCRIBE];
    const cJSON *v = scn_item(obj, key);
    if (!v) return 0;
    scn_join(c, p, sizeof p, path, key);
    if (animated_here(c, v, p, key)) return -1;
    if (!cJSON_IsBool(v))
        return scn_err(c, p, 0, "'%s' must be true or false, not %s", key,
                       scn_describe(what, v));
    *out = cJSON_IsTrue(v);
    return 0;
}

int scn_get_string(scn_ctx *c, const cJSON *obj, const char *path,
                   const char *key, const char **out)
{
    char p[256], what[SCN_DESCRIBE];
    const cJSON *v = scn_item(obj, key);
    if (!v) return 0;
    if (!cJSON_IsString(v))
        return scn_err(c, scn_join(c, p, sizeof p, path, key), 0,
                       "'%s' must be a string, not %s", key, scn_describe(what, v));
    *out = v->valuestring;
    return 0;
}

int scn_rd_enum(scn_ctx *c, const cJSON *v, const char *path,
                const char *name, const char *noun, const char *const *names,
                size_t n, int *out)
{
    char list[256], what[SCN_DESCRIBE], shown[NAME_SHOWN + 8];
    const char *near;
    size_t i;
    if (animated_here(c, v, path, name)) return -1;
    if (!cJSON_IsString(v))
        return scn_err(c, path, 0, "'%s' must be a string: %s, not %s", name,
                       scn_fmt_list(list, sizeof list, names, n), scn_describe(what, v));
    for (i = 0; i < n; i++)
        if (strcmp(v->valuestring, names[i]) == 0) {
            *out = (int)i;
            return 0;
        }
    near = js_suggest(v->valuestring, names, n);
    scn_fmt_list(list, sizeof list, names, n);
    scn_shorten(shown, sizeof shown, v->valuestring, NAME_SHOWN);
    if (near)
        return scn_err(c, path, 0, "unknown %s '%s' (did you mean '%s'?); "
                       "expected %s", noun, shown, near, list);
    return scn_err(c, path, 0, "unknown %s '%s'; expected %s", noun, shown, list);
}

int scn_get_enum(scn_ctx *c, const cJSON *obj, const char *path,
                 const char *key, const char *noun, const char *const *names,
                 size_t n, int *out)
{
    char p[256];
    const cJSON *v = scn_item(obj, key);
    if (!v) return 0;
    return scn_rd_enum(c, v, scn_join(c, p, sizeof p, path, key), key, noun,
                       names, n, out);
}

int scn_check_keys(scn_ctx *c, const cJSON *obj, const char *path,
                   const char *noun, const char *const *keys, size_t n)
{
    char p[256], shown[NAME_SHOWN + 8];
    const cJSON *m;
    int unknown = 0;
    size_t i;
    if (!c->diag) return 0;
    cJSON_ArrayForEach(m, obj) {
        const char *near;
        for (i = 0; i < n && strcmp(m->string, keys[i]) != 0; i++) continue;
        if (i < n) continue;
        unknown++;
        scn_join(c, p, sizeof p, path, m->string);
        near = js_suggest(m->string, keys, n);
        scn_shorten(shown, sizeof shown, m->string, NAME_SHOWN);
        if (near)
            scn_err(c, p, 1, "unknown key '%s' in %s (did you mean '%s'?)", shown, noun, near);
        else
            scn_err(c, p, 1, "unknown key '%s' in %s", shown, noun);
    }
    return unknown;
}

int scn_need_object(scn_ctx *c, const cJSON *v, const char *path,
                    const char *name)
{
    char what[SCN_DESCRIBE];
    if (cJSON_IsObject(v)) return 0;
    return scn_err(c, path, 0, "'%s' must be an object, not %s", name, scn_describe(what, v));
}
