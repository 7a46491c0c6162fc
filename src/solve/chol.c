/* solve/chol.c: K = L L^T, K^-1 B and K's condition estimate; by hand up to
 * VO_CHOL_SMALL, LAPACK above.
 *
 * Why by hand: for the 6 x 6 stiffness of one body, dpotrf + dlansy + dpocon + dpotrs cost
 * about 24 000 instructions, mostly LAPACK's argument checks, machine-constant queries and
 * dlatrs' overflow guards, against about 2 500 here; the static solve runs in every objective
 * evaluation. The arithmetic is the textbook one (Golub and Van Loan, algorithm 4.2.1) and
 * the condition estimate follows dlacn2 step by step (Higham, ACM TOMS 14, 1988), so the
 * estimate is dpocon's to rounding. The one difference: dpocon rescales a solve that would
 * overflow; here that estimate is 0 (the matrix is then refused as singular either way). */
#include <math.h>
#include <string.h>
#include "solve/chol.h"

#define ITMAX 5 /* dlacn2's iteration limit */

/* Every step is inlined into a body per order: with the order of one body (6) a constant
 * the compiler unrolls the short loops (the same operations in the same order: the same
 * bits). */
#if defined(__GNUC__)
#define CHOL_STEP static inline __attribute__((always_inline))
#else
#define CHOL_STEP static inline
#endif

CHOL_STEP lapack_int factor_n(size_t n, double *A)
{
#pragma GCC unroll 6
    for (size_t j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (size_t k = 0; k < j; k++)
            d -= A[k * n + j] * A[k * n + j];
        if (!(d > 0)) /* as dpotrf: not positive, or NaN */
            return (lapack_int)j + 1;
        d = sqrt(d);
        A[j * n + j] = d;
        for (size_t i = j + 1; i < n; i++) {
            double v = A[j * n + i];
            for (size_t k = 0; k < j; k++)
                v -= A[k * n + i] * A[k * n + j];
            A[j * n + i] = v / d;
        }
    }
    return 0;
}

lapack_int vo_chol_factor(size_t n, double *A)
{
    if (n > VO_CHOL_SMALL)
        return LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n);
    return n == 6 ? factor_n(6, A) : factor_n(n, A);
}

/* x := L^-T L^-1 x (n <= VO_CHOL_SMALL). */
CHOL_STEP void solve1(size_t n, const double *restrict L, double *restrict x)
{
#pragma GCC unroll 6
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        for (size_t k = 0; k < i; k++)
            v -= L[k * n + i] * x[k];
        x[i] = v / L[i * n + i];
    }
#pragma GCC unroll 6
    for (size_t i = n; i-- > 0;) {
        double v = x[i];
        for (size_t k = i + 1; k < n; k++)
            v -= L[i * n + k] * x[k];
        x[i] = v / L[i * n + i];
    }
}

lapack_int vo_chol_solve(size_t n, size_t nrhs, const double *L, double *B)
{
    if (n > VO_CHOL_SMALL)
        return LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)nrhs, L,
                                   (lapack_int)n, B, (lapack_int)n);
    for (size_t c = 0; c < nrhs; c++)
        if (n == 6)
            solve1(6, L, B + c * 6);
        else
            solve1(n, L, B + c * n);
    return 0;
}

CHOL_STEP double asum(size_t n, const double *x)
{
    double s = 0;
#pragma GCC unroll 6
    for (size_t i = 0; i < n; i++)
        s += fabs(x[i]);
    return s;
}

CHOL_STEP size_t iamax(size_t n, const double *x)
{
    size_t j = 0;
#pragma GCC unroll 6
    for (size_t i = 1; i < n; i++)
        if (fabs(x[i]) > fabs(x[j]))
            j = i;
    return j;
}

/* x := sign(x) (dlacn2: x >= 0 gives +1); returns 1 when that equals the signs in isgn. */
CHOL_STEP int take_signs(size_t n, double *x, lapack_int *isgn, int compare_only)
{
    int same = 1;
#pragma GCC unroll 6
    for (size_t i = 0; i < n; i++) {
        lapack_int s = x[i] >= 0 ? 1 : -1;
        same &= s == isgn[i];
        if (!compare_only) {
            x[i] = (double)s;
            isgn[i] = s;
        }
    }
    return same;
}

/* ||K^-1||_1 by dlacn2's iteration with K^-1 applied directly (it is symmetric, so
 * dlacn2's A x and A^T x are the same solve). */
