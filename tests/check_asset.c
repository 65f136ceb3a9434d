/* Unit tests of the asset registry (src/asset.c): one entry per file and
 * load options, however the path is spelt; each loaded once; failures
 * kept; files listed once for make. Files are written into
 * $BUILD/tests/tmp/asset. Run from the project root. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "asset.h"
#include "error.h"
#include "testpng.h"
#include "testsuite.h"

static char tmp[512];

/* tmp/name, in a buffer of the caller's. */
static const char *at(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", tmp, name);
    return buf;
}

static int loads, frees;

/* Loads a file by handing back a copy of its path; "bad" files fail. */
static void *load_copy(ast_entry *e)
{
    loads++;
    if (strstr(e->path, "bad")) {
        err_set(&e->failure, e->path, 1, 0, NULL, "cannot load");
        return NULL;
    }
    return strdup(e->path);
}

static void free_copy(ast_kind kind, void *data)
{
    (void)kind;
    frees++;
    free(data);
}

static const ast_options smooth180 = {180.0f, 0}, smooth30 = {30.0f, 0};

START_TEST(a_file_is_loaded_once_however_it_is_spelt)
{
    ast_registry r;
    ast_entry *a, *b;
    int added;
    char p[600], q[600];
    ck_assert_int_eq(tp_write(at(p, sizeof p, "m/one.obj"), "v 0 0 0\n"), 0);
    loads = frees = 0;
    ast_init(&r, free_copy);
    a = ast_get(&r, AST_MESH, p, &smooth180, load_copy, &added);
    ck_assert_int_eq(added, 1);
    b = ast_get(&r, AST_MESH, at(q, sizeof q, "m/../m/./one.obj"), &smooth180, load_copy, &added);
    ck_assert_int_eq(added, 0);
    ck_assert_ptr_eq(a, b);
    ck_assert_int_eq(loads, 1);
    ast_free(&r);
    ck_assert_int_eq(frees, 1);
}
END_TEST

START_TEST(other_load_options_are_another_asset)
{
    ast_registry r;
    ast_entry *a, *b;
    int added;
    char p[600];
    ck_assert_int_eq(tp_write(at(p, sizeof p, "m/two.obj"), "v 0 0 0\n"), 0);
    loads = 0;
    ast_init(&r, free_copy);
    a = ast_get(&r, AST_MESH, p, &smooth180, load_copy, &added);
    b = ast_get(&r, AST_MESH, p, &smooth30, load_copy, &added);
    ck_assert_int_eq(added, 1);
    ck_assert_ptr_ne(a, b);
    ck_assert_int_eq(loads, 2);
    /* make needs the file once */
    ck_assert_str_eq(ast_file(&r, 0), p);
    ck_assert_ptr_null(ast_file(&r, 1));
    ast_free(&r);
}
END_TEST

START_TEST(a_failed_file_keeps_its_error_and_is_not_retried)
{
    ast_registry r;
    ast_entry *a, *b;
    int added;
    char p[600];
    at(p, sizeof p, "m/bad.obj");
    loads = frees = 0;
    ast_init(&r, free_copy);
    a = ast_get(&r, AST_MESH, p, &smooth180, load_copy, &added);
    ck_assert_ptr_null(a->data);
    ck_assert_str_eq(a->failure.message, "cannot load");
    b = ast_get(&r, AST_MESH, p, &smooth180, load_copy, &added);
    ck_assert_ptr_eq(a, b);
    ck_assert_int_eq(added, 0);
    ck_assert_int_eq(loads, 1);
    ck_assert_str_eq(ast_file(&r, 0), p);
    ast_free(&r);
    ck_assert_int_eq(frees, 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("asset");
    ts_dir("tmp/asset", tmp, sizeof tmp);
    ts_add(s, "a_file_is_loaded_once_however_it_is_spelt",
           a_file_is_loaded_once_however_it_is_spelt, 0);
    ts_add(s, "other_load_options_are_another_asset",
           other_load_options_are_another_asset, 0);
    ts_add(s, "a_failed_file_keeps_its_error_and_is_not_retried",
           a_failed_file_keeps_its_error_and_is_not_retried, 0);
    return ts_run(s);
}
