/* JSON documents with positions (js_): reading, comments, positions and
 * did-you-mean. cJSON builds the tree; json_syntax.c explains text that is
 * not JSON and json_set.c applies overrides. */
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "file.h"
#include "json.h"
#include "json_text.h"
#include "mem.h"

/* ---- scanning helpers (declared in json_text.h) ---- */

/* Escapes are skipped, not checked (see json_text.h). */
size_t js_closing_quote(const char *t, size_t len, size_t i)
{
    for (i++; i < len; i++) {
        if (t[i] == '\\') i++;
        else if (t[i] == '"') return i;
    }
    return len;
}

/* Skips the value starting at t[i] in valid JSON; returns the offset after
 * it. Always advances, so it terminates on any text. */
static size_t skip_value(const char *t, size_t len, size_t i)
{
    size_t depth = 0;
    while (i < len) {
        char c = t[i];
        if (c == '{' || c == '[') depth++;
        else if (c == '}' || c == ']') depth--;
        if (c == '"') i = js_closing_quote(t, len, i) + 1;
        else if (js_is_delim((unsigned char)c)) i++;
        else i = js_skip_word(t, len, i);
        if (depth == 0) break;
    }
    return i;
}

/* Value of the four hex digits at t[i], or -1. */
static long hex4(const char *t, size_t len, size_t i)
{
    long v = 0;
    size_t k;
    if (len < 4 || i > len - 4) return -1;
    for (k = 0; k < 4; k++) {
        char c = t[i + k];
        int d = c >= '0' && c <= '9'   ? c - '0'
                : c >= 'a' && c <= 'f' ? c - 'a' + 10
                : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                       : -1;
        if (d < 0) return -1;
        v = v * 16 + d;
    }
    return v;
}

