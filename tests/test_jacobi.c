/* test_jacobi.c: the small-matrix Jacobi eigen-solver against LAPACK's dsyevd. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include <lapacke.h>
#include "solve/jacobi.h"

#define NMAX VO_JACOBI_MAX
/* Both solvers are backward stable: eigenvalues agree to a few eps ||A||, and eigenvectors
 * (or, for a cluster, the subspace they span) to eps ||A|| / gap. Clusters are eigenvalues
 * closer than CLUSTER_GAP ||A||, so the subspaces compared are separated by at least that. */
#define TOL 1e-12
#define CLUSTER_GAP 1e-2

static uint64_t rng_state = 0x2545F4914F6CDD1DULL;

/* xorshift64*: uniform in [-1, 1) */
static double urand(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    uint64_t r = rng_state * 0x2545F4914F6CDD1DULL;
    return 2.0 * ((double)(r >> 11) / 9007199254740992.0) - 1.0;
}

/* A random orthogonal n x n matrix (QR of a random matrix). */
static void random_orthogonal(size_t n, double *Q)
{
    double tau[NMAX];
    for (size_t k = 0; k < n * n; k++)
        Q[k] = urand();
    lapack_int ln = (lapack_int)n;
    assert_int_equal(LAPACKE_dgeqrf(LAPACK_COL_MAJOR, ln, ln, Q, ln, tau), 0);
    assert_int_equal(LAPACKE_dorgqr(LAPACK_COL_MAJOR, ln, ln, ln, Q, ln, tau), 0);
}

/* A = Q diag(lam) Q^T, exactly symmetric. */
static void from_spectrum(size_t n, const double *lam, double *A)
{
    double Q[NMAX * NMAX];
    random_orthogonal(n, Q);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j <= i; j++) {
            double s = 0;
            for (size_t k = 0; k < n; k++)
                s += Q[k * n + i] * lam[k] * Q[k * n + j];
            A[j * n + i] = A[i * n + j] = s;
        }
}

static double max_abs(size_t n, const double *w)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s = fmax(s, fabs(w[i]));
    return s;
}

/* Residual and orthonormality of Jacobi's own result, independent of LAPACK. */
static void check_own(size_t n, const double *A, const double *V, const double *w, double scale)
{
    for (size_t c = 0; c < n; c++) {
        if (c)
            assert_true(w[c - 1] <= w[c]);
        size_t big = 0;
        for (size_t k = 0; k < n; k++) {
            double r = -w[c] * V[c * n + k];
            for (size_t j = 0; j < n; j++)
                r += A[j * n + k] * V[c * n + j];
            assert_true(fabs(r) <= 1e-13 * (double)n * scale + 1e-300);
            if (fabs(V[c * n + k]) > fabs(V[c * n + big]))
                big = k;
            for (size_t d = 0; d <= c; d++) {
                double s = 0;
                for (size_t j = 0; j < n; j++)
                    s += V[c * n + j] * V[d * n + j];
                assert_true(fabs(s - (c == d ? 1.0 : 0.0)) <= 1e-13 * (double)n);
            }
        }
        assert_true(V[c * n + big] > 0);
    }
}

/* Projectors onto each cluster's eigenvectors agree entry by entry. */
static void check_subspaces(size_t n, const double *VJ, const double *VL, const double *w,
                            double scale)
{
    for (size_t i0 = 0; i0 < n;) {
        size_t i1 = i0 + 1;
        while (i1 < n && w[i1] - w[i1 - 1] <= CLUSTER_GAP * scale)
            i1++;
        for (size_t a = 0; a < n; a++)
            for (size_t b = 0; b < n; b++) {
                double pj = 0, pl = 0;
                for (size_t c = i0; c < i1; c++) {
                    pj += VJ[c * n + a] * VJ[c * n + b];
                    pl += VL[c * n + a] * VL[c * n + b];
                }
                if (!(fabs(pj - pl) <= TOL))
                    fail_msg("n %zu cluster %zu..%zu: projector (%zu,%zu) %.17g vs %.17g", n,
                             i0, i1 - 1, a, b, pj, pl);
            }
        i0 = i1;
    }
}

/* Solve A with both, compare; returns nothing, fails the test on a difference. */
static void compare(size_t n, const double *A)
{
    double VJ[NMAX * NMAX], VL[NMAX * NMAX], wj[NMAX], wl[NMAX];
    memcpy(VJ, A, n * n * sizeof(double));
    memcpy(VL, A, n * n * sizeof(double));
    assert_int_equal(vo_jacobi_eigen(n, VJ, wj), 0);
    lapack_int ln = (lapack_int)n;
    assert_int_equal(LAPACKE_dsyevd(LAPACK_COL_MAJOR, 'V', 'L', ln, VL, ln, wl), 0);
    double scale = max_abs(n, wl);
    for (size_t i = 0; i < n; i++)
        if (!(fabs(wj[i] - wl[i]) <= TOL * scale))
            fail_msg("n %zu eigenvalue %zu: jacobi %.17g, dsyevd %.17g", n, i, wj[i], wl[i]);
    check_own(n, A, VJ, wj, scale);
    check_subspaces(n, VJ, VL, wl, scale);
}

static void jacobi_should_match_dsyevd_on_random_matrices(void **state)
{
    (void)state;
    double A[NMAX * NMAX];
    for (int t = 0; t < 3000; t++) {
        size_t n = 1 + (size_t)t % NMAX;
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j <= i; j++)
                A[j * n + i] = A[i * n + j] = urand() * (t % 3 == 0 ? 1e6 : 1.0);
        compare(n, A);
    }
}

