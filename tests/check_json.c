/* Tests of the JSON layer: comments, messages for text that is not JSON,
 * positions, did-you-mean and overrides. Expected positions are counted
 * by hand from the texts below. */
#include <check.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "json.h"
#include "testsuite.h"

/* Parses text that must be valid; the caller frees d. */
static void parse_ok(js_doc *d, const char *text)
{
    sl_error err;
    int rc = js_parse(d, "t.json", text, strlen(text), &err);
    ck_assert_msg(rc == 0, "unexpected error: %s", err.message);
}

/* Parses n bytes that must fail with msg at line:col. */
static void expect_fault_n(const char *text, size_t n, const char *msg,
                           int line, int col)
{
    js_doc d;
    sl_error err;
    ck_assert_int_eq(js_parse(&d, "bad.json", text, n, &err), -1);
    ck_assert_str_eq(err.message, msg);
    ck_assert_str_eq(err.file, "bad.json");
    ck_assert_str_eq(err.path, "");
    ck_assert_int_eq(err.line, line);
    ck_assert_int_eq(err.column, col);
    ck_assert_ptr_null(d.root);
    ck_assert_ptr_null(d.text);
    ck_assert_ptr_null(d.file);
}

static void expect_fault(const char *text, const char *msg, int line, int col)
{
    expect_fault_n(text, strlen(text), msg, line, col);
}

/* Checks that js_locate(path, want_key) gives line:col. */
static void expect_at(const js_doc *d, const char *path, int want_key,
                      int line, int col)
{
    int l = -1, c = -1;
    js_locate(d, path, want_key, &l, &c);
    ck_assert_msg(l == line && c == col, "%s%s: got %d:%d, want %d:%d", path,
                  want_key ? " (key)" : "", l, c, line, col);
}

/* ---- comments ---- */

START_TEST(comments_both_kinds_blanked)
{
    char text[] = "{\"a\": 1, // one\n/* two\nlines */ \"b\": 2}";
    const char *want = "{\"a\": 1,       \n      \n         \"b\": 2}";
    size_t n = strlen(text);
    ck_assert_uint_eq(js_blank_comments(text, n), 0);
    ck_assert_uint_eq(strlen(text), n);
    ck_assert_str_eq(text, want);
}
END_TEST

START_TEST(comments_inside_strings_untouched)
{
    char text[] = "{\"u\": \"http://x/*y*/\", \"q\": \"a\\\"//b\"} // c";
    const char *want = "{\"u\": \"http://x/*y*/\", \"q\": \"a\\\"//b\"}     ";
    ck_assert_uint_eq(js_blank_comments(text, strlen(text)), 0);
    ck_assert_str_eq(text, want);
}
END_TEST

START_TEST(comments_unterminated_block_reported)
{
    char text[] = "{\"a\": 1 /* open";
    ck_assert_uint_eq(js_blank_comments(text, strlen(text)), 9);
    expect_fault("{\n  \"a\": 1 /* never closed */ /* open\n}",
                 "unterminated comment", 2, 29);
}
END_TEST

START_TEST(comments_keep_columns_of_multibyte_text)
{
    /* "é" and "€" inside the comment are one column each. */
    js_doc d;
    parse_ok(&d, "{/* é€ */ \"a\": 1}");
    expect_at(&d, "a", 1, 1, 11);
    expect_at(&d, "a", 0, 1, 16);
    js_free(&d);
}
END_TEST

/* ---- text that is not JSON ---- */

START_TEST(fault_empty_file)
{
    expect_fault("", "empty file", 1, 1);
    expect_fault(" \n\t\n", "empty file", 1, 1);
    expect_fault("// only a comment\n/* and another */\n", "empty file", 1, 1);
}
END_TEST

START_TEST(fault_binary_data)
{
    expect_fault_n("{\"a\":\0}", 7, "binary data at byte 5, not a JSON scene file", 1, 6);
    expect_fault("\x89PNG\r\n", "binary data at byte 0, not a JSON scene file", 1, 1);
    /* an overlong encoding of '/', a surrogate, a truncated sequence */
    expect_fault("{\n\"\xC0\xAF\"}", "binary data at byte 3, not a JSON scene file", 2, 2);
    expect_fault("[\"\xED\xA0\x80\"]", "binary data at byte 2, not a JSON scene file", 1, 3);
    expect_fault("[\"\xE2\x82", "binary data at byte 2, not a JSON scene file", 1, 3);
}
END_TEST

