/* test_robust.c: numerical robustness of assembly, modal and static analysis. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>
#include "vibopt/analysis.h"
#include "vibopt/results.h"
#include "fixture.h"

/* Residual || K phi - w^2 M phi || / (||K|| ||phi||) and KED column sums, every mode. */
static void check_modes(const vibopt_analysis *a, double tol)
{
    const vibopt_system *s = vibopt_analysis_system(a);
    const vibopt_modes *r = vibopt_analysis_modes(a);
    size_t n = r->n;
    double knorm = 0;
    for (size_t i = 0; i < n * n; i++)
        knorm = fmax(knorm, fabs(s->K[i]));
    for (size_t m = 0; m < n; m++) {
        double sum = 0, res = 0, pn = 0;
        assert_true(isfinite(r->freq_hz[m]));
        for (size_t k = 0; k < n; k++) {
            sum += r->ked[m * n + k];
            double kp = 0, mp = 0;
            for (size_t j = 0; j < n; j++) {
                kp += s->K[j * n + k] * r->phi[m * n + j];
                mp += s->M[j * n + k] * r->phi[m * n + j];
            }
            res = fmax(res, fabs(kp - r->omega2[m] * mp));
            pn = fmax(pn, fabs(r->phi[m * n + k]));
        }
        assert_true(fabs(sum - 1) < 1e-9);
        assert_true(res <= tol * knorm * pn);
    }
}

static void modal_should_resolve_stiffness_ratio_of_1e9(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    for (size_t m = 0; m < 4; m++)
        p->mounts[m].k[2] = 3e13; /* 1e9 times the shear stiffness */
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *r = vibopt_analysis_modes(a);
    double fx = sqrt(4e4 / 1000) / (2 * VO_PI);
    assert_int_equal(r->dominant[0], 0);
    assert_true(fabs(r->freq_hz[0] - fx) <= 1e-7 * fx);
    check_modes(a, 1e-10);
    vibopt_analysis_free(a);
    /* and between mounts: two of them 1e9 times stiffer than the other two */
    for (size_t m = 0; m < 4; m++)
        for (int k = 0; k < 3; k++)
            p->mounts[m].k[k] = (m < 2 ? 1e9 : 1.0) * (1e4 + 1e4 * k);
    a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    check_modes(a, 1e-10);
    const vibopt_modes *r2 = vibopt_analysis_modes(a);
    assert_true(r2->freq_hz[0] > 0 && isfinite(r2->freq_hz[5]));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void modal_should_handle_one_gram_on_one_hundred_tonnes(void **state)
{
    (void)state;
    vibopt_problem *p = fx_with_weight(fx_problem(2, 8));
    fx_body(p, 0, "block", 1e5, 0, 0, 0, 2e4, 3e4, 4e4);
    fx_body(p, 1, "sensor", 1e-3, 0.5, 0.2, 1.0, 1e-8, 2e-8, 3e-8);
    for (size_t i = 0; i < 4; i++) {
        double x = (i & 1) ? 1.2 : -1.1, y = (i & 2) ? 0.9 : -0.8;
        char nm[8] = {'g', (char)('0' + i), 0}, nb[8] = {'s', (char)('0' + i), 0};
        fx_mount(p, i, nm, 0, VO_GROUND, FX_V3(x, y, -0.5), FX_V3(2e7, 2e7, 5e7), NULL);
        fx_mount(p, 4 + i, nb, 1, 0, FX_V3(0.5 + 0.01 * x, 0.2 + 0.01 * y, 1.0), FX_V3(40, 50, 60),
                 NULL);
    }
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    check_modes(a, 1e-9);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void analysis_should_warn_about_nearly_unrestrained_dof(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    /* almost nothing holds the body along x: a 0.001 Hz mode, K still solvable (rcond
     * about 1e-7) */
    for (size_t m = 0; m < 4; m++)
        p->mounts[m].k[0] = 1e-2;
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_true(vibopt_analysis_warning_count(a) >= 1);
    assert_non_null(strstr(vibopt_analysis_warning(a, 0), "prism.x"));
    vibopt_analysis_free(a);
    /* 1e-7 N/m: rcond below 1e-12, so the static solve is refused, naming the DOF */
    for (size_t m = 0; m < 4; m++)
        p->mounts[m].k[0] = 1e-7;
    a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_ESINGULAR);
    assert_non_null(strstr(vibopt_analysis_errmsg(a), "prism.x"));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* "nan"/"inf" where a JSON value would start (not inside a word such as "dominant"). */
static int has_number_token(const char *buf, const char *tok)
{
    for (const char *s = strstr(buf, tok); s; s = strstr(s + 1, tok))
        if (s > buf && strchr(" [:,-", s[-1]))
            return 1;
    return 0;
}

static void results_should_never_contain_nan_or_infinity(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    vibopt_run run = {p, p, a, NULL, NULL, 1, NULL, 1, NULL, NULL, NULL};
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vibopt_results_fprint(&run, f);
    fclose(f);
    assert_true(len > 100);
    assert_false(has_number_token(buf, "nan") || has_number_token(buf, "inf"));
    /* the prism is unloaded in rotation: no centre of rotation, written as null */
    assert_non_null(strstr(buf, "\"center_of_rotation\": null"));
    free(buf);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(modal_should_resolve_stiffness_ratio_of_1e9),
        cmocka_unit_test(modal_should_handle_one_gram_on_one_hundred_tonnes),
        cmocka_unit_test(analysis_should_warn_about_nearly_unrestrained_dof),
        cmocka_unit_test(results_should_never_contain_nan_or_infinity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