/* Repeated eigenvalues (in clusters of up to n), zeros, and negative ones. */
static void jacobi_should_match_dsyevd_on_degenerate_spectra(void **state)
{
    (void)state;
    double A[NMAX * NMAX], lam[NMAX];
    for (int t = 0; t < 3000; t++) {
        size_t n = 1 + (size_t)t % NMAX;
        size_t distinct = 1 + (size_t)(t / NMAX) % n;
        double vals[NMAX];
        for (size_t k = 0; k < distinct; k++)
            vals[k] = (t % 5 == 0 && k == 0) ? 0.0 : 10.0 * urand();
        for (size_t k = 0; k < n; k++)
            lam[k] = vals[k % distinct];
        from_spectrum(n, lam, A);
        compare(n, A);
    }
}

static void jacobi_should_solve_zero_diagonal_and_one_by_one(void **state)
{
    (void)state;
    double A[NMAX * NMAX], w[NMAX];
    for (size_t n = 1; n <= NMAX; n++) {
        memset(A, 0, sizeof A);
        assert_int_equal(vo_jacobi_eigen(n, A, w), 0);
        for (size_t i = 0; i < n; i++) {
            assert_true(w[i] == 0);
            for (size_t k = 0; k < n; k++)
                assert_true(A[i * n + k] == (i == k ? 1.0 : 0.0));
        }
        /* diagonal with repeats, unsorted: the eigenvalues are the entries, exactly */
        memset(A, 0, sizeof A);
        for (size_t i = 0; i < n; i++)
            A[i * n + i] = (double)((i * 7) % 4) - 1.5;
        compare(n, A);
        double B[NMAX * NMAX];
        memcpy(B, A, sizeof B);
        assert_int_equal(vo_jacobi_eigen(n, B, w), 0);
        for (size_t i = 1; i < n; i++)
            assert_true(w[i - 1] <= w[i]);
    }
    A[0] = -2.385;
    assert_int_equal(vo_jacobi_eigen(1, A, w), 0);
    assert_true(w[0] == -2.385 && A[0] == 1.0);
}

/* M^-1/2 K M^-1/2 of one or two rigid bodies on mounts: translations (mass 250 kg) beside
 * rotations (inertia 0.5-100 kg m^2), stiffnesses over three decades, DOFs nearly free. */
static void rigid_matrix(size_t nb, double *A)
{
    size_t n = 6 * nb;
    double K[NMAX * NMAX] = {0}, msq[NMAX];
    for (size_t b = 0; b < nb; b++)
        for (int i = 0; i < 6; i++)
            msq[6 * b + (size_t)i] = sqrt(i < 3 ? 250.0 * (1 + 0.5 * urand())
                                                : pow(10.0, 1.0 + urand()) * 0.5);
    for (int m = 0; m < 4 * (int)nb; m++) {
        size_t b = (size_t)m / 4, to = (b > 0 && m % 2) ? b - 1 : (size_t)-1;
        double r[3] = {0.3 * urand(), 0.25 * urand(), 0.1 * urand()};
        double k[3] = {pow(10.0, 5 + 1.5 * (urand() + 1)), pow(10.0, 5 + urand()),
                       pow(10.0, 5 + urand())};
        /* local axes = global; deflection of axis a: x_a + (alpha x r)_a */
        double E[3][6] = {{1, 0, 0, 0, r[2], -r[1]}, {0, 1, 0, -r[2], 0, r[0]},
                          {0, 0, 1, r[1], -r[0], 0}};
        for (int a = 0; a < 3; a++)
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++) {
                    double v = k[a] * E[a][i] * E[a][j];
                    size_t bi[2] = {b, to};
                    for (int u = 0; u < (to == (size_t)-1 ? 1 : 2); u++)
                        for (int w = 0; w < (to == (size_t)-1 ? 1 : 2); w++)
                            K[(6 * bi[w] + (size_t)j) * n + 6 * bi[u] + (size_t)i] +=
                                (u == w ? 1 : -1) * v;
                }
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            A[j * n + i] = K[j * n + i] / (msq[i] * msq[j]);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            A[j * n + i] = A[i * n + j] = 0.5 * (A[j * n + i] + A[i * n + j]);
}

static void jacobi_should_match_dsyevd_on_badly_scaled_rigid_body_matrices(void **state)
{
    (void)state;
    double A[NMAX * NMAX];
    for (int t = 0; t < 2000; t++) {
        size_t nb = 1 + (size_t)t % 2;
        rigid_matrix(nb, A);
        compare(6 * nb, A);
        /* graded: D A D with D over eight decades */
        size_t n = 6 * nb;
        double d[NMAX];
        for (size_t i = 0; i < n; i++)
            d[i] = pow(10.0, 4 * urand());
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++)
                A[j * n + i] *= d[i] * d[j];
        compare(n, A);
    }
}

static void jacobi_should_refuse_large_or_non_finite_input(void **state)
{
    (void)state;
    double A[13 * 13] = {0}, w[13];
    assert_int_equal(vo_jacobi_eigen(13, A, w), -1);
    A[0] = NAN;
    assert_int_equal(vo_jacobi_eigen(2, A, w), -1);
    A[0] = 1;
    A[2] = INFINITY;
    assert_int_equal(vo_jacobi_eigen(2, A, w), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(jacobi_should_match_dsyevd_on_random_matrices),
        cmocka_unit_test(jacobi_should_match_dsyevd_on_degenerate_spectra),
        cmocka_unit_test(jacobi_should_solve_zero_diagonal_and_one_by_one),
        cmocka_unit_test(jacobi_should_match_dsyevd_on_badly_scaled_rigid_body_matrices),
        cmocka_unit_test(jacobi_should_refuse_large_or_non_finite_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
