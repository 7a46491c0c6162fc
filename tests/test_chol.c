/* test_chol.c: the small-matrix Cholesky factor, solve and condition estimate against LAPACK. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include <lapacke.h>
#include "solve/chol.h"

#define NMAX VO_CHOL_SMALL

static uint64_t rng_state = 0x9E3779B97F4A7C15ULL;

static double urand(void) /* xorshift64*, uniform in [-1, 1) */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    uint64_t r = rng_state * 0x2545F4914F6CDD1DULL;
    return 2.0 * ((double)(r >> 11) / 9007199254740992.0) - 1.0;
}

/* K = B B^T + shift I, graded by D K D with D over `decades` decades. */
static void random_spd(size_t n, double shift, double decades, double *K)
{
    double B[NMAX * NMAX], d[NMAX];
    for (size_t k = 0; k < n * n; k++)
        B[k] = urand();
    for (size_t i = 0; i < n; i++)
        d[i] = pow(10.0, 0.5 * decades * urand());
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j <= i; j++) {
            double s = i == j ? shift : 0;
            for (size_t k = 0; k < n; k++)
                s += B[k * n + i] * B[k * n + j];
            K[j * n + i] = K[i * n + j] = d[i] * d[j] * s;
        }
}

static void compare(size_t n, const double *K)
{
    double Lh[NMAX * NMAX], Ll[NMAX * NMAX], work[3 * NMAX], rh, rl;
    lapack_int iwork[NMAX], ln = (lapack_int)n;
    memcpy(Lh, K, n * n * sizeof(double));
    memcpy(Ll, K, n * n * sizeof(double));
    lapack_int ih = vo_chol_factor(n, Lh);
    lapack_int il = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', ln, Ll, ln);
    assert_int_equal(ih, il);
    if (il != 0)
        return;
    assert_int_equal(vo_chol_rcond(n, K, Lh, &rh, work, iwork), 0);
    double anorm = LAPACKE_dlansy(LAPACK_COL_MAJOR, '1', 'L', ln, K, ln);
    assert_int_equal(LAPACKE_dpocon(LAPACK_COL_MAJOR, 'L', ln, Ll, ln, anorm, &rl), 0);
    /* the same iteration: equal up to the rounding of the solves */
    if (!(fabs(rh - rl) <= 1e-8 * rl))
        fail_msg("n %zu: rcond %.17g, dpocon %.17g", n, rh, rl);
    /* both factors are backward stable: they differ by eps times the condition */
    for (size_t j = 0; j < n; j++)
        for (size_t i = j; i < n; i++)
            assert_true(fabs(Lh[j * n + i] - Ll[j * n + i]) <=
                        1e-14 / rl * sqrt(fabs(K[j * n + j] * K[i * n + i])) + 1e-300);
    double Bh[NMAX * 2], Bl[NMAX * 2];
    for (size_t k = 0; k < 2 * n; k++)
        Bh[k] = Bl[k] = urand();
    assert_int_equal(vo_chol_solve(n, 2, Lh, Bh), 0);
    assert_int_equal(LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', ln, 2, Ll, ln, Bl, ln), 0);
    double xmax = 0;
    for (size_t k = 0; k < 2 * n; k++)
        xmax = fmax(xmax, fabs(Bl[k]));
    for (size_t k = 0; k < 2 * n; k++)
        assert_true(fabs(Bh[k] - Bl[k]) <= 1e-13 / rl * xmax);
}

static void chol_should_match_lapack_on_random_spd_matrices(void **state)
{
    (void)state;
    double K[NMAX * NMAX];
    for (int t = 0; t < 3000; t++) {
        size_t n = 1 + (size_t)t % NMAX;
        random_spd(n, t % 4 == 0 ? 1e-9 : 0.1, t % 3 == 0 ? 8.0 : 0.0, K);
        compare(n, K);
    }
}

static void chol_should_refuse_indefinite_matrices_as_dpotrf(void **state)
{
    (void)state;
    double K[NMAX * NMAX];
    for (int t = 0; t < 500; t++) {
        size_t n = 1 + (size_t)t % NMAX;
        random_spd(n, 0.1, 0.0, K);
        size_t i = (size_t)t % n;
        K[i * n + i] = -fabs(K[i * n + i]) - 1e-3; /* a negative diagonal entry */
        compare(n, K);
    }
    double Z[4] = {0, 0, 0, 0}, N[1] = {NAN};
    assert_int_equal(vo_chol_factor(2, Z), 1);
    assert_int_equal(vo_chol_factor(1, N), 1);
}

/* The exact 1 / (||K||_1 ||(L L^T)^-1||_1) of the computed factor L (dpotri's inverse). */
static double exact_rcond(size_t n, const double *K, const double *L)
{
    double Ki[NMAX * NMAX];
    lapack_int ln = (lapack_int)n;
    memcpy(Ki, L, n * n * sizeof(double));
    assert_int_equal(LAPACKE_dpotri(LAPACK_COL_MAJOR, 'L', ln, Ki, ln), 0);
    double inorm = 0, anorm = LAPACKE_dlansy(LAPACK_COL_MAJOR, '1', 'L', ln, K, ln);
    for (size_t j = 0; j < n; j++) {
        double s = 0;
        for (size_t i = 0; i < n; i++)
            s += fabs(i >= j ? Ki[j * n + i] : Ki[i * n + j]);
        inorm = fmax(inorm, s);
    }
    return 1 / (anorm * inorm);
}

static void rcond_bound_should_stay_below_the_exact_value_and_the_estimate(void **state)
{
    (void)state;
    double K[NMAX * NMAX], L[NMAX * NMAX], work[3 * NMAX], worst = 1;
    lapack_int iwork[NMAX];
    for (int t = 0; t < 3000; t++) {
        size_t n = 1 + (size_t)t % NMAX;
        random_spd(n, t % 4 == 0 ? 1e-9 : 0.1, t % 3 == 0 ? 8.0 : 0.0, K);
        memcpy(L, K, n * n * sizeof(double));
        assert_int_equal(vo_chol_factor(n, L), 0);
        double b = vo_chol_rcond_bound(n, K, L, work), re, rx = exact_rcond(n, K, L);
        assert_int_equal(vo_chol_rcond(n, K, L, &re, work, iwork), 0);
        if (!(b > 0 && b <= rx && b <= re * (1 + 1e-6)))
            fail_msg("n %zu: bound %.17g, exact %.17g, estimate %.17g", n, b, rx, re);
        if (t % 4 != 0 && t % 3 != 0) /* well conditioned: the bound is of use */
            worst = fmin(worst, b / rx);
    }
    print_message("rcond bound / exact, well conditioned, worst: %.3g\n", worst);
    assert_true(worst > 1e-3);
    assert_true(vo_chol_rcond_bound(NMAX + 1, K, L, work) == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chol_should_match_lapack_on_random_spd_matrices),
        cmocka_unit_test(chol_should_refuse_indefinite_matrices_as_dpotrf),
        cmocka_unit_test(rcond_bound_should_stay_below_the_exact_value_and_the_estimate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
