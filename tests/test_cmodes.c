/* test_cmodes.c: the complex modes' refusal of an eigenvector matrix too ill-conditioned to
 * invert (the shock's modal participations are V^-1 b). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <string.h>
#include "solve/cmodes.h"
#include "core/error.h"

/* n uncoupled unit oscillators m = 1, k = w^2, c = 2 zeta w. */
static vibopt_status decompose(size_t n, double w, double zeta, vo_cmodes **out, char *msg)
{
    double M[36] = {0}, K[36] = {0}, C[36] = {0};
    for (size_t i = 0; i < n; i++) {
        M[i * n + i] = 1;
        K[i * n + i] = w * w;
        C[i * n + i] = 2 * zeta * w;
    }
    *out = vo_cmodes_create(n);
    assert_non_null(*out);
    return vo_cmodes_compute(*out, M, K, C, msg);
}

/* Exactly critical damping: a double eigenvalue with one eigenvector, V singular to
 * rounding. Refused, the threshold and the remedy stated. */
static void cmodes_should_refuse_exactly_critical_damping(void **state)
{
    (void)state;
    char msg[VO_ERRMSG_MAX] = "";
    vo_cmodes *cm = NULL;
    assert_int_equal(decompose(3, 1, 1, &cm, msg), VIBOPT_ENUMERIC);
    assert_true(cm->rcond <= 1e-13);
    if (!strstr(msg, "reciprocal condition number") || !strstr(msg, "<= 1e-13") ||
        !strstr(msg, "critically damped") || !strstr(msg, "damping")) {
        print_error("message: %s\n", msg);
        fail();
    }
    vo_cmodes_free(cm);
}

/* Light damping: distinct eigenvalues, V well conditioned; the eigenvalues are the SDOF
 * closed form -zeta w +- i w sqrt(1 - zeta^2). */
static void cmodes_should_accept_light_damping_at_the_closed_form(void **state)
{
    (void)state;
    char msg[VO_ERRMSG_MAX] = "";
    vo_cmodes *cm = NULL;
    double w = 2 * 3.14159265358979 * 7.31, zeta = 0.083;
    assert_int_equal(decompose(2, w, zeta, &cm, msg), VIBOPT_OK);
    assert_true(cm->rcond > 1e-3);
    assert_int_equal(cm->nm, 2);
    for (size_t m = 0; m < cm->nm; m++) {
        double complex want = -zeta * w + I * w * sqrt(1 - zeta * zeta);
        assert_true(cabs(cm->lam[m] - want) <= 1e-10 * w);
    }
    vo_cmodes_free(cm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cmodes_should_refuse_exactly_critical_damping),
        cmocka_unit_test(cmodes_should_accept_light_damping_at_the_closed_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
