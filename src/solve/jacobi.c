/* solve/jacobi.c: cyclic Jacobi eigen-solver for the symmetric matrices of one or two bodies.
 *
 * Why by hand: for n <= 12 LAPACK's dsyevd spends most of its time in call overhead,
 * workspace logic and machine-constant queries (lsame_, dlamch_), about 26 000 instructions
 * for a 6 x 6 matrix against about 5 000 here, and the modal solve is the objective's inner
 * loop. Jacobi is also the more accurate of the two: it resolves small eigenvalues of graded
 * matrices to high relative accuracy (Demmel and Veselic, SIAM J. Matrix Anal. Appl. 13,
 * 1992), so it agrees with dsyevd to dsyevd's own error, eps ||A||. tests/test_jacobi.c holds
 * it to dsyevd on random, degenerate and badly scaled matrices.
 *
 * The sweeps are the classical cyclic ones with Rutishauser's threshold and rounding-safe
 * rotation (Rutishauser, Numer. Math. 9, 1966; the form of Press et al., Numerical Recipes,
 * section 11.1): a rotation is skipped once the off-diagonal entry no longer changes either
 * diagonal entry in floating point, and the diagonal is accumulated separately per sweep. */
#include <math.h>
#include <string.h>
#include "solve/jacobi.h"

#define MAX_SWEEPS 60

/* Every step is inlined into a body per order (see vo_jacobi_eigen) */
#if defined(__GNUC__)
#define JACOBI_STEP static inline __attribute__((always_inline))
#else
#define JACOBI_STEP static inline
#endif

/* x' = x - s (y + x tau), y' = y + s (x - y tau) for len pairs of two distinct columns
 * (restrict: the compiler may then pair the updates in vector registers, same bits). */
JACOBI_STEP void rotate_pairs(double *restrict x, double *restrict y, size_t len, double s,
                              double tau)
{
#pragma GCC unroll 12
    for (size_t j = 0; j < len; j++) {
        double xj = x[j], yj = y[j];
        x[j] = xj - s * (yj + xj * tau);
        y[j] = yj + s * (xj - yj * tau);
    }
}

/* Zero a(p,q) (p < q) by a rotation of rows and columns p, q. a is held whole, both
 * triangles equal (column-major, a(i,j) at j n + i): columns p and q are rotated as pairs
 * over all n rows, then copied into rows p and q (loops of a fixed length, unrolled and
 * without the branches of the triangle's three). Every upper entry gets the operations of
 * the classical triangle-only update; the diagonal of a is not used (d holds it), so the
 * pairs that touch it or a(p,q) are left as they come and a(p,q) is set to zero. */
JACOBI_STEP void annihilate(double *a, double *v, size_t n, size_t p, size_t q, double *d,
                            double *z)
{
    double apq = a[q * n + p], g = 100.0 * fabs(apq), h = d[q] - d[p], t;
    if (fabs(h) + g == fabs(h)) {
        t = apq / h; /* theta so large that t = 1 / (2 theta) to rounding */
    } else {
        double theta = 0.5 * h / apq;
        /* the sign as a factor, not a branch (-1 / x is -(1 / x) exactly) */
        t = (theta < 0 ? -1.0 : 1.0) / (fabs(theta) + sqrt(1.0 + theta * theta));
    }
    double c = 1.0 / sqrt(1.0 + t * t), s = t * c, tau = s / (1.0 + c);
    h = t * apq;
    z[p] -= h;
    z[q] += h;
    d[p] -= h;
    d[q] += h;
    double *ap = a + p * n, *aq = a + q * n;
    rotate_pairs(ap, aq, n, s, tau);
    ap[q] = aq[p] = 0;
#pragma GCC unroll 12
    for (size_t j = 0; j < n; j++) {
        a[j * n + p] = ap[j];
        a[j * n + q] = aq[j];
    }
    rotate_pairs(v + p * n, v + q * n, n, s, tau);     /* v's columns p and q */
}

/* Sum of |a(p,q)| over the upper triangle, columns in order. */
JACOBI_STEP double off_sum(const double *a, size_t n)
{
    double sm = 0;
#pragma GCC unroll 12
    for (size_t q = 1; q < n; q++)
#pragma GCC unroll 12
        for (size_t p = 0; p < q; p++)
            sm += fabs(a[q * n + p]);
    return sm;
}

/* 1 when the strict upper triangle is all zero (the same as off_sum(a) == 0). */
JACOBI_STEP int off_zero(const double *a, size_t n)
{
    for (size_t q = 1; q < n; q++)
        for (size_t p = 0; p < q; p++)
            if (a[q * n + p] != 0)
                return 0;
    return 1;
}

/* 1 when a(p,q) is below the rounding of both d[p] and d[q] (the test of the late sweeps). */
JACOBI_STEP int negligible(double apq, double dp, double dq)
{
    double g = 100.0 * fabs(apq);
    return fabs(dp) + g == fabs(dp) && fabs(dq) + g == fabs(dq);
}

