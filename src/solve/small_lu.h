/* solve/small_lu.h: small dense complex systems solved in line, LAPACK's zgetf2 and zgetrs
 * without the call overhead: the LU with partial pivoting (the load's forward substitution
 * carried along, a bound on ||U^-1||_1 on the way), the back substitution, solves with the
 * factors and a 1-norm condition estimate (the harmonic sweep's, n <= 12 there); internal. */
#ifndef VO_SMALL_LU_H
#define VO_SMALL_LU_H

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <lapacke.h>

/* The per-point output of a mount is small and called for every mount at every point:
 * GCC does not inline it by itself. */
#if defined(__GNUC__)
#define VO_HOT_INLINE inline __attribute__((always_inline))
#else
#define VO_HOT_INLINE inline
#endif

/* C11's CMPLX: glibc defines it for GCC only (4.7 on), not for Clang, which has the builtin */
#if defined(CMPLX)
#define VO_CMPLX(x, y) CMPLX(x, y)
#else
#define VO_CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

/* 1 / (c + i d) as GCC's __divdc3 computes it for 1 / z (libgcc 12: both parts scaled by
 * 2^52, then Smith's method, its subnormal-ratio variant included), in line: the call is
 * a fifth of an LU's cost at 6 x 6. |c| + |d| outside [2^-900, 2^900] goes to the call,
 * whose further scalings this leaves out. */
static VO_HOT_INLINE void vo_recip(double c, double d, double *x, double *y)
{
    const double S = 0x1p52;
    double s = fabs(c) + fabs(d);
    if (!(s > 0x1p-900 && s < 0x1p900)) {
        double complex z = 1.0 / VO_CMPLX(c, d);
        *x = creal(z);
        *y = cimag(z);
        return;
    }
    c *= S;
    d *= S;
    if (fabs(c) < fabs(d)) {
        double ratio = c / d, den = c * ratio + d;
        if (fabs(ratio) > DBL_MIN) {
            *x = (S * ratio + 0.0) / den;
            *y = (0.0 * ratio - S) / den;
        } else {
            *x = (c * (S / d) + 0.0) / den;
            *y = (c * (0.0 / d) - S) / den;
        }
    } else {
        double ratio = d / c, den = d * ratio + c;
        if (fabs(ratio) > DBL_MIN) {
            *x = (0.0 * ratio + S) / den;
            *y = (0.0 - S * ratio) / den;
        } else {
            *x = (S + d * (0.0 / c)) / den;
            *y = (0.0 - d * (S / c)) / den;
        }
    }
}

/* Factor A (n x n column-major complex, overwritten) as P A = L U, zgetf2's pivots in piv
 * (0-based: row k swapped with piv[k]), dinv[k] = 1 / U_kk. With b != NULL (n complex) the
 * elimination carries b along, leaving L^-1 P b in it for vo_small_back_solve. *uinv gets an
 * upper bound on ||U^-1||_1; y: n scratch. Returns 1 on an exact zero pivot, else 0.
 * (solve/small_lu_source.c has the details.) */
int vo_small_lu_factor(double complex *A, size_t n, lapack_int *piv, double complex *dinv,
                       double *y, double *uinv, double complex *b);
/* vo_small_lu_factor at n = 6, its loops unrolled: the same numbers bit for bit. */
int vo_small_lu_factor_6(double complex *A, lapack_int *piv, double complex *dinv, double *y,
                         double *uinv, double complex *b);
/* b = U^-1 b (n complex as 2n doubles) with the factors of vo_small_lu_factor. */
void vo_small_back_solve(const double *A, size_t n, const double *dinv, double *b);
/* vo_small_back_solve at n = 6, unrolled: the same numbers bit for bit. */
void vo_small_back_solve_6(const double *A, const double *dinv, double *b);
/* b = A^-1 b with the factors of vo_small_lu_factor: the row swaps, L, then U. */
void vo_small_solve(const double complex *A, size_t n, const lapack_int *piv,
                    const double complex *dinv, double complex *b);
/* ||A^-1||_1 estimated from the factors (Hager and Higham, as LAPACK's zlacn2 for zgecon): a
 * lower bound, in practice within a factor of a few. x: n scratch. */
double vo_small_inv_norm1(const double complex *A, size_t n, const lapack_int *piv,
                          const double complex *dinv, double complex *x);

#endif
