/* test_api.c: the library's examples, the README's (its "The library in ten lines of C")
 * and libvibopt(3)'s sweep.c (both extracted by the Makefile), compiled and run against the
 * public API only, and the prism through the same API. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include "vibopt.h"

/* each example is a whole program: its main becomes a function here */
int readme_example_main(int argc, char **argv);
int sweep_example_main(int argc, char **argv);
#define main readme_example_main
#include "readme_example.c"
#undef main
#define main sweep_example_main
#define failed sweep_failed   /* the programs are one translation unit here */
#include "sweep_example.c"
#undef failed
#undef main

static int run_example(const char *path, const char *mount)
{
    char prog[] = "sweep", file[256], name[64];
    snprintf(file, sizeof file, "%s", path);
    snprintf(name, sizeof name, "%s", mount);
    char *argv[] = {prog, file, name, NULL};
    return sweep_example_main(3, argv);
}

static int run_readme(const char *path)
{
    char prog[] = "modes", file[256];
    snprintf(file, sizeof file, "%s", path);
    char *argv[] = {prog, file, NULL};
    return readme_example_main(path ? 2 : 1, argv);
}

static void sweep_example_should_sweep_and_optimise_the_engine(void **state)
{
    (void)state;
    assert_int_equal(run_example("../problems/engine.problem", "front-left"), 0);
    assert_int_equal(run_example("../problems/engine.problem", "no-such-mount"), 1);
    assert_int_equal(run_example("bad/neg-mass.problem", "front-left"), 1);
}

static void readme_example_should_print_the_modes(void **state)
{
    (void)state;
    assert_int_equal(run_readme("../problems/prism.problem"), 0);
    assert_int_equal(run_readme("bad/neg-mass.problem"), 1);
    assert_int_equal(run_readme(NULL), 2);
}

/* The library example of earlier READMEs: load, analyse, read the modes. */
static int analyse_prism(const char *path, double *lowest_hz)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK) {
        vibopt_problem_free(p);
        return 1;
    }
    vibopt_analysis *a = vibopt_analysis_create(p);
    vibopt_status st = vibopt_analysis_run(a, p);
    if (st == VIBOPT_OK)
        *lowest_hz = vibopt_analysis_modes(a)->freq_hz[0];
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    return st == VIBOPT_OK ? 0 : 1;
}

static void api_should_analyse_the_prism(void **state)
{
    (void)state;
    double f = 0;
    assert_int_equal(analyse_prism("../problems/prism.problem", &f), 0);
    assert_true(fabs(f - sqrt(40.0) / (2 * 3.14159265358979323846)) < 1e-9);
    assert_int_equal(analyse_prism("bad/neg-mass.problem", &f), 1);
}

/* LAPACK's error hooks, counting: an argument error reaching LAPACK is a library defect. */
__attribute__((visibility("default"))) void xerbla_(const char *name, const int *info,
                                                    size_t len);
__attribute__((visibility("default"))) void LAPACKE_xerbla(const char *name, int info);
static int lapack_errors;
void xerbla_(const char *name, const int *info, size_t len)
{
    (void)name, (void)info, (void)len;
    lapack_errors++;
}
void LAPACKE_xerbla(const char *name, int info)
{
    (void)name, (void)info;
    lapack_errors++;
}

/* A problem never loaded (no bodies): every create refuses it (NULL) without handing
 * LAPACK an empty matrix (DSYEV with n = 0 printed "parameter number 5 had an illegal
 * value"). */
static void an_empty_problem_should_be_refused_quietly(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    lapack_errors = 0;
    assert_null(vibopt_analysis_create(p));
    assert_null(vibopt_system_create(p));
    assert_null(vibopt_static_create(p));
    assert_null(vibopt_shock_create(p));
    assert_null(vibopt_harmonic_create(p));
    assert_null(vibopt_objective_create(p));
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    if (h)
        vibopt_optimize_free(h);
    assert_int_equal(lapack_errors, 0);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sweep_example_should_sweep_and_optimise_the_engine),
        cmocka_unit_test(readme_example_should_print_the_modes),
        cmocka_unit_test(api_should_analyse_the_prism),
        cmocka_unit_test(an_empty_problem_should_be_refused_quietly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
