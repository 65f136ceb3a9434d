/* Messages for text that is not JSON (js_): where cJSON gave up and why,
 * in words a scene author can act on. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "error.h"
#include "json.h"
#include "json_text.h"

#define TOKEN_SHOWN 40 /* bytes of a token quoted in a message */

/* Fills f with a message at offset at; returns -1 for the callers. */
static int faultf(js_fault *f, size_t at, const char *fmt, ...) SL_PRINTF(3, 4);
static int faultf(js_fault *f, size_t at, const char *fmt, ...)
{
    va_list ap;
    f->at = at;
    va_start(ap, fmt);
    vsnprintf(f->msg, sizeof f->msg, fmt, ap);
    va_end(ap);
    return -1;
}

/* Copies the token at t[i] for a message into buf (64 bytes): a string
 * with its quotes, a bare word, or one character; cut at a line end or
 * after TOKEN_SHOWN bytes, at a character boundary. */
static void token_text(const char *t, size_t len, size_t i, char *buf)
{
    size_t end = i + 1, n = 0;
    if (t[i] == '"') end = js_closing_quote(t, len, i) + 1;
    else if (!js_is_delim((unsigned char)t[i])) end = js_skip_word(t, len, i);
    while (end < len && js_is_cont((unsigned char)t[end])) end++;
    if (end > len) end = len;
    while (i + n < end && n < TOKEN_SHOWN && t[i + n] != '\n' && t[i + n] != '\r')
        n++;
    while (n > 0 && i + n < end && js_is_cont((unsigned char)t[i + n])) n--;
    snprintf(buf, 64, "%.*s%s", (int)n, t + i, i + n < end ? "..." : "");
}

/* A bare word where a key (is_key) or a value should be. */
static int word_fault(const char *t, size_t len, size_t i, int is_key,
                      js_fault *f)
{
    static const char *const literals[] = {"true", "false", "null"};
    const char *guess;
    char tok[64];
    unsigned char c = (unsigned char)t[i];
    if (c == '\'')
        return faultf(f, i, "syntax error: single quotes are not JSON: use double quotes");
    if (len - i >= 3 && memcmp(t + i, "\xE2\x80", 2) == 0 && t[i + 2] &&
        strchr("\x98\x99\x9C\x9D", t[i + 2]))
        return faultf(f, i, "syntax error: typographic quotes are not JSON: use plain double quotes");
    token_text(t, len, i, tok);
    if (is_key)
        return faultf(f, i, "syntax error: unquoted key '%s' (keys need double quotes)", tok);
    if (c == '-' || (c >= '0' && c <= '9'))
        return faultf(f, i, "syntax error: invalid number '%s'", tok);
    guess = js_suggest(tok, literals, 3);
    if (guess)
        return faultf(f, i, "syntax error: unknown word '%s' (did you mean '%s'?)", tok, guess);
    return faultf(f, i, "syntax error: unquoted string '%s' (strings need double quotes)", tok);
}

/* Checks the escapes of the string at t[i]; -1 with f filled at the first
 * bad one. */
static int string_escapes(const char *t, size_t len, size_t i, js_fault *f)
{
    size_t end = js_closing_quote(t, len, i), j = i + 1;
    char buf[4];
    while (j < end) {
        if (t[j] != '\\') {
            j++;
        } else if (!js_decode_escape(t, len, &j, buf)) {
            char e = j + 1 < len ? t[j + 1] : ' ';
            if (e == 'u' && j + 6 <= len && memcmp(t + j + 2, "0000", 4) == 0)
                return faultf(f, j, "syntax error: \\u0000 (NUL) is not allowed in a string");
            if (e == 'u')
                return faultf(f, j, "syntax error: invalid \\u escape in string");
            if (e > ' ' && e < 127)
                return faultf(f, j, "syntax error: invalid escape '\\%c' in string", e);
            return faultf(f, j, "syntax error: invalid escape in string");
        }
    }
    return 0;
}

/* Runs on valid JSON, where every '"' opens or closes a string. */
int js_escape_fault(const char *t, size_t len, js_fault *f)
{
    size_t i;
    for (i = 0; i < len; i++) {
        if (t[i] != '"') continue;
        if (string_escapes(t, len, i, f) < 0) return -1;
        i = js_closing_quote(t, len, i);
    }
    return 0;
}

/* What may come next in a structure scan. */
enum expect { X_VALUE, X_FIRST_VALUE, X_KEY, X_FIRST_KEY, X_COLON, X_COMMA, X_END };

/* The state of a structure scan: what is expected and the open
 * containers (cJSON refuses more than CJSON_NESTING_LIMIT). */
