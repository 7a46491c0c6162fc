/* test_api.c: the README's library example, compiled and run against the public API only. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include "vibopt.h"

/* --- README example begins --- */
static int analyse_prism(const char *path, double *lowest_hz)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK) {
        fprintf(stderr, "%s\n", vibopt_errmsg(p)); /* FILE:LINE:COLUMN: key: message */
        vibopt_problem_free(p);
        return 1;
    }
    vibopt_analysis *a = vibopt_analysis_create(p);   /* plans every workspace once */
    vibopt_status st = vibopt_analysis_run(a, p);     /* modal, static, shock, harmonic */
    if (st == VIBOPT_OK) {
        const vibopt_modes *m = vibopt_analysis_modes(a);
        *lowest_hz = m->freq_hz[0];
        for (size_t r = 0; r < m->n; r++)
            printf("mode %zu: %.2f Hz, %.0f%% in DOF %zu\n", r + 1, m->freq_hz[r],
                   100 * m->decoupling[r], m->dominant[r]);
    } else {
        fprintf(stderr, "%s: %s\n", vibopt_strerror(st), vibopt_analysis_errmsg(a));
    }
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    return st == VIBOPT_OK ? 0 : 1;
}
/* --- README example ends --- */

static void readme_example_should_analyse_the_prism(void **state)
{
    (void)state;
    double f = 0;
    assert_int_equal(analyse_prism("../problems/prism.problem", &f), 0);
    assert_true(fabs(f - sqrt(40.0) / (2 * 3.14159265358979323846)) < 1e-9);
    assert_int_equal(analyse_prism("bad/neg-mass.problem", &f), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(readme_example_should_analyse_the_prism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