START_TEST(fault_truncated)
{
    expect_fault("{\"a\": [1, 2", "unexpected end of file: unclosed '[' (opened at 1:7)", 1, 12);
    expect_fault("{\n  \"a\": 1,\n\n", "unexpected end of file: unclosed '{' (opened at 1:1)",
                 2, 10);
    expect_fault("{\"a\": {\"b\": [1]}, \"c\": {\"d\": 2}",
                 "unexpected end of file: unclosed '{' (opened at 1:1)", 1, 32);
    expect_fault("{\"a\": \"abc", "unterminated string (truncated?)", 1, 7);
}
END_TEST

START_TEST(fault_unexpected_token)
{
    expect_fault("{\"a\": 1]", "syntax error: unexpected ']' (the object opened at line 1, column 1 needs '}')", 1, 8);
    expect_fault("{\"a\": [1,\n 2}", "syntax error: unexpected '}' (the array opened at line 1, column 7 needs ']')", 2, 3);
    expect_fault("}", "syntax error: unexpected '}'", 1, 1);
    expect_fault("[1,,2]", "syntax error: unexpected ','", 1, 4);
}
END_TEST

START_TEST(fault_trailing_comma)
{
    expect_fault("{\n  \"a\": 1,\n}", "syntax error: trailing comma before '}'", 2, 9);
    expect_fault("[1, 2, ]", "syntax error: trailing comma before ']'", 1, 6);
}
END_TEST

START_TEST(fault_missing_comma)
{
    expect_fault("{\"a\": 1\n \"b\": 2}", "syntax error: missing ',' before '\"b\"'", 2, 2);
    expect_fault("[1 2]", "syntax error: missing ',' before '2'", 1, 4);
}
END_TEST

START_TEST(fault_missing_colon_or_value)
{
    expect_fault("{\"a\" 1}", "syntax error: missing ':' after key \"a\"", 1, 6);
    expect_fault("{\"a\": }", "syntax error: missing value before '}'", 1, 7);
    /* a key that ran on for want of its closing quote: at the key */
    expect_fault("{\n  \"fov: 30,\n  \"near\": 1\n}",
                 "syntax error: missing ':' after key \"fov: 30,... (is a closing '\"' missing?)", 2, 3);
}
END_TEST

START_TEST(fault_single_quotes)
{
    expect_fault("{'a': 1}", "syntax error: single quotes are not JSON: use double quotes", 1, 2);
    expect_fault("{\"a\": 'b c'}", "syntax error: single quotes are not JSON: use double quotes", 1, 7);
    expect_fault("{\"a\": \xE2\x80\x9C" "b\xE2\x80\x9D}",
                 "syntax error: typographic quotes are not JSON: use plain double quotes", 1, 7);
}
END_TEST

START_TEST(fault_unquoted_words)
{
    expect_fault("{width: 1}", "syntax error: unquoted key 'width' (keys need double quotes)", 1, 2);
    expect_fault("{\"shading\": flat}", "syntax error: unquoted string 'flat' (strings need double quotes)", 1, 13);
    expect_fault("{\"alpha\": True}", "syntax error: unknown word 'True' (did you mean 'true'?)", 1, 11);
    expect_fault("[-]", "syntax error: invalid number '-'", 1, 2);
}
END_TEST

START_TEST(fault_invalid_escape)
{
    expect_fault("[\"ok\", \"a\\qb\"]", "syntax error: invalid escape '\\q' in string", 1, 10);
    expect_fault("[\"\\ud800x\"]", "syntax error: invalid \\u escape in string", 1, 3);
    /* cJSON would take these for the end of the string */
    expect_fault("{\"k\": \"x\\u12G4\"}", "syntax error: invalid \\u escape in string", 1, 9);
    expect_fault("{\"a\\u0000b\": 1}", "syntax error: \\u0000 (NUL) is not allowed in a string", 1, 4);
}
END_TEST

START_TEST(fault_trailing_garbage)
{
    expect_fault("{\"a\": 1}\n}", "syntax error: unexpected '}' after the end of the JSON value", 2, 1);
    expect_fault("{} {}", "syntax error: unexpected '{' after the end of the JSON value", 1, 4);
}
END_TEST