CHOL_STEP double inverse_norm1(size_t n, const double *L, double *x, double *v, lapack_int *isgn)
{
#pragma GCC unroll 6
    for (size_t i = 0; i < n; i++)
        x[i] = 1.0 / (double)n;
    solve1(n, L, x);
    if (n == 1)
        return fabs(x[0]);
    double est = asum(n, x);
    take_signs(n, x, isgn, 0);
    solve1(n, L, x);
    size_t j = iamax(n, x);
    for (int iter = 2;; iter++) {
#pragma GCC unroll 6
        for (size_t i = 0; i < n; i++)
            x[i] = i == j ? 1.0 : 0.0;
        solve1(n, L, x);
#pragma GCC unroll 6
        for (size_t i = 0; i < n; i++)
            v[i] = x[i];
        double estold = est;
        est = asum(n, v);
        if (take_signs(n, x, isgn, 1) || est <= estold)
            break; /* repeated sign vector (converged), or cycling */
        take_signs(n, x, isgn, 0);
        solve1(n, L, x);
        size_t jlast = j;
        j = iamax(n, x);
        if (!(x[jlast] != fabs(x[j]) && iter < ITMAX))
            break;
    }
    double altsgn = 1;
#pragma GCC unroll 6
    for (size_t i = 0; i < n; i++) {
        x[i] = altsgn * (1.0 + (double)i / (double)(n - 1));
        altsgn = -altsgn;
    }
    solve1(n, L, x);
    double temp = 2.0 * (asum(n, x) / (double)(3 * n));
    return temp > est ? temp : est;
}

/* The 1-norm of the symmetric matrix whose lower triangle K holds, as dlansy (a NaN entry
 * makes it NaN). */
CHOL_STEP double sym_norm1(size_t n, const double *K)
{
    double anorm = 0;
#pragma GCC unroll 6
    for (size_t j = 0; j < n; j++) {
        double s = 0;
#pragma GCC unroll 6
        for (size_t i = 0; i < n; i++)
            s += fabs(i >= j ? K[j * n + i] : K[i * n + j]);
        if (s > anorm || isnan(s))
            anorm = s;
    }
    return anorm;
}

CHOL_STEP lapack_int rcond_n(size_t n, const double *K, const double *L, double *rcond,
                             double *work, lapack_int *iwork)
{
    *rcond = 0;
    if (n == 0) {
        *rcond = 1;
        return 0;
    }
    double anorm = sym_norm1(n, K);
    if (!(anorm > 0) || !isfinite(anorm))
        return 0;
    double ainvnm = inverse_norm1(n, L, work, work + n, iwork);
    if (ainvnm != 0 && isfinite(ainvnm))
        *rcond = (1.0 / ainvnm) / anorm;
    return 0;
}

lapack_int vo_chol_rcond(size_t n, const double *K, const double *L, double *rcond,
                         double *work, lapack_int *iwork)
{
    lapack_int ln = (lapack_int)n;
    if (n > VO_CHOL_SMALL) {
        double anorm = LAPACKE_dlansy_work(LAPACK_COL_MAJOR, '1', 'L', ln, K, ln, work);
        return LAPACKE_dpocon_work(LAPACK_COL_MAJOR, 'L', ln, L, ln, anorm, rcond, work, iwork);
    }
    return n == 6 ? rcond_n(6, K, L, rcond, work, iwork) : rcond_n(n, K, L, rcond, work, iwork);
}

/* ||L^-1||_inf bounded through the comparison matrix M(L) (|l_ii| on the diagonal, -|l_ij|
 * below): |L^-1| <= M(L)^-1 entrywise, so ||L^-1||_inf <= max_i (M(L)^-1 e)_i, and the
 * transposed solve bounds ||L^-1||_1. Every term positive: the sums round by n eps at most.
 * y: n scratch. */
CHOL_STEP double inv_bound_n(size_t n, const double *L, double *y, int transposed)
{
    double big = 0;
    if (!transposed) {
#pragma GCC unroll 6
        for (size_t i = 0; i < n; i++) {
            double v = 1;
            for (size_t k = 0; k < i; k++)
                v += fabs(L[k * n + i]) * y[k];
            y[i] = v / fabs(L[i * n + i]);
            big = y[i] > big ? y[i] : big;
        }
    } else {
#pragma GCC unroll 6
        for (size_t i = n; i-- > 0;) {
            double v = 1;
            for (size_t k = i + 1; k < n; k++)
                v += fabs(L[i * n + k]) * y[k];
            y[i] = v / fabs(L[i * n + i]);
            big = y[i] > big ? y[i] : big;
        }
    }
    return big;
}

CHOL_STEP double rcond_bound_n(size_t n, const double *K, const double *L, double *work)
{
    double anorm = sym_norm1(n, K);
    double b = anorm * inv_bound_n(n, L, work, 0) * inv_bound_n(n, L, work, 1);
    /* the rounding of the bound itself (relative 4 n eps at most) taken off */
    return n > 0 && b > 0 && isfinite(b) ? (1 - 1e-13) / b : 0;
}

double vo_chol_rcond_bound(size_t n, const double *K, const double *L, double *work)
{
    if (n > VO_CHOL_SMALL)
        return 0;
    return n == 6 ? rcond_bound_n(6, K, L, work) : rcond_bound_n(n, K, L, work);
}
