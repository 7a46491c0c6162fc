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

/* One plane rotation's update of the pair (a(i,j), a(k,l)), column-major order n. */
static void rotate(double *a, size_t n, size_t i, size_t j, size_t k, size_t l, double s,
                   double tau)
{
    double g = a[j * n + i], h = a[l * n + k];
    a[j * n + i] = g - s * (h + g * tau);
    a[l * n + k] = h + s * (g - h * tau);
}

/* Zero a(p,q) (p < q) by a rotation of rows and columns p, q; the upper triangle holds a. */
static void annihilate(double *a, double *v, size_t n, size_t p, size_t q, double *d,
                       double *z)
{
    double apq = a[q * n + p], g = 100.0 * fabs(apq), h = d[q] - d[p], t;
    if (fabs(h) + g == fabs(h)) {
        t = apq / h; /* theta so large that t = 1 / (2 theta) to rounding */
    } else {
        double theta = 0.5 * h / apq;
        t = 1.0 / (fabs(theta) + sqrt(1.0 + theta * theta));
        if (theta < 0)
            t = -t;
    }
    double c = 1.0 / sqrt(1.0 + t * t), s = t * c, tau = s / (1.0 + c);
    h = t * apq;
    z[p] -= h;
    z[q] += h;
    d[p] -= h;
    d[q] += h;
    a[q * n + p] = 0;
    for (size_t j = 0; j < p; j++)
        rotate(a, n, j, p, j, q, s, tau);
    for (size_t j = p + 1; j < q; j++)
        rotate(a, n, p, j, j, q, s, tau);
    for (size_t j = q + 1; j < n; j++)
        rotate(a, n, p, j, q, j, s, tau);
    for (size_t j = 0; j < n; j++)
        rotate(v, n, j, p, j, q, s, tau);
}

/* The sweeps over the upper triangle of a; v accumulates the rotations. 0 on convergence. */
static int sweeps(double *a, double *v, size_t n, double *d)
{
    double b[VO_JACOBI_MAX], z[VO_JACOBI_MAX];
    for (size_t i = 0; i < n; i++) {
        b[i] = d[i] = a[i * n + i];
        z[i] = 0;
    }
    for (int sweep = 1; sweep <= MAX_SWEEPS; sweep++) {
        double sm = 0;
        for (size_t q = 1; q < n; q++)
            for (size_t p = 0; p < q; p++)
                sm += fabs(a[q * n + p]);
        if (sm == 0)
            return 0;
        /* the first sweeps rotate only the large entries (Rutishauser's threshold) */
        double tresh = sweep < 4 ? 0.2 * sm / (double)(n * n) : 0.0;
        for (size_t p = 0; p + 1 < n; p++)
            for (size_t q = p + 1; q < n; q++) {
                double g = 100.0 * fabs(a[q * n + p]);
                if (sweep > 4 && fabs(d[p]) + g == fabs(d[p]) && fabs(d[q]) + g == fabs(d[q]))
                    a[q * n + p] = 0; /* below the rounding of both diagonal entries */
                else if (fabs(a[q * n + p]) > tresh)
                    annihilate(a, v, n, p, q, d, z);
            }
        for (size_t i = 0; i < n; i++) {
            b[i] += z[i];
            d[i] = b[i];
            z[i] = 0;
        }
    }
    return -1;
}

/* Ascending eigenvalues (stable insertion sort), each eigenvector's largest entry positive. */
static void sort_and_sign(size_t n, const double *d, const double *v, double *A, double *w)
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
        size_t big = 0;
        for (size_t k = 1; k < n; k++)
            if (fabs(src[k]) > fabs(src[big]))
                big = k;
        double sg = src[big] < 0 ? -1.0 : 1.0;
        w[c] = d[idx[c]];
        for (size_t k = 0; k < n; k++)
            A[c * n + k] = sg * src[k];
    }
}

int vo_jacobi_eigen(size_t n, double *A, double *w)
{
    double a[VO_JACOBI_MAX * VO_JACOBI_MAX], v[VO_JACOBI_MAX * VO_JACOBI_MAX];
    double d[VO_JACOBI_MAX];
    if (n > VO_JACOBI_MAX)
        return -1;
    for (size_t k = 0; k < n * n; k++)
        if (!isfinite(A[k]))
            return -1;
    memcpy(a, A, n * n * sizeof(double));
    memset(v, 0, n * n * sizeof(double));
    for (size_t i = 0; i < n; i++)
        v[i * n + i] = 1.0;
    if (sweeps(a, v, n, d) != 0)
        return -1;
    sort_and_sign(n, d, v, A, w);
    return 0;
}
