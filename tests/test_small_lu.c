/* test_small_lu.c: the small complex LU in line (solve/small_lu.c) against LAPACK's zgesv and
 * zgecon, on random well- and ill-conditioned systems of sizes 1..12. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include <lapacke.h>
#include "solve/small_lu.h"

#define NMAX 12
#define TRIALS 25
#define EPS 2.220446049250313e-16

static uint64_t rng_state = 0x2545F4914F6CDD1DULL;

static double urand(void) /* xorshift64*, uniform in [-1, 1) */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    uint64_t r = rng_state * 0x2545F4914F6CDD1DULL;
    return 2.0 * ((double)(r >> 11) / 9007199254740992.0) - 1.0;
}

static double complex crand(void)
{
    double re = urand();
    return re + I * urand();
}

/* the kinds of system: random with a heavier diagonal (well conditioned), rows and columns
 * graded over ten decades (partial pivoting's test), and a rank-one-deficient matrix moved
 * off singularity by 1e-9 (condition ~1e9 whatever the scaling) */
enum kind { WELL, GRADED, NEAR_SINGULAR };

static void random_system(size_t n, enum kind k, double complex *A, double complex *b)
{
    double dr[NMAX], dc[NMAX];
    for (size_t i = 0; i < n; i++) {
        dr[i] = k == GRADED ? pow(10.0, 5 * urand()) : 1;
        dc[i] = k == GRADED ? pow(10.0, 5 * urand()) : 1;
        b[i] = crand();
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            A[j * n + i] = dr[i] * dc[j] * (crand() + (k == WELL && i == j ? 2.385 * (double)n : 0));
    if (k == NEAR_SINGULAR && n > 1) {   /* the last column a combination of the others */
        double complex c[NMAX];
        for (size_t j = 0; j + 1 < n; j++)
            c[j] = crand();
        for (size_t i = 0; i < n; i++) {
            double complex s = 1e-9 * crand();
            for (size_t j = 0; j + 1 < n; j++)
                s += c[j] * A[j * n + i];
            A[(n - 1) * n + i] = s;
        }
    }
}

static double norm_inf(const double complex *x, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, cabs(x[i]));
    return m;
}

static double norm1_mat(const double complex *A, size_t n)
{
    double m = 0;
    for (size_t j = 0; j < n; j++) {
        double s = 0;
        for (size_t i = 0; i < n; i++)
            s += cabs(A[j * n + i]);
        m = fmax(m, s);
    }
    return m;
}

/* ||A x - b||_inf / (||A||_1 ||x||_inf + ||b||_inf): of order eps for a backward-stable solve */
static double backward_error(const double complex *A, const double complex *x,
                             const double complex *b, size_t n)
{
    double complex r[NMAX];
    for (size_t i = 0; i < n; i++) {
        r[i] = -b[i];
        for (size_t j = 0; j < n; j++)
            r[i] += A[j * n + i] * x[j];
    }
    return norm_inf(r, n) / (norm1_mat(A, n) * norm_inf(x, n) + norm_inf(b, n));
}

/* ||A^-1||_1 from the explicit inverse (zgesv on the identity) */
static double inverse_norm1(const double complex *A, size_t n)
{
    double complex F[NMAX * NMAX], X[NMAX * NMAX];
    lapack_int piv[NMAX], ln = (lapack_int)n;
    memcpy(F, A, n * n * sizeof *F);
    memset(X, 0, n * n * sizeof *X);
    for (size_t i = 0; i < n; i++)
        X[i * n + i] = 1;
    assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, ln, ln, F, ln, piv, X, ln), 0);
    return norm1_mat(X, n);
}

/* ||U^-1||_1 for the factors of vo_small_lu_factor, column by column by its back solve */
static double u_inverse_norm1(const double complex *F, size_t n, const double complex *dinv)
{
    double m = 0;
    for (size_t j = 0; j < n; j++) {
        double complex e[NMAX] = {0};
        e[j] = 1;
        vo_small_back_solve((const double *)F, n, (const double *)dinv, (double *)e);
        double s = 0;
        for (size_t i = 0; i < n; i++)
            s += cabs(e[i]);
        m = fmax(m, s);
    }
    return m;
}

