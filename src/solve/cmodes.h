/* solve/cmodes.h: complex modes of the first-order form of M q'' + C q' + K q = f (internal). */
#ifndef VO_CMODES_IMPL_H
#define VO_CMODES_IMPL_H

#include <complex.h>
#include <stddef.h>
#include "vibopt/status.h"

/* With M = L L^T and p = L^T q the state z = [p; p'] obeys z' = A z + [0; L^-1 f],
 * A = [[0, I], [-L^-1 K L^-T, -L^-1 C L^-T]] (better scaled than the M^-1 form; same
 * eigenvalues). A = V diag(lambda) V^-1. Of each conjugate pair only the member with
 * Im > 0 is kept ("reduced modes", weight 2: the pair's contribution is 2 Re); a real
 * eigenvalue is kept with weight 1. Every displacement response from rest is then
 *   q(t) = Re sum_j weight_j Vq[:, j] beta_j h_j(t),  h_j' = lambda_j h_j + a(t). */
typedef struct vo_cmodes {
    size_t n, N;              /* DOFs, 2 n */
    size_t nm;                /* reduced modes */
    double complex *lam;      /* nm eigenvalues */
    double *weight;           /* nm: 2 (pair) or 1 (real) */
    size_t *col;              /* nm: column of the mode in V */
    double complex *Vq;       /* n x nm column-major: eigenvector displacement in q */
    double omega_min, omega_max; /* smallest and largest |lambda| */
    double rcond;             /* reciprocal condition of V (1-norm) */
    /* workspace, all planned at create */
    double *L, *A, *Kt, *Ct, *wr, *wi, *VR, *work;
    double *Mf;               /* the M that L factors (valid when have_L) */
    int have_L;
    size_t lwork;
    double complex *V, *zwork, *zb;
    double *rwork;
    int *ipiv;
} vo_cmodes;

/* Workspace for n DOFs; NULL when out of memory. */
vo_cmodes *vo_cmodes_create(size_t n);
void vo_cmodes_free(vo_cmodes *cm);

/* Decompose for the n x n column-major M, K, C. M's Cholesky factor is kept and reused
 * while M stays the same (the bodies do not change with the design). VIBOPT_ESINGULAR when M or K is not
 * positive definite (K singular: an unrestrained DOF), VIBOPT_ENUMERIC when the
 * eigen-solver fails or V is numerically singular (defective, e.g. exactly critical
 * damping). msg (VO_ERRMSG_MAX bytes) gets the detail. Allocates nothing. */
vibopt_status vo_cmodes_compute(vo_cmodes *cm, const double *M, const double *K,
                                const double *C, char *msg);

/* Modal participation of the load pattern g (generalised force per unit a(t), length
 * n): beta[j] for the nm reduced modes. Allocates nothing. */
void vo_cmodes_beta(vo_cmodes *cm, const double *g, double complex *beta);

/* phi1(z) = (e^z - 1)/z and phi2(z) = (e^z - 1 - z)/z^2, accurate near z = 0. */
void vo_phi12(double complex z, double complex *phi1, double complex *phi2);

#endif