START_TEST(fault_nesting_too_deep)
{
    enum { N = CJSON_NESTING_LIMIT + 1 };
    char text[2 * N + 1];
    js_doc d;
    memset(text, '[', N);
    memset(text + N, ']', N);
    text[2 * N] = '\0';
    expect_fault(text, "syntax error: nested deeper than 1000 levels", 1, N);
    /* one level less is fine */
    text[2 * N - 1] = '\0';
    parse_ok(&d, text + 1);
    js_free(&d);
}
END_TEST

/* ---- loading files ---- */

START_TEST(load_reads_file)
{
    char tmp[512], path[600];
    const char *text = "// scene\n{\"w\": 3}\n";
    int fd;
    js_doc d;
    sl_error err;
    snprintf(path, sizeof path, "%s/check_json_XXXXXX", ts_dir("tmp", tmp, sizeof tmp));
    fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(write(fd, text, strlen(text)), (int)strlen(text));
    close(fd);
    ck_assert_int_eq(js_load(&d, path, &err), 0);
    unlink(path);
    ck_assert_str_eq(d.file, path);
    ck_assert_uint_eq(d.len, strlen(text));
    ck_assert_int_eq(cJSON_GetObjectItem(d.root, "w")->valueint, 3);
    expect_at(&d, "w", 0, 2, 7);
    js_free(&d);
}
END_TEST

START_TEST(load_reports_unreadable_file)
{
    js_doc d;
    sl_error err;
    ck_assert_int_eq(js_load(&d, "no/such/scene.json", &err), -1);
    ck_assert_str_eq(err.file, "no/such/scene.json");
    ck_assert_str_eq(err.message, "cannot read: No such file or directory");
    ck_assert_int_eq(err.line, 0);
    ck_assert_ptr_null(d.root);
    ck_assert_int_eq(js_load(&d, "/tmp", &err), -1);
    ck_assert_str_eq(err.message, "cannot read: Is a directory");
}
END_TEST

/* ---- positions ---- */

START_TEST(line_col_counts_utf8_characters)
{
    /* line 2 is: TAB " é € 𝄞 " : SPACE 1 } -- 2, 3 and 4 byte characters */
    const char *text = "{\n\t\"\xC3\xA9\xE2\x82\xAC\xF0\x9D\x84\x9E\": 1}";
    const char *one = strchr(text, '1');
    js_doc d;
    int line, col;
    parse_ok(&d, text);
    js_line_col(&d, (size_t)(one - text), &line, &col);
    ck_assert_int_eq(line, 2);
    ck_assert_int_eq(col, 9);
    js_line_col(&d, 0, &line, &col);
    ck_assert_int_eq(line, 1);
    ck_assert_int_eq(col, 1);
    js_line_col(&d, 1000, &line, &col); /* past the end: the end */
    ck_assert_int_eq(line, 2);
    ck_assert_int_eq(col, 11);
    js_free(&d);
}
END_TEST

START_TEST(line_col_skips_byte_order_mark)
{
    js_doc d;
    parse_ok(&d, "\xEF\xBB\xBF{\"a\": 1}");
    expect_at(&d, "", 0, 1, 1);
    expect_at(&d, "a", 0, 1, 7);
    js_free(&d);
}
END_TEST

static const char *scene =
    "{\n"                                              /* 1 */
    "  \"render\": {\"width\": 640, \"height\": 480},\n" /* 2 */
    "  \"lights\": [\n"                                /* 3 */
    "    {\"type\": \"point\"},\n"                     /* 4 */
    "    {\"color\": [1, 0.5, 0]}\n"                   /* 5 */
    "  ],\n"                                           /* 6 */
    "  \"a.b\": 1, \"q\\\"\\u00e9\": true\n"           /* 7 */
    "}\n";

START_TEST(locate_nested_keys)
{
    js_doc d;
    parse_ok(&d, scene);
    expect_at(&d, "", 0, 1, 1);
    expect_at(&d, "render", 0, 2, 13);
    expect_at(&d, "render.height", 0, 2, 38);
    js_free(&d);
}
END_TEST

START_TEST(locate_array_indices)
{
    js_doc d;
    parse_ok(&d, scene);
    expect_at(&d, "lights.0", 0, 4, 5);
    expect_at(&d, "lights.1.color.1", 0, 5, 19);
    /* an element has no key: want_key gives the value */
    expect_at(&d, "lights.1", 1, 5, 5);
    js_free(&d);
}
END_TEST

