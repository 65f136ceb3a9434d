/* Building and running the Check suites of the tests (ts_): one TCase per
 * test, named for the behaviour, and the runner that main() returns. */
#ifndef TESTSUITE_H
#define TESTSUITE_H

#include <check.h>

/* Adds t to s in a TCase of its own called name. timeout is in seconds;
 * 0 keeps Check's default (CK_DEFAULT_TIMEOUT), which a tcase_set_timeout
 * of 0 would not: Check reads 0 as no limit at all. */
void ts_add(Suite *s, const char *name, const TTest *t, int timeout);

/* As ts_add, but t runs n times, as _i = 0 .. n - 1. */
void ts_add_loop(Suite *s, const char *name, const TTest *t, int timeout,
                 int n);

/* Runs every test of s with CK_NORMAL output and frees s; returns the
 * exit status for main(): EXIT_SUCCESS, or EXIT_FAILURE when any test
 * failed. */
int ts_run(Suite *s);

#endif