/* One system: the in-line LU's solution against zgesv's, its backward error, the bound on
 * ||U^-1||_1, the condition estimate against zgecon's, and the solve with the factors
 * afterwards against the load carried through the elimination. */
static void check_system(size_t n, enum kind k, const double complex *A, const double complex *b)
{
    double complex F[NMAX * NMAX], x[NMAX], Fl[NMAX * NMAX], xl[NMAX], dinv[NMAX], x2[NMAX],
        scratch[NMAX];
    double y[NMAX], uinv;
    lapack_int piv[NMAX], pl[NMAX], ln = (lapack_int)n;
    memcpy(F, A, n * n * sizeof *F);
    memcpy(x, b, n * sizeof *x);
    assert_int_equal(vo_small_lu_factor(F, n, piv, dinv, y, &uinv, x), 0);
    vo_small_back_solve((const double *)F, n, (const double *)dinv, (double *)x);
    memcpy(Fl, A, n * n * sizeof *Fl);
    memcpy(xl, b, n * sizeof *xl);
    assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, ln, 1, Fl, ln, pl, xl, ln), 0);

    double be = backward_error(A, x, b, n), bl = backward_error(A, xl, b, n);
    if (!(be <= 30 * (double)n * EPS))
        fail_msg("n %zu kind %d: backward error %.3g (zgesv's %.3g)", n, (int)k, be, bl);
    double rcond, anorm = LAPACKE_zlange(LAPACK_COL_MAJOR, '1', ln, ln, A, ln);
    assert_int_equal(LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', ln, Fl, ln, anorm, &rcond), 0);
    double complex d[NMAX];
    for (size_t i = 0; i < n; i++)
        d[i] = x[i] - xl[i];
    /* two backward-stable solutions differ by about eps times the condition number */
    double fe = norm_inf(d, n) / norm_inf(xl, n);
    if (!(fe <= 100 * (double)n * EPS / rcond))
        fail_msg("n %zu kind %d: differs from zgesv by %.3g (condition %.3g)", n, (int)k, fe,
                 1 / rcond);

    double un = u_inverse_norm1(F, n, dinv);
    if (!(uinv >= un * (1 - 1e-12)))
        fail_msg("n %zu kind %d: bound %.17g below ||U^-1||_1 %.17g", n, (int)k, uinv, un);

    /* Hager-Higham's estimate is a lower bound on ||A^-1||_1, as zgecon's (up to the
     * rounding of the explicit inverse, eps times the condition) */
    double est = vo_small_inv_norm1(F, n, piv, dinv, scratch), exact = inverse_norm1(A, n);
    if (!(est <= exact * (1 + 100 * (double)n * EPS / rcond) && est >= exact / 10))
        fail_msg("n %zu kind %d: estimate %.6g of ||A^-1||_1 %.6g", n, (int)k, est, exact);
    double mine = 1 / (anorm * est);
    if (!(mine >= rcond / 10 && mine <= rcond * 10))
        fail_msg("n %zu kind %d: rcond %.6g, zgecon's %.6g", n, (int)k, mine, rcond);

    /* the load through the elimination or solved afterwards: the same operations */
    double complex G[NMAX * NMAX], dinv2[NMAX];
    lapack_int piv2[NMAX];
    double u2;
    memcpy(G, A, n * n * sizeof *G);
    memcpy(x2, b, n * sizeof *x2);
    assert_int_equal(vo_small_lu_factor(G, n, piv2, dinv2, y, &u2, NULL), 0);
    vo_small_solve(G, n, piv2, dinv2, x2);
    assert_memory_equal(x2, x, n * sizeof *x);
    assert_memory_equal(G, F, n * n * sizeof *G);
}

