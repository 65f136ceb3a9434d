/* The corpus of malformed scenes in tests/bad: each NAME.json must fail to
 * load, and its first message, as sl_error_format writes it, must be the
 * line in NAME.expect. NAME.sets, when present, holds --set overrides, one
 * per line. Files the scenes include or reference are in tests/bad/parts.
 * Run from the project root. */
#include <check.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene.h"
#include "testsuite.h"

#define BAD_DIR "tests/bad"
#define MAX_SETS 8

/* The corpus, listed once in main() before the suite runs. */
static struct dirent **corpus;
static int ncorpus;

static int is_scene(const struct dirent *e)
{
    size_t n = strlen(e->d_name);
    return n > 5 && strcmp(e->d_name + n - 5, ".json") == 0;
}

/* path with its ".json" replaced by ext. */
static void sibling(char *buf, size_t size, const char *name, const char *ext)
{
    snprintf(buf, size, "%s/%.*s%s", BAD_DIR, (int)(strlen(name) - 5), name, ext);
}

/* The first line of path, without its newline; "" when unreadable. */
static void first_line(const char *path, char *buf, size_t size)
{
    FILE *f = fopen(path, "r");
    buf[0] = '\0';
    if (!f) return;
    if (!fgets(buf, (int)size, f)) buf[0] = '\0';
    buf[strcspn(buf, "\n")] = '\0';
    fclose(f);
}

/* Reads the overrides of path into sets; returns how many. */
static size_t read_sets(const char *path, char sets[][256], const char **ptrs)
{
    FILE *f = fopen(path, "r");
    size_t n = 0;
    if (!f) return 0;
    while (n < MAX_SETS && fgets(sets[n], 256, f)) {
        sets[n][strcspn(sets[n], "\n")] = '\0';
        ptrs[n] = sets[n];
        n++;
    }
    fclose(f);
    return n;
}

/* Loads tests/bad/name with its overrides; doc must be NULL, unless the
 * error is a mesh file that cannot be loaded: then the document loads but
 * its frame fails with that same error. */
static void load_bad(const char *name, sl_diag *d)
{
    char path[512], sets_path[512], sets[MAX_SETS][256];
    const char *ptrs[MAX_SETS];
    sl_load_options opt = {0};
    scn_doc *doc;
    snprintf(path, sizeof path, "%s/%s", BAD_DIR, name);
    sibling(sets_path, sizeof sets_path, name, ".sets");
    opt.sets = ptrs;
    opt.nsets = read_sets(sets_path, sets, ptrs);
    doc = scn_load(path, &opt, d);
    if (doc) {
        scn_frame f;
        sl_error e;
        ck_assert_msg(sl_diag_errors(d) > 0, "%s loaded", path);
        ck_assert_msg(scn_frame_build(doc, 0, 1, &f, &e) == -1, "%s renders", path);
        ck_assert_str_eq(e.message, d->items[0].message);
    }
    scn_free(doc);
}

START_TEST(first_message_is_the_expected_one)
{
    const char *name = corpus[_i]->d_name;
    char expect_path[512], expect[1024], got[2048];
    sl_diag d;
    sibling(expect_path, sizeof expect_path, name, ".expect");
    first_line(expect_path, expect, sizeof expect);
    ck_assert_msg(expect[0], "%s has no .expect", name);
    sl_diag_init(&d);
    load_bad(name, &d);
    ck_assert_msg(sl_diag_errors(&d) > 0, "%s: no error reported", name);
    sl_error_format(&d.items[0], got, sizeof got);
    ck_assert_str_eq(got, expect);
    sl_diag_free(&d);
}
END_TEST

START_TEST(corpus_has_forty_scenes)
{
    ck_assert_int_ge(ncorpus, 40);
}
END_TEST

/* The file has three independent mistakes; validation goes on after the
 * first, so a --check run shows all of them, in file order. */
START_TEST(every_error_of_a_file_is_reported)
{
    static const char *const want[] = {
        "tests/bad/three_errors.json:2:23: error: 'width' must be 1..16384, not 0",
        ("tests/bad/three_errors.json:2:37: error: unknown shading 'smooth'; "
         "expected flat, gouraud or phong"),
        "tests/bad/three_errors.json:3:21: error: 'fov' must be > 0 and < 180, not -5"};
    char got[2048];
    sl_diag d;
    size_t i;
    sl_diag_init(&d);
    load_bad("three_errors.json", &d);
    ck_assert_uint_eq(d.count, 3);
    for (i = 0; i < 3; i++) {
        sl_error_format(&d.items[i], got, sizeof got);
        ck_assert_str_eq(got, want[i]);
    }
    sl_diag_free(&d);
}
END_TEST

/* Errors that came from an override carry its text, not a file position,
 * and the JSON path they apply to. */
START_TEST(override_errors_name_the_override)
{
    sl_diag d;
    sl_diag_init(&d);
    load_bad("override_range.json", &d);
    ck_assert_uint_eq(d.count, 1);
    ck_assert_str_eq(d.items[0].file, "--set render.width=0");
    ck_assert_int_eq(d.items[0].line, 0);
    ck_assert_str_eq(d.items[0].path, "render.width");
    sl_diag_free(&d);
}
END_TEST

int main(void)
{
    Suite *s;
    int status, i;
    ncorpus = scandir(BAD_DIR, &corpus, is_scene, alphasort);
    if (ncorpus < 0) {
        fprintf(stderr, "cannot list %s: run from the project root\n", BAD_DIR);
        return 1;
    }
    s = suite_create("bad");
    ts_add_loop(s, "first_message_is_the_expected_one",
                first_message_is_the_expected_one, 0, ncorpus);
    ts_add(s, "corpus_has_forty_scenes", corpus_has_forty_scenes, 0);
    ts_add(s, "every_error_of_a_file_is_reported",
           every_error_of_a_file_is_reported, 0);
    ts_add(s, "override_errors_name_the_override",
           override_errors_name_the_override, 0);
    status = ts_run(s);
    for (i = 0; i < ncorpus; i++) free(corpus[i]);
    free(corpus);
    return status;
}