typedef struct scanner {
    const char *t;
    size_t len, depth, comma, key; /* latest ',' and key */
    enum expect expect;
    char kind[CJSON_NESTING_LIMIT];
    size_t open[CJSON_NESTING_LIMIT];
} scanner;

/* Whether the innermost open container is an object. */
static int in_object(const scanner *s)
{
    return s->depth > 0 && s->kind[s->depth - 1] == '{';
}

/* Whether a value may come next. */
static int wants_value(const scanner *s)
{
    return s->expect == X_VALUE || s->expect == X_FIRST_VALUE;
}

/* Whether a key may come next. */
static int wants_key(const scanner *s)
{
    return s->expect == X_KEY || s->expect == X_FIRST_KEY;
}

/* A value is complete: a ",", a closer or the end comes next. */
static void after_value(scanner *s)
{
    s->expect = s->depth ? X_COMMA : X_END;
}

/* The token at t[i] is not what the state allows. */
static int unexpected(const scanner *s, size_t i, js_fault *f)
{
    char tok[64], key[64];
    if (s->expect == X_END) {
        js_trailing_fault(s->t, s->len, i, f);
        return -1;
    }
    token_text(s->t, s->len, i, tok);
    if (s->expect == X_COLON) {
        /* A key holding a ':' most likely swallowed it for want of a
         * closing quote. */
        size_t end = js_closing_quote(s->t, s->len, s->key);
        int swallowed = memchr(s->t + s->key, ':', end - s->key) != NULL;
        token_text(s->t, s->len, s->key, key);
        return faultf(f, swallowed ? s->key : i, "syntax error: missing ':' after key %s%s", key,
                      swallowed ? " (is a closing '\"' missing?)" : "");
    }
    if (s->expect == X_COMMA && s->t[i] != ':')
        return faultf(f, i, "syntax error: missing ',' before '%s'", tok);
    return faultf(f, i, "syntax error: unexpected '%s'", tok);
}

/* A '{' or '[': opens a container where a value may start. */
static int open_token(scanner *s, size_t *i, js_fault *f)
{
    if (!wants_value(s)) return unexpected(s, *i, f);
    if (s->depth == CJSON_NESTING_LIMIT)
        return faultf(f, *i, "syntax error: nested deeper than %d levels", CJSON_NESTING_LIMIT);
    s->kind[s->depth] = s->t[*i];
    s->open[s->depth++] = *i;
    s->expect = s->t[*i] == '{' ? X_FIRST_KEY : X_FIRST_VALUE;
    (*i)++;
    return 0;
}

/* A '}' or ']': closes the innermost container when it matches and
 * nothing is left hanging (a comma, a key without value). */
static int close_token(scanner *s, size_t *i, js_fault *f)
{
    char c = s->t[*i], want = in_object(s) ? '}' : ']';
    int line, col;
    if (s->depth == 0 || s->expect == X_COLON) return unexpected(s, *i, f);
    if (c != want) {
        js_text_line_col(s->t, s->len, s->open[s->depth - 1], &line, &col);
        return faultf(f, *i, "syntax error: unexpected '%c' (the %s opened at line %d, column %d needs '%c')",
                      c, want == '}' ? "object" : "array", line, col, want);
    }
    if (s->expect == X_KEY || (s->expect == X_VALUE && want == ']'))
        return faultf(f, s->comma, "syntax error: trailing comma before '%c'", c);
    if (s->expect == X_VALUE)
        return faultf(f, *i, "syntax error: missing value before '%c'", c);
    s->depth--;
    after_value(s);
    (*i)++;
    return 0;
}

/* A string: a key or a value, by the state. */
static int string_token(scanner *s, size_t *i, js_fault *f)
{
    size_t q = js_closing_quote(s->t, s->len, *i);
    if (wants_key(s)) {
        s->key = *i;
        s->expect = X_COLON;
    } else if (wants_value(s)) {
        after_value(s);
    } else {
        return unexpected(s, *i, f);
    }
    if (q >= s->len) return faultf(f, *i, "unterminated string (truncated?)");
    *i = q + 1;
    return 0;
}

/* Scans one token at t[*i], checking it against the structure so far. */
static int scan_token(scanner *s, size_t *i, js_fault *f)
{
    char c = s->t[*i];
    if (c == '{' || c == '[') return open_token(s, i, f);
    if (c == '}' || c == ']') return close_token(s, i, f);
    if (c == '"') return string_token(s, i, f);
    if (c == ',' && s->expect == X_COMMA) {
        s->comma = (*i)++;
        s->expect = in_object(s) ? X_KEY : X_VALUE;
        return 0;
    }
    if (c == ':' && s->expect == X_COLON) {
        (*i)++;
        s->expect = X_VALUE;
        return 0;
    }
    if (!js_is_delim((unsigned char)c) && wants_value(s)) {
        *i = js_skip_word(s->t, s->len, *i);
        after_value(s);
        return 0;
    }
    if (!js_is_delim((unsigned char)c) && wants_key(s))
        return word_fault(s->t, s->len, *i, 1, f);
    return unexpected(s, *i, f);
}