START_TEST(locate_want_key)
{
    js_doc d;
    parse_ok(&d, scene);
    expect_at(&d, "render.height", 1, 2, 28);
    expect_at(&d, "lights.1.color", 1, 5, 6);
    js_free(&d);
}
END_TEST

START_TEST(locate_escaped_keys)
{
    js_doc d;
    parse_ok(&d, scene);
    expect_at(&d, "q\"\xC3\xA9", 1, 7, 13);
    expect_at(&d, "q\"\xC3\xA9", 0, 7, 26);
    js_free(&d);
}
END_TEST

START_TEST(locate_missing_path_gives_ancestor)
{
    js_doc d;
    parse_ok(&d, scene);
    expect_at(&d, "render.depth", 0, 2, 13);
    expect_at(&d, "render.widths", 0, 2, 13); /* "width" is only a prefix */
    expect_at(&d, "lights.7.color", 0, 3, 13);
    expect_at(&d, "lights.1.color.0.x", 0, 5, 16);
    expect_at(&d, "lights.1.color.x", 1, 5, 6);
    expect_at(&d, "camera", 1, 1, 1);
    /* a key with a '.' cannot be named: "a" is not there */
    expect_at(&d, "a.b", 0, 1, 1);
    js_free(&d);
}
END_TEST

/* Checks that js_locate_member(path, member, want_key) gives line:col. */
static void expect_member(const js_doc *d, const char *path, int member,
                          int want_key, int line, int col)
{
    int l = -1, c = -1;
    ck_assert_msg(js_locate_member(d, path, member, want_key, &l, &c) == 0,
                  "%s member %d not found", path, member);
    ck_assert_msg(l == line && c == col, "%s member %d%s: got %d:%d, want %d:%d",
                  path, member, want_key ? " (key)" : "", l, c, line, col);
}

START_TEST(locate_member_key_and_value)
{
    js_doc d;
    parse_ok(&d, scene);
    expect_member(&d, "", 0, 1, 2, 3);
    expect_member(&d, "", 0, 0, 2, 13);
    expect_member(&d, "render", 1, 1, 2, 28);
    expect_member(&d, "render", 1, 0, 2, 38);
    expect_member(&d, "lights.1", 0, 1, 5, 6);
    expect_member(&d, "lights.1", 0, 0, 5, 15);
    /* members are counted, not named: "a.b" is member 2 */
    expect_member(&d, "", 2, 1, 7, 3);
    expect_member(&d, "", 3, 0, 7, 26);
    js_free(&d);
}
END_TEST

/* No nearest ancestor stands in: its members are not the ones asked for. */
START_TEST(locate_member_fails_when_not_in_text)
{
    js_doc d;
    int l = -1, c = -1;
    parse_ok(&d, scene);
    ck_assert_int_eq(js_locate_member(&d, "", 4, 1, &l, &c), -1);
    ck_assert_int_eq(js_locate_member(&d, "", -1, 1, &l, &c), -1);
    ck_assert_int_eq(js_locate_member(&d, "render.depth", 0, 1, &l, &c), -1);
    ck_assert_int_eq(js_locate_member(&d, "camera", 0, 1, &l, &c), -1);
    ck_assert_int_eq(js_locate_member(&d, "lights", 0, 0, &l, &c), -1); /* an array */
    ck_assert_int_eq(l, -1);
    ck_assert_int_eq(c, -1);
    js_free(&d);
}
END_TEST

/* ---- did you mean ---- */

static const char *const keys[] = {"width", "height", "shininess", "color", "samples"};

START_TEST(suggest_near_words)
{
    ck_assert_str_eq(js_suggest("shinyness", keys, 5), "shininess"); /* 1 substitution */
    ck_assert_str_eq(js_suggest("hieght", keys, 5), "height");       /* 1 transposition */
    ck_assert_str_eq(js_suggest("colour", keys, 5), "color");        /* 1 deletion */
    ck_assert_str_eq(js_suggest("WIDTH", keys, 5), "width");         /* case */
    ck_assert_str_eq(js_suggest("sampels", keys, 5), "samples");     /* 1 transposition */
}
END_TEST

START_TEST(suggest_far_words)
{
    static const char *const ab[] = {"ab", "x"};
    ck_assert_ptr_null(js_suggest("banana", keys, 5));
    ck_assert_ptr_null(js_suggest("smpls", keys, 5)); /* 2 > max(1, 5/3) */
    ck_assert_ptr_null(js_suggest("y", ab, 2));      /* 1 is not < strlen */
    ck_assert_ptr_null(js_suggest("cd", ab, 2));     /* 2 > 1 */
    ck_assert_ptr_null(js_suggest("", ab, 2));
    ck_assert_ptr_null(js_suggest("width", keys, 0));
}
END_TEST