/* Writes code point cp (valid, nonzero) as UTF-8; returns its length. */
static size_t utf8_encode(long cp, char *out)
{
    if (cp < 0x80) {
        out[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        out[0] = (char)(0xC0 | cp >> 6);
        out[1] = (char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | cp >> 12);
        out[1] = (char)(0x80 | (cp >> 6 & 0x3F));
        out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | cp >> 18);
    out[1] = (char)(0x80 | (cp >> 12 & 0x3F));
    out[2] = (char)(0x80 | (cp >> 6 & 0x3F));
    out[3] = (char)(0x80 | (cp & 0x3F));
    return 4;
}

/* See json_text.h. A high surrogate takes the low one after it along. */
size_t js_decode_escape(const char *t, size_t len, size_t *i, char *out)
{
    static const char from[] = "\"\\/bfnrt", to[] = "\"\\/\b\f\n\r\t";
    const char *e = *i + 1 < len && t[*i + 1] ? strchr(from, t[*i + 1]) : NULL;
    long cp, lo = -1;
    if (e) {
        *out = to[e - from];
        *i += 2;
        return 1;
    }
    if (*i + 1 >= len || t[*i + 1] != 'u') return 0;
    cp = hex4(t, len, *i + 2);
    if (cp <= 0 || (cp >= 0xDC00 && cp <= 0xDFFF)) return 0;
    if (cp >= 0xD800 && cp <= 0xDBFF) {
        if (*i + 7 < len && t[*i + 6] == '\\' && t[*i + 7] == 'u')
            lo = hex4(t, len, *i + 8);
        if (lo < 0xDC00 || lo > 0xDFFF) return 0;
        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
        *i += 6;
    }
    *i += 6;
    return utf8_encode(cp, out);
}

/* Offset of the first byte that has no place in UTF-8 text (a NUL, or the
 * start of an invalid, overlong or truncated sequence), or len. */
static size_t find_binary(const unsigned char *t, size_t len)
{
    static const unsigned long min[4] = {0, 0x80, 0x800, 0x10000};
    size_t i = 0, n, k;
    while (i < len) {
        unsigned long c = t[i], cp;
        if (c == 0) return i;
        if (c < 0x80) {
            i++;
            continue;
        }
        /* n: the continuation bytes the lead byte announces */
        n = c >= 0xC2 && c <= 0xDF ? 1 : (c & 0xF0) == 0xE0 ? 2 : c >= 0xF0 && c <= 0xF4 ? 3 : 0;
        if (n == 0 || len - i <= n) return i;
        cp = c & (0x3Fu >> n);
        for (k = 1; k <= n; k++) {
            if (!js_is_cont(t[i + k])) return i;
            cp = cp << 6 | (t[i + k] & 0x3F);
        }
        if (cp < min[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
            return i;
        i += n + 1;
    }
    return len;
}

/* See json_text.h. */
int js_parse_index(const char *s, size_t n, size_t *index)
{
    size_t i, v = 0;
    if (n == 0 || n > 9) return 0;
    for (i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') return 0;
        v = v * 10 + (size_t)(s[i] - '0');
    }
    *index = v;
    return 1;
}

/* ---- comments and positions ---- */

/* A comment byte becomes a space, except that newlines stay (lines keep
 * their numbers) and the continuation bytes of a multi-byte character
 * become '\r', which is JSON whitespace but no column, so that a column
 * after a block comment still counts characters of the original. */
static void blank(char *t, size_t from, size_t to)
{
    for (; from < to; from++) {
        if (js_is_cont((unsigned char)t[from])) t[from] = '\r';
        else if (t[from] != '\n' && t[from] != '\r') t[from] = ' ';
    }
}

/* Strings are stepped over whole, so comment marks inside one are text. */
size_t js_blank_comments(char *text, size_t len)
{
    size_t i = 0, j;
    while (i < len) {
        if (text[i] == '"') {
            i = js_closing_quote(text, len, i) + 1;
        } else if (text[i] == '/' && i + 1 < len && text[i + 1] == '/') {
            for (j = i; j < len && text[j] != '\n'; j++) continue;
            blank(text, i, j);
            i = j;
        } else if (text[i] == '/' && i + 1 < len && text[i + 1] == '*') {
            for (j = i + 2; j + 1 < len; j++)
                if (text[j] == '*' && text[j + 1] == '/') break;
            if (j + 1 >= len) return i + 1;
            blank(text, i, j + 2);
            i = j + 2;
        } else {
            i++;
        }
    }
    return 0;
}

/* Columns count characters, not bytes; a '\r' is no column (see
 * blank). */
void js_text_line_col(const char *t, size_t len, size_t off, int *line,
                     int *column)
{
    size_t i;
    int l = 1, c = 1;
    if (off > len) off = len;
    for (i = js_bom_len(t, len); i < off; i++) {
        unsigned char b = (unsigned char)t[i];
        if (b == '\n') {
            if (l < INT_MAX) l++;
            c = 1;
        } else if (!js_is_cont(b) && b != '\r' && c < INT_MAX) {
            c++;
        }
    }
    *line = l;
    *column = c;
}

/* See js_text_line_col. */
void js_line_col(const js_doc *d, size_t offset, int *line, int *column)
{
    js_text_line_col(d->text, d->len, offset, line, column);
}

/* Whether the JSON string whose opening quote is t[i] decodes to the n
 * bytes of key. */
static int key_equals(const char *t, size_t len, size_t i, const char *key,
                      size_t n)
{
    size_t k = 0, m;
    char buf[4];
    for (i++; i < len && t[i] != '"'; k += m) {
        const char *piece = buf;
        if (t[i] != '\\') {
            piece = t + i++;
            m = 1;
        } else if (!(m = js_decode_escape(t, len, &i, buf))) {
            return 0;
        }
        if (m > n - k || memcmp(piece, key + k, m) != 0) return 0;
    }
    return k == n;
}

/* Finds a child of the container at t[at]: the member whose key is the n
 * bytes of name, or when name is NULL child number want (a member of an
 * object, an element of an array). Returns 1 with the offsets of its key
 * (the value itself in an array) and value, or 0 when there is none. */
static int nth_child(const char *t, size_t len, size_t at, const char *name,
                     size_t n, size_t want, size_t *key, size_t *val)
{
    int object = t[at] == '{';
    size_t i, index = 0;
    for (i = js_skip_ws(t, len, at + 1); i < len && t[i] != '}' && t[i] != ']';) {
        size_t k = i;
        int match = name ? key_equals(t, len, i, name, n) : index++ == want;
        if (object) {
            i = js_skip_ws(t, len, js_closing_quote(t, len, i) + 1); /* ':' */
            i = js_skip_ws(t, len, i + 1);
        }
        if (match) {
            *key = k;
            *val = i;
            return i < len;
        }
        i = js_skip_ws(t, len, skip_value(t, len, i));
        if (i < len && t[i] == ',') i = js_skip_ws(t, len, i + 1);
    }
    return 0;
}

/* The child of the container at t[at] that path component comp (n bytes)
 * names: a key in an object, a decimal index in an array (see
 * nth_child). */
static int find_child(const char *t, size_t len, size_t at, const char *comp,
                      size_t n, size_t *key, size_t *val)
{
    size_t index;
    if (t[at] == '{') return nth_child(t, len, at, comp, n, 0, key, val);
    return t[at] == '[' && js_parse_index(comp, n, &index) &&
           nth_child(t, len, at, NULL, 0, index, key, val);
}

/* One forward pass from the root, after the byte-order mark cJSON skipped:
 * each step descends into the matching child and skips its earlier
 * siblings, so no byte is read twice. Leaves in key and val the offsets of
 * the last component found (the root's for ""); returns whether that was
 * all of path. */
static int walk(const js_doc *d, const char *path, size_t *key, size_t *val)
{
    const char *t = d->text;
    size_t len = d->len;
    *val = *key = js_skip_ws(t, len, js_bom_len(t, len));
    while (*path && *val < len) {
        size_t n = strcspn(path, ".");
        if (!find_child(t, len, *val, path, n, key, val)) return 0;
        path += n;
        if (*path == '.') path++;
    }
    return !*path;
}

/* The nearest ancestor stands in for a path not in the text. */
void js_locate(const js_doc *d, const char *path, int want_key, int *line,
               int *column)
{
    size_t key, val;
    walk(d, path, &key, &val);
    js_line_col(d, want_key ? key : val, line, column);
}

/* Here no ancestor stands in: its members are not the ones meant. */
int js_locate_member(const js_doc *d, const char *path, int member,
                     int want_key, int *line, int *column)
{
    size_t key, val;
    if (member < 0 || !walk(d, path, &key, &val) || d->text[val] != '{' ||
        !nth_child(d->text, d->len, val, NULL, 0, (size_t)member, &key, &val))
        return -1;
    js_line_col(d, want_key ? key : val, line, column);
    return 0;
}

/* ---- loading ---- */

/* Fills err with msg at offset at of d's text, then empties d. */
static int doc_fail(js_doc *d, size_t at, const char *msg, sl_error *err)
{
    int line, col;
    js_text_line_col(d->text, d->len, at, &line, &col);
    err_set(err, d->file, line, col, "", "%s", msg);
    js_free(d);
    return -1;
}

/* cJSON_ParseWithLengthOpts writes cJSON's one global error record (the
 * position it also returns through end, which is what is read here):
 * parses on different threads take turns, so that the library's state
 * stays its callers'. */
static pthread_mutex_t parse_lock = PTHREAD_MUTEX_INITIALIZER;

static cJSON *parse_tree(const char *text, size_t len, const char **end)
{
    cJSON *root;
    pthread_mutex_lock(&parse_lock);
    root = cJSON_ParseWithLengthOpts(text, len, end, 0);
    pthread_mutex_unlock(&parse_lock);
    return root;
}

/* Parses text (len bytes and a NUL, taken over by d, which says whether
 * it is mapped). Each kind of text
 * that is not JSON is caught by the first check that can name it. */
static int parse_owned(js_doc *d, const char *name, char *text, size_t len,
                       sl_error *err)
{
    const char *end = text;
    js_fault f;
    size_t at;
    d->text = text;
    d->len = len;
    d->file = mem_strdup(name);
    if (!d->file) {
        js_free(d);
        return err_set(err, name, 0, 0, "", "out of memory");
    }
    if ((at = find_binary((const unsigned char *)text, len)) < len) {
        snprintf(f.msg, sizeof f.msg, "binary data at byte %zu, not a JSON scene file", at);
        return doc_fail(d, at, f.msg, err);
    }
    if ((at = js_blank_comments(text, len)) > 0)
        return doc_fail(d, at - 1, "unterminated comment", err);
    if (js_skip_ws(text, len, js_bom_len(text, len)) == len)
        return doc_fail(d, 0, "empty file", err);
    /* The NUL is passed as part of the text so that cJSON reports an
     * error at the end of the file as offset len, never len - 1. */
    d->root = parse_tree(text, len + 1, &end);
    if (!d->root) {
        js_syntax_fault(text, len, (size_t)(end - text), &f);
        return doc_fail(d, f.at, f.msg, err);
    }
    if ((at = js_skip_ws(text, len, (size_t)(end - text))) < len) {
        js_trailing_fault(text, len, at, &f);
        return doc_fail(d, f.at, f.msg, err);
    }
    if (js_escape_fault(text, len, &f) < 0) return doc_fail(d, f.at, f.msg, err);
    return 0;
}

static pthread_once_t hooks_once = PTHREAD_ONCE_INIT;

static void use_mem(void)
{
    cJSON_Hooks hooks = {mem_plain_malloc, mem_plain_free};
    cJSON_InitHooks(&hooks);
}

void js_init(void)
{
    pthread_once(&hooks_once, use_mem);
}

/* Works on a private copy with room for the NUL cJSON is given. */
int js_parse(js_doc *d, const char *name, const char *text, size_t len,
             sl_error *err)
{
    char *copy = mem_malloc(len + 1);
    memset(d, 0, sizeof *d);
    if (!copy) return err_set(err, name, 0, 0, "", "out of memory");
    if (len) memcpy(copy, text, len);
    copy[len] = '\0';
    return parse_owned(d, name, copy, len, err);
}

/* Reads in binary mode: the bytes are checked, not translated. A mapped
 * file is private, so blanking comments changes only this copy. */
int js_load(js_doc *d, const char *path, sl_error *err)
{
    file_buf b;
    memset(d, 0, sizeof *d);
    if (file_read(path, &b, err)) return -1;
    d->mapped = b.mapped;
    return parse_owned(d, path, b.data, b.len, err);
}

/* Safe on a document that failed to load (all NULL). */
void js_free(js_doc *d)
{
    file_buf b;
    b.data = d->text;
    b.len = d->len;
    b.mapped = d->mapped;
    cJSON_Delete(d->root);
    file_free(&b);
    mem_free(d->file);
    memset(d, 0, sizeof *d);
}

/* ---- did you mean ---- */

/* ASCII lower case, whatever the locale. */
static char lower(char c)
{
    return c >= 'A' && c <= 'Z' ? (char)(c - 'A' + 'a') : c;
}

/* Optimal-string-alignment distance between a (m bytes) and b (n bytes),
 * ignoring ASCII case; rows holds 3 * (n + 1) entries. */
static size_t osa_distance(const char *a, size_t m, const char *b, size_t n,
                           size_t *rows)
{
    size_t *two = rows, *one = rows + n + 1, *cur = rows + 2 * (n + 1), *tmp;
    size_t i, j;
    for (j = 0; j <= n; j++) one[j] = j;
    for (i = 1; i <= m; i++) {
        cur[0] = i;
        for (j = 1; j <= n; j++) {
            size_t v = one[j - 1] + (lower(a[i - 1]) != lower(b[j - 1]));
            if (one[j] + 1 < v) v = one[j] + 1;
            if (cur[j - 1] + 1 < v) v = cur[j - 1] + 1;
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1]) && two[j - 2] + 1 < v)
                v = two[j - 2] + 1;
            cur[j] = v;
        }
        tmp = two; /* the row two back is overwritten next */
        two = one;
        one = cur;
        cur = tmp;
    }
    return one[n];
}

/* Close enough: distance <= max(1, strlen(word) / 3) and below
 * strlen(word), so one letter never turns into another. Ties: the first. */
const char *js_suggest(const char *word, const char *const *candidates,
                       size_t n)
{
    size_t m = strlen(word), limit = m / 3 > 1 ? m / 3 : 1, longest = 0;
    size_t best_d = (size_t)-1, i, *rows;
    const char *best = NULL;
    for (i = 0; i < n; i++)
        if (candidates[i] && strlen(candidates[i]) > longest)
            longest = strlen(candidates[i]);
    rows = mem_malloc(3 * (longest + 1) * sizeof *rows);
    if (!rows) return NULL;
    for (i = 0; i < n; i++) {
        size_t cl = candidates[i] ? strlen(candidates[i]) : 0, d;
        /* The distance is at least the difference in length. */
        if (!candidates[i] || (cl > m ? cl - m : m - cl) > limit) continue;
        d = osa_distance(word, m, candidates[i], cl, rows);
        if (d < best_d) {
            best_d = d;
            best = candidates[i];
        }
    }
    mem_free(rows);
    return best_d <= limit && best_d < m ? best : NULL;
}
