/* Building and running the Check suites of the tests. */
#include <stdlib.h>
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
