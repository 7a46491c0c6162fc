/* solve/small_lu.c: the small complex LU in line (solve/small_lu.h): its body written once in
 * solve/small_lu_source.c and included twice, plainly for any n and unrolled for n = 6; the
 * solves with its factors and the condition estimate. */
#include <string.h>
#include "solve/small_lu.h"

/* |z| without hypot's overflow care, as solve/harmonic_work.h's */
static inline double mag(double complex z)
{
    return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z));
}

/* fmax(a, b) for an a that is never NaN (a NaN b leaves a, as fmax does) */
static inline double maxd(double a, double b)
{
    return b > a ? b : a;
}

/* The small LU twice (solve/small_lu_source.c): plain names for any small n, and *_6 with its
 * loops unrolled for one body (n = 6; called only with that constant). */
#define VO_LU(name) name
#define VO_LU_STATIC static inline
#define VO_LU_UNROLL
#include "solve/small_lu_source.c"
#define VO_LU(name) name##_6
#define VO_LU_STATIC static VO_HOT_INLINE
#if defined(__GNUC__)
#define VO_LU_UNROLL _Pragma("GCC unroll 6")
#else
#define VO_LU_UNROLL
#endif
#include "solve/small_lu_source.c"

int vo_small_lu_factor(double complex *A, size_t n, lapack_int *piv, double complex *dinv,
                       double *y, double *uinv, double complex *b)
{
    return small_lu_factor(A, n, piv, dinv, y, uinv, b);
}

int vo_small_lu_factor_6(double complex *A, lapack_int *piv, double complex *dinv, double *y,
                         double *uinv, double complex *b)
{
    return small_lu_factor_6(A, 6, piv, dinv, y, uinv, b);
}

void vo_small_back_solve(const double *A, size_t n, const double *dinv, double *b)
{
    small_back_solve(A, n, dinv, b);
}

void vo_small_back_solve_6(const double *A, const double *dinv, double *b)
{
    small_back_solve_6(A, 6, dinv, b);
}

/* b = A^-1 b with the factors of vo_small_lu_factor: the row swaps first (L is stored in the
 * final row order, as zgetrs expects), then L and U. */
void vo_small_solve(const double complex *Ac, size_t n, const lapack_int *piv,
                    const double complex *dinvc, double complex *bc)
{
    const double *A = (const double *)Ac;
    double *b = (double *)bc;
    for (size_t k = 0; k < n; k++)
        if ((size_t)piv[k] != k)
            swap_rows(b, 1, n, k, (size_t)piv[k]);
    for (size_t k = 0; k < n; k++)
        update_column(A + 2 * k * n, b, k, n, b[2 * k], b[2 * k + 1]);
    small_back_solve(A, n, (const double *)dinvc, b);
}

/* b = A^-H b with the factors of vo_small_lu_factor: A^H = U^H L^H P, so U^H, L^H, then the
 * swaps undone in reverse order. */
static void small_solve_h(const double complex *A, size_t n, const lapack_int *piv,
                          const double complex *dinv, double complex *b)
{
    for (size_t k = 0; k < n; k++) {
        double complex s = b[k];
        for (size_t i = 0; i < k; i++)
            s -= conj(A[k * n + i]) * b[i];
        b[k] = s * conj(dinv[k]);
    }
    for (size_t k = n; k-- > 0;) {
        double complex s = b[k];
        for (size_t i = k + 1; i < n; i++)
            s -= conj(A[k * n + i]) * b[i];
        b[k] = s;
    }
    for (size_t k = n; k-- > 0;) {
        size_t p = (size_t)piv[k];
        double complex t = b[k];
        b[k] = b[p];
        b[p] = t;
    }
}

static double norm1(const double complex *x, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += mag(x[i]);
    return s;
}

static inline double mag2(double complex z)
{
    return creal(z) * creal(z) + cimag(z) * cimag(z);
}

/* x_i = x_i / |x_i| (1 where x_i is 0), then x = A^-H x; returns argmax |x_i|. */
static size_t sign_solve_h(const double complex *A, size_t n, const lapack_int *piv,
                           const double complex *dinv, double complex *x)
{
    for (size_t i = 0; i < n; i++) {
        double a = mag(x[i]);
        x[i] = a > 0 ? x[i] * (1 / a) : 1;
    }
    small_solve_h(A, n, piv, dinv, x);
    size_t j = 0;
    for (size_t i = 1; i < n; i++)
        if (mag2(x[i]) > mag2(x[j]))
            j = i;
    return j;
}

/* ||A^-1||_1 estimated from the factors by Hager's method as refined by Higham (LAPACK's
 * zlacn2, which zgecon uses): a lower bound, in practice within a factor of a few; five
 * or so O(n^2) solves. x: n scratch. */
double vo_small_inv_norm1(const double complex *A, size_t n, const lapack_int *piv,
                          const double complex *dinv, double complex *x)
{
    for (size_t i = 0; i < n; i++)
        x[i] = 1.0 / (double)n;
    vo_small_solve(A, n, piv, dinv, x);
    if (n == 1)
        return mag(x[0]);
    double est = norm1(x, n);
    size_t j = sign_solve_h(A, n, piv, dinv, x);
    for (int iter = 2; iter <= 5; iter++) {
        memset(x, 0, n * sizeof *x);
        x[j] = 1;
        vo_small_solve(A, n, piv, dinv, x);
        double old = est;
        est = norm1(x, n);
        if (!(est > old))
            break;
        size_t jlast = j;
        j = sign_solve_h(A, n, piv, dinv, x);
        if (mag2(x[jlast]) == mag2(x[j]))
            break;
    }
    /* the alternating-sign vector catches the matrices the iteration underestimates */
    for (size_t i = 0; i < n; i++)
        x[i] = (i % 2 ? -1.0 : 1.0) * (1 + (double)i / (double)(n - 1));
    vo_small_solve(A, n, piv, dinv, x);
    return fmax(est, 2 * norm1(x, n) / (double)(3 * n));
}
