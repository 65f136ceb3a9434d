/* Byte-level scanning of JSON text, private to the js_ files (json.c,
 * json_syntax.c, json_set.c). Every scan treats the bytes cJSON treats as
 * whitespace as whitespace, so that it sees the tokens cJSON saw. */
#ifndef SL_JSON_TEXT_H
#define SL_JSON_TEXT_H

#include <stddef.h>
#include <string.h>

/* cJSON takes every byte up to ' ' for whitespace. */
static inline int js_is_ws(unsigned char c) { return c <= ' '; }

/* Bytes that end a bare word (a number, a literal, or a mistake). */
static inline int js_is_delim(unsigned char c)
{
    return js_is_ws(c) || strchr("{}[],:\"", c) != NULL;
}

/* UTF-8 continuation byte. */
static inline int js_is_cont(unsigned char c) { return (c & 0xC0) == 0x80; }

/* Offset of the first non-whitespace byte at or after i, or len. */
static inline size_t js_skip_ws(const char *t, size_t len, size_t i)
{
    while (i < len && js_is_ws((unsigned char)t[i])) i++;
    return i;
}

/* Offset just after the bare word starting at t[i]. */
static inline size_t js_skip_word(const char *t, size_t len, size_t i)
{
    while (i < len && !js_is_delim((unsigned char)t[i])) i++;
    return i;
}

/* Length of a UTF-8 byte-order mark opening t (cJSON skips one). */
static inline size_t js_bom_len(const char *t, size_t len)
{
    return len >= 3 && memcmp(t, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
}

/* Offset of the quote closing the string opened at t[i], or len when it
 * is unterminated. */
size_t js_closing_quote(const char *t, size_t len, size_t i);

/* Decodes the escape whose backslash is t[*i] into out (4 bytes) and moves
 * *i past it. Returns the bytes written, or 0 (and *i unmoved) for an
 * escape that is not JSON (unpaired surrogates included) or is \u0000,
 * which cJSON cannot hold. */
size_t js_decode_escape(const char *t, size_t len, size_t *i, char *out);

/* Whether the n bytes of s are a decimal array index (at most 9 digits,
 * so it fits any int); stores it. */
int js_parse_index(const char *s, size_t n, size_t *index);

/* 1-based line and column of t[off] (see js_line_col). */
void js_text_line_col(const char *t, size_t len, size_t off, int *line,
                      int *column);

/* Where text stops being JSON, and what to say about it. */
typedef struct js_fault {
    size_t at;
    char msg[512];
} js_fault;

/* Explains why cJSON failed on t (comments blanked, no NUL, not only
 * whitespace) and stopped at offset p. */
void js_syntax_fault(const char *t, size_t len, size_t p, js_fault *f);

/* cJSON reads a \u escape with bad hex digits, or \u0000, as the end of
 * the string, so a key could silently lose its tail: finds the first such
 * escape in t (valid JSON) and fills f. Returns 0, or -1 when there is one. */
int js_escape_fault(const char *t, size_t len, js_fault *f);

/* Describes the token at t[at], found after a complete JSON value. */
void js_trailing_fault(const char *t, size_t len, size_t at, js_fault *f);

#endif
