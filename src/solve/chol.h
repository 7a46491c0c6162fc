/* solve/chol.h: Cholesky factor, solve and condition estimate of a symmetric positive
 * definite matrix, by hand for small orders and through LAPACK above (internal). */
#ifndef VO_CHOL_H
#define VO_CHOL_H

#include <stddef.h>
#include <lapacke.h>

/* Largest order the hand-written path takes (two bodies); LAPACK above. */
#define VO_CHOL_SMALL 12

/* A (n x n column-major, lower triangle read) := its lower Cholesky factor L, as dpotrf
 * 'L' (the strict upper triangle is left alone). Returns 0, or > 0 when A is not positive
 * definite (the order of the failing minor, as dpotrf's info). */
lapack_int vo_chol_factor(size_t n, double *A);

/* Reciprocal condition number in the 1-norm of the matrix K (n x n, full symmetric
 * storage) whose factor is L, estimated as dpocon does (Hager and Higham's estimator,
 * LAPACK's dlacn2, same iteration). work: 3 n doubles, iwork: n. Returns 0 (rcond set; 0
 * when the estimate overflows) or LAPACK's info. */
lapack_int vo_chol_rcond(size_t n, const double *K, const double *L, double *rcond,
                         double *work, lapack_int *iwork);

/* A certified lower bound on 1 / (||K||_1 ||(L L^T)^-1||_1), K as vo_chol_rcond takes it:
 * ||(L L^T)^-1||_1 <= ||L^-1||_1 ||L^-1||_inf, each bounded by one solve with L's
 * comparison matrix (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed.,
 * section 8.3). vo_chol_rcond's estimate is of the same factor from below, so it is at
 * least this bound to the rounding of its solves; about a fifth of its cost. 0 when not
 * available (n > VO_CHOL_SMALL, a zero or non-finite norm). work: n doubles. */
double vo_chol_rcond_bound(size_t n, const double *K, const double *L, double *work);

/* B (n x nrhs column-major) := K^-1 B with K = L L^T, as dpotrs 'L'. Returns 0 or info. */
lapack_int vo_chol_solve(size_t n, size_t nrhs, const double *L, double *B);

#endif