/* The text ended at offset end inside the innermost container still
 * open (a value was expected at the top level only when there is none):
 * says where that one opened, which is where the closer is missing. */
static void unclosed_fault(const scanner *s, size_t end, js_fault *f)
{
    int line, col;
    if (s->depth == 0) {
        faultf(f, end, "unexpected end of file (truncated?)");
        return;
    }
    js_text_line_col(s->t, s->len, s->open[s->depth - 1], &line, &col);
    faultf(f, end, "unexpected end of file: unclosed '%c' (opened at %d:%d)",
           s->kind[s->depth - 1], line, col);
}

/* Finds the first place where the structure of t (brackets, commas,
 * colons, quotes, keys) is not JSON; the insides of tokens are left to
 * token_fault. Returns the offset of the offending token with f filled,
 * or len + 1 when the structure is sound. */
static size_t structure_fault(const char *t, size_t len, js_fault *f)
{
    scanner s;
    size_t i = js_skip_ws(t, len, js_bom_len(t, len)), end = len;
    s.t = t;
    s.len = len;
    s.depth = s.comma = s.key = 0;
    s.expect = X_VALUE;
    for (; i < len; i = js_skip_ws(t, len, i))
        if (scan_token(&s, &i, f) < 0) return i;
    if (s.expect == X_END) return len + 1;
    while (end > 0 && js_is_ws((unsigned char)t[end - 1])) end--;
    unclosed_fault(&s, end, f);
    return len;
}

/* Whether the n bytes at s are a number by RFC 8259 or a literal. */
static int good_word(const char *s, size_t n)
{
    size_t i = s[0] == '-', digits;
    if ((n == 4 && (!memcmp(s, "true", 4) || !memcmp(s, "null", 4))) ||
        (n == 5 && !memcmp(s, "false", 5)))
        return 1;
    for (digits = i; i < n && s[i] >= '0' && s[i] <= '9'; i++) continue;
    if (i == digits || (s[digits] == '0' && i > digits + 1)) return 0;
    if (i < n && s[i] == '.') {
        for (digits = ++i; i < n && s[i] >= '0' && s[i] <= '9'; i++) continue;
        if (i == digits) return 0;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i += i + 1 < n && (s[i + 1] == '+' || s[i + 1] == '-');
        for (digits = ++i; i < n && s[i] >= '0' && s[i] <= '9'; i++) continue;
        if (i == digits) return 0;
    }
    return i == n;
}

/* The token containing offset p, where cJSON stopped although the
 * structure is sound: a bad number, literal or escape. When the token is
 * fine after all, cJSON must have run out of memory. */
static void token_fault(const char *t, size_t len, size_t p, js_fault *f)
{
    size_t i = js_skip_ws(t, len, js_bom_len(t, len)), end = i;
    while (i < len && i <= p) {
        if (t[i] == '"') end = js_closing_quote(t, len, i) + 1;
        else if (js_is_delim((unsigned char)t[i])) end = i + 1;
        else end = js_skip_word(t, len, i);
        if (p < end) break;
        i = js_skip_ws(t, len, end);
    }
    if (i < len && i <= p && t[i] == '"' && string_escapes(t, len, i, f) < 0)
        return;
    if (i < len && i <= p && !js_is_delim((unsigned char)t[i]) &&
        !good_word(t + i, end - i)) {
        word_fault(t, len, i, 0, f);
        return;
    }
    faultf(f, i <= p ? i : p, "cannot parse this (out of memory?)");
}

/* Explains why cJSON stopped at offset p. Its offset is a hint, not the
 * answer: for a missing key it points one byte past the culprit. So the
 * structure is checked first, and p decides only when it comes earlier. */
void js_syntax_fault(const char *t, size_t len, size_t p, js_fault *f)
{
    if (structure_fault(t, len, f) > p) token_fault(t, len, p, f);
}

/* Shared by the parse (cJSON stopped early) and the structure scan. */
void js_trailing_fault(const char *t, size_t len, size_t at, js_fault *f)
{
    char tok[64];
    token_text(t, len, at, tok);
    faultf(f, at, "syntax error: unexpected '%s' after the end of the JSON value", tok);
}
