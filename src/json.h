/* JSON documents that remember where things are (js_). The text is parsed
 * with cJSON after comments are blanked in place, so every byte offset, and
 * so every line:column, still refers to the original file. Positions of
 * values are found on demand from their JSON path, only when a message
 * needs one. */
#ifndef SL_JSON_H
#define SL_JSON_H

#include <stddef.h>
#include <cJSON.h>
#include "scanlit.h"

/* A parsed file: its name as given, its text (comments blanked) and the
 * tree. Owns all three. */
typedef struct js_doc {
    char *file;
    char *text;
    size_t len;
    int mapped;      /* text is a private mapping of the file (file.h) */
    cJSON *root;
} js_doc;

/* Makes cJSON allocate through mem_ (once per process, whoever calls
 * first): the loader calls it before it makes any tree. The hooks are
 * malloc-compatible (mem_plain_malloc), so that trees of a program that
 * uses cJSON itself stay valid across it. */
void js_init(void);

/* Reads and parses the file at path. Something that is not JSON at all
 * (empty, binary, truncated, a syntax error) gets one clear message at its
 * position. Returns 0, or -1 with err filled and d empty. */
int js_load(js_doc *d, const char *path, sl_error *err);

/* The same for text already in memory; name is used in messages. */
int js_parse(js_doc *d, const char *name, const char *text, size_t len,
             sl_error *err);

void js_free(js_doc *d);

/* Blanks // and block comments of text in place with spaces, keeping
 * newlines and string contents. Returns 0, or the offset + 1 of an
 * unterminated block comment. */
size_t js_blank_comments(char *text, size_t len);

/* 1-based line and column of byte offset in d's text. */
void js_line_col(const js_doc *d, size_t offset, int *line, int *column);

/* Finds the position of the value at path ("lights.0.color"; "" is the
 * root) in d's text, or of its key when want_key and the parent is an
 * object. When the path is not in the text (an override created it), the
 * nearest ancestor that is stands in. Fills line and column (1-based). */
void js_locate(const js_doc *d, const char *path, int want_key, int *line,
               int *column);

/* The same for member number `member` (0-based, in text order, so also
 * one of repeated keys) of the object at path: its key when want_key, else
 * its value. Returns 0, or -1 when path is not an object in the text or
 * has no such member. */
int js_locate_member(const js_doc *d, const char *path, int member,
                     int want_key, int *line, int *column);

/* The candidate nearest to word by edit distance, when it is close enough
 * to be a likely misspelling; NULL otherwise. */
const char *js_suggest(const char *word, const char *const *candidates,
                       size_t n);

/* Applies the override "PATH=VALUE" to root: VALUE is JSON, or a bare word
 * taken as a string. Path components are object keys, array indices, or
 * in an array of objects the value of an element's "name". A missing key
 * in an object is created (an empty object on the way, the value at the
 * end), so the scene's validation judges it; an index equal to the size
 * of an array appends at the end of the path. Anything else that is
 * missing is an error naming the first bad component. Returns 0, or -1
 * with err filled (file "--set") and root unchanged. */
int js_set(cJSON *root, const char *assignment, sl_error *err);

/* cJSON_ReplaceItemInObjectCaseSensitive, except that when the key
 * cannot be copied it fails with obj unchanged (cJSON 1.7.15 would leave
 * a member without a key) and value still the caller's. */
int js_replace(cJSON *obj, const char *key, cJSON *value);
/* Calls fn with the path of every value under root that js_set could
 * set (json_paths.c), containers before what they hold, in the tree's
 * order: object keys, and array elements that are objects by their
 * "name" when they have one, else their index; other arrays are values. */
void js_paths(const cJSON *root, void (*fn)(void *ctx, const char *path), void *ctx);

/* A copy-on-write view of root (json_view.c): a new root whose members
 * refer to root's containers and copy its plain values. Change it only
 * through paths made its own with js_own_path: root must stay unchanged
 * and outlive the view. cJSON_Delete frees the view, never root. NULL
 * when out of memory. */
cJSON *js_view(const cJSON *root);

/* Makes every container on path ("objects.2.rotate", array elements by
 * index) that exists the view's own, so that changing anything at or
 * below it leaves the viewed tree alone. Returns 0, or -1 when out of
 * memory. */
int js_own_path(cJSON *view, const char *path);

/* Whether v, a member of a view, still stands for original unchanged
 * (both NULL counts). */
int js_is_shared(const cJSON *v, const cJSON *original);

/* The path the override assignment ("PATH=VALUE") sets, as root holds it
 * before js_set applies it: components found as js_set finds them, an
 * array element named by its index ("objects.bunny.rotate" ->
 * "objects.2.rotate", "lights.01" -> "lights.1"), cut after the first
 * component root does not hold, since the override creates everything
 * from there on; "" when there is no '=' (js_set refuses that). Writes it
 * to out (size bytes). Returns 0, or -1 when it does not fit: out then ends
 * before the first component that did not. */
int js_resolve_path(const cJSON *root, const char *assignment, char *out,
                    size_t size);

#endif
