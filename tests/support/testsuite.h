/* Building and running the Check suites of the tests (ts_): one TCase per
 * test, named for the behaviour, the runner that main() returns, tests
 * skipped where they cannot run, and the folders the tests write in. */
#ifndef TESTSUITE_H
#define TESTSUITE_H

#include <stddef.h>
#include <check.h>

/* Adds t to s in a TCase of its own called name. timeout is in seconds;
 * 0 keeps Check's default (CK_DEFAULT_TIMEOUT), which a tcase_set_timeout
 * of 0 would not: Check reads 0 as no limit at all. */
void ts_add(Suite *s, const char *name, const TTest *t, int timeout);

/* As ts_add, but t runs n times, as _i = 0 .. n - 1. */
void ts_add_loop(Suite *s, const char *name, const TTest *t, int timeout,
                 int n);

/* Adds no test for name but reports its n checks as skipped, for why,
 * on a line that tests/run.sh counts: "skipped: NAME, N checks: WHY". For
 * tests that cannot run here, such as those of the shared models when
 * ../shared is absent: they count neither as passed nor as failed. */
void ts_skip(const char *name, int n, const char *why);

/* The build directory of this run, as make passes it in $BUILD (build,
 * or build-san for the sanitizer run); build when $BUILD is unset. */
const char *ts_build(void);

/* Makes the folder $BUILD/tests/SUB, parents included, and writes its path
 * into buf of size bytes; returns buf. Every file the tests write is under
 * such a folder, so that runs from two build directories, which may go at
 * the same time, share none. Exits when the folder cannot be made. */
const char *ts_dir(const char *sub, char *buf, size_t size);

/* The scene of text, loaded from memory under name (relative paths from
 * the current directory), or the test fails. */
struct sl_scene *ts_scene(const char *name, const char *text);

/* Runs every test of s with CK_NORMAL output and frees s; returns the
 * exit status for main(): EXIT_SUCCESS, or EXIT_FAILURE when any test
 * failed. */
int ts_run(Suite *s);

#endif
