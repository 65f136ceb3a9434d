/* Unit tests of the asset registry (src/asset.c): one entry per file and
 * load options, however the path is spelt; each loaded once; failures
 * kept; files listed once for make. Files are written into
 * $BUILD/tests/tmp/asset. Run from the project root. */
#include <check.h>
#include <pthread.h>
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
static pthread_mutex_t count_lock = PTHREAD_MUTEX_INITIALIZER;

/* Loads a file by handing back a copy of its path; "bad" files fail.
 * Counted under a lock: ast_prefetch loads on threads. */
static void *load_copy(ast_entry *e)
{
    pthread_mutex_lock(&count_lock);
    loads++;
    pthread_mutex_unlock(&count_lock);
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

/* A request for file name in tmp, as a mesh with 180 degrees, into buf. */
static ast_request mesh_request(char *buf, size_t size, const char *name)
{
    ast_request q;
    at(buf, size, name);
    q.kind = AST_MESH;
    q.path = buf;
    q.opt = smooth180;
    q.load = load_copy;
    return q;
}

/* Mesh files a and b written into tmp, their paths into p and their
 * requests into q; the counters zeroed and r a new registry of threads
 * threads. */
static void two_files(ast_registry *r, int threads, const char *a, const char *b,
                      char p[2][600], ast_request q[2])
{
    ck_assert_int_eq(tp_write(at(p[0], sizeof p[0], a), "v 0 0 0\n"), 0);
    ck_assert_int_eq(tp_write(at(p[1], sizeof p[1], b), "v 0 0 0\n"), 0);
    q[0] = mesh_request(p[0], sizeof p[0], a);
    q[1] = mesh_request(p[1], sizeof p[1], b);
    loads = frees = 0;
    ast_init(r, free_copy);
    r->threads = threads;
}

START_TEST(files_loaded_ahead_are_found_as_just_added)
{
    /* three requests, two of them one file spelt two ways: two loads;
     * ast_get then finds each loaded, added the first time it asks */
    ast_registry r;
    ast_request q[3];
    ast_entry *e;
    int added;
    char p[3][600];
    two_files(&r, 2, "ahead/a.obj", "ahead/b.obj", p, q);
    q[2] = mesh_request(p[2], sizeof p[2], "ahead/../ahead/a.obj");
    ast_prefetch(&r, q, 3);
    ck_assert_int_eq(loads, 2);
    ck_assert_uint_eq(r.n, 2);
    e = ast_get(&r, AST_MESH, p[2], &smooth180, load_copy, &added);
    ck_assert_int_eq(added, 1);
    ck_assert_str_eq(e->data, p[0]);
    ck_assert_int_eq(e->threads, 2);
    ck_assert_ptr_eq(ast_get(&r, AST_MESH, p[0], &smooth180, load_copy, &added), e);
    ck_assert_int_eq(added, 0);
    ck_assert_int_eq(loads, 2);
    ast_free(&r);
    ck_assert_int_eq(frees, 2);
}
END_TEST

START_TEST(a_file_that_fails_ahead_is_loaded_again_when_asked_for)
{
    /* its failure is not kept: ast_get loads it itself, and reports */
    ast_registry r;
    ast_request q[2];
    ast_entry *e;
    int added;
    char p[2][600];
    two_files(&r, 2, "ahead/c.obj", "ahead/bad.obj", p, q);
    ast_prefetch(&r, q, 2);
    ck_assert_int_eq(loads, 2);
    ck_assert_uint_eq(r.n, 1);
    e = ast_get(&r, AST_MESH, p[1], &smooth180, load_copy, &added);
    ck_assert_int_eq(added, 1);
    ck_assert_ptr_null(e->data);
    ck_assert_str_eq(e->failure.message, "cannot load");
    ck_assert_int_eq(loads, 3);
    ast_free(&r);
}
END_TEST

START_TEST(files_loaded_ahead_and_never_asked_for_are_dropped)
{
    ast_registry r;
    ast_request q[2];
    int added;
    char p[2][600];
    two_files(&r, 2, "ahead/d.obj", "ahead/e.obj", p, q);
    ast_prefetch(&r, q, 2);
    ast_get(&r, AST_MESH, p[1], &smooth180, load_copy, &added);
    ast_drop_unclaimed(&r);
    ck_assert_int_eq(frees, 1);
    ck_assert_uint_eq(r.n, 1);
    /* make is told only of the file the scene used */
    ck_assert_str_eq(ast_file(&r, 0), p[1]);
    ck_assert_ptr_null(ast_file(&r, 1));
    ast_free(&r);
    ck_assert_int_eq(frees, 2);
}
END_TEST

START_TEST(loading_ahead_needs_two_threads_and_two_new_files)
{
    ast_registry r;
    ast_request q[2];
    int added;
    char p[2][600];
    two_files(&r, 1, "ahead/f.obj", "ahead/g.obj", p, q);
    ast_prefetch(&r, q, 2);
    ck_assert_int_eq(loads, 0);
    ck_assert_uint_eq(r.n, 0);
    /* with one of the two loaded already, the other is left to ast_get,
     * which loads it on all the threads */
    r.threads = 2;
    ast_get(&r, AST_MESH, p[0], &smooth180, load_copy, &added);
    ast_prefetch(&r, q, 2);
    ck_assert_int_eq(loads, 1);
    ck_assert_uint_eq(r.n, 1);
    ast_free(&r);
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
    ts_add(s, "files_loaded_ahead_are_found_as_just_added",
           files_loaded_ahead_are_found_as_just_added, 0);
    ts_add(s, "a_file_that_fails_ahead_is_loaded_again_when_asked_for",
           a_file_that_fails_ahead_is_loaded_again_when_asked_for, 0);
    ts_add(s, "files_loaded_ahead_and_never_asked_for_are_dropped",
           files_loaded_ahead_and_never_asked_for_are_dropped, 0);
    ts_add(s, "loading_ahead_needs_two_threads_and_two_new_files",
           loading_ahead_needs_two_threads_and_two_new_files, 0);
    return ts_run(s);
}