START_TEST(suggest_ties_take_first)
{
    static const char *const animals[] = {"bat", "cot", "cat"};
    ck_assert_str_eq(js_suggest("cbt", animals, 3), "cot"); /* cot, cat: 1 */
    ck_assert_str_eq(js_suggest("xat", animals, 3), "bat"); /* bat, cat: 1 */
}
END_TEST

/* ---- overrides ---- */

static const char *base =
    "{\"render\": {\"width\": 640},"
    " \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
    " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}";

/* Applies assignment to base and compares the result with want. */
static void expect_set(const char *assignment, const char *want)
{
    cJSON *root = cJSON_Parse(base), *expected = cJSON_Parse(want);
    sl_error err;
    ck_assert_ptr_nonnull(expected);
    ck_assert_msg(js_set(root, assignment, &err) == 0, "%s: %s", assignment, err.message);
    if (!cJSON_Compare(root, expected, 1)) {
        char *got = cJSON_PrintUnformatted(root);
        ck_abort_msg("%s gave %s", assignment, got);
    }
    cJSON_Delete(root);
    cJSON_Delete(expected);
}

/* Applies assignment to base, which must fail with msg and path and leave
 * the tree as it was. */
static void expect_set_error(const char *assignment, const char *msg,
                             const char *path)
{
    cJSON *root = cJSON_Parse(base), *copy = cJSON_Duplicate(root, 1);
    sl_error err;
    ck_assert_int_eq(js_set(root, assignment, &err), -1);
    ck_assert_str_eq(err.message, msg);
    ck_assert_str_eq(err.path, path);
    ck_assert_str_eq(err.file, "--set");
    ck_assert_int_eq(err.line, 0);
    ck_assert_msg(cJSON_Compare(root, copy, 1), "%s changed the tree", assignment);
    cJSON_Delete(root);
    cJSON_Delete(copy);
}

