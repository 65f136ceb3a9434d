/* Building and running the Check suites of the tests. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "scanlit.h"
#include "testsuite.h"

/* Creates the TCase name in s, with timeout seconds unless 0; returns it
 * for its test to be added. */
static TCase *new_case(Suite *s, const char *name, int timeout)
{
    TCase *tc = tcase_create(name);
    if (timeout > 0) tcase_set_timeout(tc, timeout);
    suite_add_tcase(s, tc);
    return tc;
}

/* Adds t alone in a new TCase name of s. */
void ts_add(Suite *s, const char *name, const TTest *t, int timeout)
{
    tcase_add_test(new_case(s, name, timeout), t);
}

/* Adds t, looped over _i = 0 .. n - 1, alone in a new TCase name of s. */
void ts_add_loop(Suite *s, const char *name, const TTest *t, int timeout,
                 int n)
{
    tcase_add_loop_test(new_case(s, name, timeout), t, 0, n);
}

/* Flushed at once: the tests' processes, forked later, would print what
 * is still buffered again. */
void ts_skip(const char *name, int n, const char *why)
{
    printf("skipped: %s, %d check%s: %s\n", name, n, n == 1 ? "" : "s", why);
    fflush(stdout);
}

const char *ts_build(void)
{
    const char *build = getenv("BUILD");
    return build && *build ? build : "build";
}

/* mkdir -p: each component of the path in turn, cut at its '/'. */
const char *ts_dir(const char *sub, char *buf, size_t size)
{
    int n = snprintf(buf, size, "%s/tests/%s", ts_build(), sub);
    char *p = buf;
    if (n < 0 || (size_t)n >= size) {
        fprintf(stderr, "%s/tests/%s: path too long\n", ts_build(), sub);
        exit(EXIT_FAILURE);
    }
    do {
        char saved;
        p += strspn(p, "/");
        p += strcspn(p, "/");
        saved = *p;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "cannot create %s: %s\n", buf, strerror(errno));
            exit(EXIT_FAILURE);
        }
        *p = saved;
    } while (*p);
    return buf;
}

/* The diagnostics go: a scene that fails to load fails the test. */
struct sl_scene *ts_scene(const char *name, const char *text)
{
    sl_diag d;
    sl_scene *s;
    sl_diag_init(&d);
    s = sl_scene_load_string(name, text, strlen(text), NULL, NULL, &d);
    ck_assert_msg(s != NULL, "%s: %s", name, d.count ? d.items[0].message : "");
    sl_diag_free(&d);
    return s;
}

/* Runs s (the runner takes and frees it); returns main()'s exit status. */
int ts_run(Suite *s)
{
    SRunner *sr = srunner_create(s);
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