/* 1 when every off-diagonal entry is zero or negligible: the next sweep would only set them
 * to zero, changing neither d nor v, and the one after would find nothing left. */
JACOBI_STEP int all_negligible(const double *a, size_t n, const double *d)
{
#pragma GCC unroll 12
    for (size_t p = 0; p + 1 < n; p++)
#pragma GCC unroll 12
        for (size_t q = p + 1; q < n; q++) {
            double apq = a[q * n + p];
            if (apq != 0 && !negligible(apq, d[p], d[q]))
                return 0;
        }
    return 1;
}

/* The sweeps over the upper triangle of a; v accumulates the rotations. 0 on convergence.
 * The first sweeps rotate only the large entries (Rutishauser's threshold); from the fifth
 * on an entry below the rounding of both its diagonal entries is set to zero instead. */
JACOBI_STEP int sweeps(double *a, double *v, size_t n, double *d)
{
    double b[VO_JACOBI_MAX], z[VO_JACOBI_MAX];
    for (size_t i = 0; i < n; i++) {
        b[i] = d[i] = a[i * n + i];
        z[i] = 0;
    }
    for (int sweep = 1; sweep <= MAX_SWEEPS; sweep++) {
        if (sweep <= 4) {
            double tresh = 0.0;
            if (sweep < 4) {
                double sm = off_sum(a, n);
                if (sm == 0)
                    return 0;
                tresh = 0.2 * sm / (double)(n * n);
            } else if (off_zero(a, n)) {
                return 0;
            }
            for (size_t p = 0; p + 1 < n; p++)
                for (size_t q = p + 1; q < n; q++)
                    if (fabs(a[q * n + p]) > tresh)
                        annihilate(a, v, n, p, q, d, z);
        } else {
            if (off_zero(a, n))
                return 0;
            for (size_t p = 0; p + 1 < n; p++)
                for (size_t q = p + 1; q < n; q++) {
                    double apq = a[q * n + p];
                    if (apq == 0 || negligible(apq, d[p], d[q]))
                        a[q * n + p] = 0; /* below the rounding of both diagonal entries */
                    else
                        annihilate(a, v, n, p, q, d, z);
                }
        }
#pragma GCC unroll 6
        for (size_t i = 0; i < n; i++) {
            b[i] += z[i];
            d[i] = b[i];
            z[i] = 0;
        }
        /* the two sweeps that would only zero what is left and then find nothing */
        if (sweep >= 4 && sweep + 2 <= MAX_SWEEPS && all_negligible(a, n, d))
            return 0;
    }
    return -1;
}

/* Ascending eigenvalues (stable insertion sort), each eigenvector's largest entry (the
 * first of equal ones) positive. */
JACOBI_STEP void sort_and_sign(size_t n, const double *d, const double *v, double *A, double *w)
{
    size_t idx[VO_JACOBI_MAX];
    for (size_t i = 0; i < n; i++) {
        idx[i] = i;
        for (size_t k = i; k > 0 && d[idx[k - 1]] > d[idx[k]]; k--) {
            size_t t = idx[k];
            idx[k] = idx[k - 1];
            idx[k - 1] = t;
        }
    }
    for (size_t c = 0; c < n; c++) {
        const double *src = v + idx[c] * n;
        double big = src[0], abig = fabs(big);
#pragma GCC unroll 6
        for (size_t k = 1; k < n; k++)
            if (fabs(src[k]) > abig) {
                big = src[k];
                abig = fabs(big);
            }
        double sg = big < 0 ? -1.0 : 1.0;
        w[c] = d[idx[c]];
#pragma GCC unroll 6
        for (size_t k = 0; k < n; k++)
            A[c * n + k] = sg * src[k];
    }
}

JACOBI_STEP int eigen(size_t n, double *A, double *w)
{
    double a[VO_JACOBI_MAX * VO_JACOBI_MAX], v[VO_JACOBI_MAX * VO_JACOBI_MAX];
    double d[VO_JACOBI_MAX];
    if (n > VO_JACOBI_MAX)
        return -1;
    double nf = 0; /* x - x is NaN exactly when x is not finite */
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i <= j; i++)
            nf += A[j * n + i] - A[j * n + i];
    if (nf != 0 || isnan(nf))
        return -1;
#pragma GCC unroll 12
    for (size_t j = 0; j < n; j++)  /* a whole from A's upper triangle */
#pragma GCC unroll 12
        for (size_t i = 0; i <= j; i++)
            a[j * n + i] = a[i * n + j] = A[j * n + i];
    memset(v, 0, n * n * sizeof(double));
    for (size_t i = 0; i < n; i++)
        v[i * n + i] = 1.0;
    if (sweeps(a, v, n, d) != 0)
        return -1;
    sort_and_sign(n, d, v, A, w);
    return 0;
}

int vo_jacobi_eigen(size_t n, double *A, double *w)
{
    /* one body: with the order a constant the compiler unrolls the short loops and drops
     * the index arithmetic (the same operations in the same order: the same bits) */
    if (n == 6)
        return eigen(6, A, w);
    return eigen(n, A, w);
}