START_TEST(set_object_keys)
{
    expect_set("render.width=800",
               "{\"render\": {\"width\": 800}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
    expect_set("render.samples=[2]",
               "{\"render\": {\"width\": 640, \"samples\": [2]}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
}
END_TEST

START_TEST(set_creates_intermediate_objects)
{
    expect_set("camera.up.hint=null",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3],"
               " \"camera\": {\"up\": {\"hint\": null}}}");
}
END_TEST

START_TEST(set_array_index_and_append)
{
    expect_set("lights.1.color=[1, 0, 0]",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\", \"color\": [1, 0, 0]}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
    expect_set("lights.0=5",
               "{\"render\": {\"width\": 640}, \"lights\": [5, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
    expect_set("lights.2={\"type\": \"directional\"}",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}, {\"type\": \"directional\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
}
END_TEST

START_TEST(set_array_element_by_name)
{
    expect_set("objects.teapot.scale=2",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\", \"scale\": 2}, 3]}");
    expect_set("objects.bunny={}",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{}, {\"name\": \"teapot\"}, 3]}");
}
END_TEST

START_TEST(set_bare_word_is_string)
{
    expect_set("render.shading=flat",
               "{\"render\": {\"width\": 640, \"shading\": \"flat\"}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
    expect_set("out= out/x #1.png \t",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3], \"out\": \"out/x #1.png\"}");
    expect_set("render.width= \"640\" ",
               "{\"render\": {\"width\": \"640\"}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
    expect_set("e=",
               "{\"render\": {\"width\": 640}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3], \"e\": \"\"}");
}
END_TEST

START_TEST(set_error_malformed_assignment)
{
    expect_set_error("render.width", "'render.width': expected PATH=VALUE", "");
    expect_set_error("=5", "'=5': empty path before '='", "");
    expect_set_error("render..width=5", "'render..width': empty component in the path", "");
    expect_set_error("render.=5", "'render.': empty component in the path", "");
}
END_TEST

START_TEST(set_error_no_such_element)
{
    expect_set_error("lights.5=1", "lights.5: no such element (lights has 2)", "lights.5");
    expect_set_error("lights.2.color=1", "lights.2: no such element (lights has 2)", "lights.2");
}
END_TEST

START_TEST(set_error_no_named_object)
{
    expect_set_error("objects.bunyn.rotate=[0, 90, 0]",
                     "objects.bunyn: no object named 'bunyn' in objects (did you mean 'bunny'?)",
                     "objects.bunyn");
    expect_set_error("objects.dragon=1", "objects.dragon: no object named 'dragon' in objects",
                     "objects.dragon");
}
END_TEST

START_TEST(set_error_not_an_object)
{
    expect_set_error("render.width.x=1", "render.width: is a number, not an object", "render.width");
    expect_set_error("lights.0.type.x.y=1", "lights.0.type: is a string, not an object", "lights.0.type");
    expect_set_error("objects.2.x=1", "objects.2: is a number, not an object", "objects.2");
}
END_TEST

/* A value that starts like JSON is JSON, or an error that says where it
 * stops being JSON; only a value that does not is a bare word. */
START_TEST(set_value_that_starts_like_json_must_be_json)
{
    expect_set_error("lights.0.color=[1, 0", "the value '[1, 0' is not JSON: unexpected end "
                     "of file: unclosed '[' (opened at 1:1) (at character 6)", "");
    expect_set_error("render.width=-x", "the value '-x' is not JSON: syntax error: invalid "
                     "number '-x' (at character 1)", "");
    expect_set_error("render.width=\"640", "the value '\"640' is not JSON: unterminated "
                     "string (truncated?) (at character 1)", "");
    expect_set_error("render.alpha=true false", "the value 'true false' is not JSON: syntax "
                     "error: unexpected 'false' after the end of the JSON value (at character 6)", "");
    expect_set("render.shading=truecolor",
               "{\"render\": {\"width\": 640, \"shading\": \"truecolor\"}, \"lights\": [{\"type\": \"point\"}, {\"type\": \"spot\"}],"
               " \"objects\": [{\"name\": \"bunny\"}, {\"name\": \"teapot\"}, 3]}");
}
END_TEST

/* Checks that js_resolve_path(assignment) on base gives want and rc. */
static void expect_resolved(const char *assignment, size_t size, int rc,
                            const char *want)
{
    cJSON *root = cJSON_Parse(base);
    char out[256];
    ck_assert_uint_le(size, sizeof out);
    ck_assert_int_eq(js_resolve_path(root, assignment, out, size), rc);
    ck_assert_str_eq(out, want);
    cJSON_Delete(root);
}

START_TEST(resolve_names_elements_by_index)
{
    expect_resolved("objects.teapot.scale=2", 256, 0, "objects.1.scale");
    expect_resolved("objects.bunny={}", 256, 0, "objects.0");
}
END_TEST

START_TEST(resolve_keeps_indices)
{
    expect_resolved("lights.1.color=[1, 0, 0]", 256, 0, "lights.1.color");
    expect_resolved("lights.01.type=spot", 256, 0, "lights.1.type");
    /* an append: the new element is the first component not there */
    expect_resolved("lights.2={\"type\": \"directional\"}", 256, 0, "lights.2");
}
END_TEST

/* Everything from the first new component on is the override's own. */
START_TEST(resolve_cut_after_first_new_component)
{
    expect_resolved("camera.up.hint=null", 256, 0, "camera");
    expect_resolved("render.samples.x=1", 256, 0, "render.samples");
    expect_resolved("render.width.x.y=1", 256, 0, "render.width.x");
    expect_resolved("objects.dragon.scale=2", 256, 0, "objects.dragon");
}
END_TEST

/* Not an override: js_set refuses it, and nothing is resolved. */
START_TEST(resolve_nothing_without_value)
{
    expect_resolved("objects.teapot", 256, 0, "");
    expect_resolved("", 256, 0, "");
}
END_TEST

/* out ends before the first component that does not fit, also when an
 * index is longer than the name it replaces. */
START_TEST(resolve_fails_when_out_too_small)
{
    cJSON *root = cJSON_Parse("{\"list\": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, {\"name\": \"k\"}]}");
    char out[16];
    expect_resolved("objects.teapot.scale=2", 16, 0, "objects.1.scale");
    expect_resolved("objects.teapot.scale=2", 15, -1, "objects.1");
    expect_resolved("objects.teapot.scale=2", 9, -1, "objects");
    expect_resolved("objects.teapot.scale=2", 1, -1, "");
    ck_assert_int_eq(js_resolve_path(root, "list.k=1", out, 8), 0);
    ck_assert_str_eq(out, "list.10");
    ck_assert_int_eq(js_resolve_path(root, "list.k=1", out, 7), -1);
    ck_assert_str_eq(out, "list");
    cJSON_Delete(root);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("json");
    ts_add(s, "comments_both_kinds_blanked", comments_both_kinds_blanked, 0);
    ts_add(s, "comments_inside_strings_untouched",
           comments_inside_strings_untouched, 0);
    ts_add(s, "comments_unterminated_block_reported",
           comments_unterminated_block_reported, 0);
    ts_add(s, "comments_keep_columns_of_multibyte_text",
           comments_keep_columns_of_multibyte_text, 0);
    ts_add(s, "fault_empty_file", fault_empty_file, 0);
    ts_add(s, "fault_binary_data", fault_binary_data, 0);
    ts_add(s, "fault_truncated", fault_truncated, 0);
    ts_add(s, "fault_unexpected_token", fault_unexpected_token, 0);
    ts_add(s, "fault_trailing_comma", fault_trailing_comma, 0);
    ts_add(s, "fault_missing_comma", fault_missing_comma, 0);
    ts_add(s, "fault_missing_colon_or_value", fault_missing_colon_or_value, 0);
    ts_add(s, "fault_single_quotes", fault_single_quotes, 0);
    ts_add(s, "fault_unquoted_words", fault_unquoted_words, 0);
    ts_add(s, "fault_invalid_escape", fault_invalid_escape, 0);
    ts_add(s, "fault_trailing_garbage", fault_trailing_garbage, 0);
    ts_add(s, "fault_nesting_too_deep", fault_nesting_too_deep, 0);
    ts_add(s, "load_reads_file", load_reads_file, 0);
    ts_add(s, "load_reports_unreadable_file", load_reports_unreadable_file, 0);
    ts_add(s, "line_col_counts_utf8_characters",
           line_col_counts_utf8_characters, 0);
    ts_add(s, "line_col_skips_byte_order_mark",
           line_col_skips_byte_order_mark, 0);
    ts_add(s, "locate_nested_keys", locate_nested_keys, 0);
    ts_add(s, "locate_array_indices", locate_array_indices, 0);
    ts_add(s, "locate_want_key", locate_want_key, 0);
    ts_add(s, "locate_escaped_keys", locate_escaped_keys, 0);
    ts_add(s, "locate_missing_path_gives_ancestor",
           locate_missing_path_gives_ancestor, 0);
    ts_add(s, "locate_member_key_and_value", locate_member_key_and_value, 0);
    ts_add(s, "locate_member_fails_when_not_in_text",
           locate_member_fails_when_not_in_text, 0);
    ts_add(s, "suggest_near_words", suggest_near_words, 0);
    ts_add(s, "suggest_far_words", suggest_far_words, 0);
    ts_add(s, "suggest_ties_take_first", suggest_ties_take_first, 0);
    ts_add(s, "set_object_keys", set_object_keys, 0);
    ts_add(s, "set_creates_intermediate_objects",
           set_creates_intermediate_objects, 0);
    ts_add(s, "set_array_index_and_append", set_array_index_and_append, 0);
    ts_add(s, "set_array_element_by_name", set_array_element_by_name, 0);
    ts_add(s, "set_bare_word_is_string", set_bare_word_is_string, 0);
    ts_add(s, "set_error_malformed_assignment",
           set_error_malformed_assignment, 0);
    ts_add(s, "set_error_no_such_element", set_error_no_such_element, 0);
    ts_add(s, "set_error_no_named_object", set_error_no_named_object, 0);
    ts_add(s, "set_error_not_an_object", set_error_not_an_object, 0);
    ts_add(s, "set_value_that_starts_like_json_must_be_json",
           set_value_that_starts_like_json_must_be_json, 0);
    ts_add(s, "resolve_names_elements_by_index",
           resolve_names_elements_by_index, 0);
    ts_add(s, "resolve_keeps_indices", resolve_keeps_indices, 0);
    ts_add(s, "resolve_cut_after_first_new_component",
           resolve_cut_after_first_new_component, 0);
    ts_add(s, "resolve_nothing_without_value",
           resolve_nothing_without_value, 0);
    ts_add(s, "resolve_fails_when_out_too_small",
           resolve_fails_when_out_too_small, 0);
    return ts_run(s);
}