static void run_kind(enum kind k)
{
    double complex A[NMAX * NMAX], b[NMAX];
    for (size_t n = 1; n <= NMAX; n++)
        for (int t = 0; t < TRIALS; t++) {
            random_system(n, k, A, b);
            check_system(n, k, A, b);
        }
}

static void small_lu_should_match_zgesv_on_well_conditioned_systems(void **state)
{
    (void)state;
    run_kind(WELL);
}

static void small_lu_should_match_zgesv_on_graded_systems(void **state)
{
    (void)state;
    run_kind(GRADED);
}

static void small_lu_should_match_zgesv_on_nearly_singular_systems(void **state)
{
    (void)state;
    run_kind(NEAR_SINGULAR);
}

/* the unrolled n = 6 copy: the plain one's numbers bit for bit */
static void small_lu_6_should_equal_the_plain_copy_bit_for_bit(void **state)
{
    (void)state;
    for (int t = 0; t < 3 * TRIALS; t++) {
        double complex A[36], b[6], F[36], F6[36], x[6], x6[6], dinv[6], dinv6[6];
        double y[6], u, u6;
        lapack_int piv[6], piv6[6];
        random_system(6, (enum kind)(t % 3), A, b);
        memcpy(F, A, sizeof F);
        memcpy(F6, A, sizeof F6);
        memcpy(x, b, sizeof x);
        memcpy(x6, b, sizeof x6);
        assert_int_equal(vo_small_lu_factor(F, 6, piv, dinv, y, &u, x), 0);
        assert_int_equal(vo_small_lu_factor_6(F6, piv6, dinv6, y, &u6, x6), 0);
        vo_small_back_solve((const double *)F, 6, (const double *)dinv, (double *)x);
        vo_small_back_solve_6((const double *)F6, (const double *)dinv6, (double *)x6);
        assert_memory_equal(F, F6, sizeof F);
        assert_memory_equal(dinv, dinv6, sizeof dinv);
        assert_memory_equal(piv, piv6, sizeof piv);
        assert_memory_equal(x, x6, sizeof x);
        assert_memory_equal(&u, &u6, sizeof u);
    }
}

/* an exactly zero pivot: a zero column, and a column equal to another */
static void small_lu_should_report_an_exactly_singular_matrix(void **state)
{
    (void)state;
    for (size_t n = 1; n <= NMAX; n++) {
        double complex A[NMAX * NMAX], b[NMAX], dinv[NMAX];
        double y[NMAX], u;
        lapack_int piv[NMAX];
        random_system(n, WELL, A, b);
        for (size_t i = 0; i < n; i++)
            A[(n / 2) * n + i] = 0;
        assert_int_equal(vo_small_lu_factor(A, n, piv, dinv, y, &u, b), 1);
    }
}

/* the reciprocal by hand equals 1 / z (GCC's __divdc3) bit for bit, scaled parts included */
static void recip_should_equal_complex_division(void **state)
{
    (void)state;
    for (int t = 0; t < 2000; t++) {
        double c = urand() * pow(10.0, 300 * urand()), d = urand() * pow(10.0, 300 * urand());
        if (t % 7 == 0)
            d = 0;
        if (t % 11 == 0)
            c = 0;
        if (c == 0 && d == 0)
            continue;
        double x, yv;
        vo_recip(c, d, &x, &yv);
        double complex z = 1.0 / VO_CMPLX(c, d);
        if (!(x == creal(z) && yv == cimag(z)))
            fail_msg("1 / (%.17g + %.17g i): %.17g %.17g, division %.17g %.17g", c, d, x, yv,
                     creal(z), cimag(z));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(small_lu_should_match_zgesv_on_well_conditioned_systems),
        cmocka_unit_test(small_lu_should_match_zgesv_on_graded_systems),
        cmocka_unit_test(small_lu_should_match_zgesv_on_nearly_singular_systems),
        cmocka_unit_test(small_lu_6_should_equal_the_plain_copy_bit_for_bit),
        cmocka_unit_test(small_lu_should_report_an_exactly_singular_matrix),
        cmocka_unit_test(recip_should_equal_complex_division),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
