/* solve/cmodes.c: complex (state-space) modes for exact transient responses with any damping. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "solve/cmodes.h"
#include "solve/chol.h"
#include "model/problem_impl.h"

/* Smallest reciprocal condition number (1-norm, zgecon) of the eigenvector matrix V for
 * which the modal participations V^-1 b mean something. Exactly critical damping makes V
 * singular to rounding (rcond ~1e-16); a damping merely near critical leaves ~1e-8. */
#define VO_CMODES_RCOND_MIN 1e-13

vo_cmodes *vo_cmodes_create(size_t n)
{
    vo_cmodes *cm = calloc(1, sizeof *cm);
    if (!cm || n == 0) {
        free(cm);
        return NULL;
    }
    size_t N = 2 * n;
    cm->n = n;
    cm->N = N;
    cm->lam = malloc(N * sizeof *cm->lam);
    cm->weight = malloc(N * sizeof *cm->weight);
    cm->col = malloc(N * sizeof *cm->col);
    cm->Vq = malloc(n * N * sizeof *cm->Vq);
    cm->L = malloc(n * n * sizeof(double));
    cm->Mf = malloc(n * n * sizeof(double));
    cm->Kt = malloc(n * n * sizeof(double));
    cm->Ct = malloc(n * n * sizeof(double));
    cm->A = malloc(N * N * sizeof(double));
    cm->wr = malloc(N * sizeof(double));
    cm->wi = malloc(N * sizeof(double));
    cm->VR = malloc(N * N * sizeof(double));
    cm->V = malloc(N * N * sizeof *cm->V);
    cm->zwork = malloc(2 * N * sizeof *cm->zwork);
    cm->zb = malloc(N * sizeof *cm->zb);
    cm->rwork = malloc(2 * N * sizeof(double));
    cm->ipiv = malloc(N * sizeof(int));
    if (!cm->lam || !cm->weight || !cm->col || !cm->Vq || !cm->L || !cm->Mf || !cm->Kt ||
        !cm->Ct || !cm->A || !cm->wr || !cm->wi || !cm->VR || !cm->V || !cm->zwork ||
        !cm->zb || !cm->rwork || !cm->ipiv)
        goto fail;
    /* workspace query of dgeev, once */
    double q = 0, dummy = 0;
    lapack_int ln = (lapack_int)N;
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', ln, cm->A, ln, cm->wr, cm->wi, &dummy,
                           1, cm->VR, ln, &q, -1) != 0)
        goto fail;
    cm->lwork = (size_t)q + 1;
    cm->work = malloc(cm->lwork * sizeof(double));
    if (!cm->work)
        goto fail;
    return cm;
fail:
    vo_cmodes_free(cm);
    return NULL;
}

void vo_cmodes_free(vo_cmodes *cm)
{
    if (!cm)
        return;
    free(cm->lam);
    free(cm->weight);
    free(cm->col);
    free(cm->Vq);
    free(cm->L);
    free(cm->Mf);
    free(cm->Kt);
    free(cm->Ct);
    free(cm->A);
    free(cm->wr);
    free(cm->wi);
    free(cm->VR);
    free(cm->V);
    free(cm->zwork);
    free(cm->zb);
    free(cm->rwork);
    free(cm->ipiv);
    free(cm->work);
    free(cm);
}

/* X := L^-1 S L^-T for one or two bodies by two substitutions (Y = L^-1 S, X = L^-1 Y^T),
 * as the modal solve does: dsygst's call overhead is most of its cost at this size. */
static void congruence_small(const vo_cmodes *cm, double *X, const double *S)
{
    size_t n = cm->n;
    const double *L = cm->L;
    double *Y = cm->VR; /* free until the eigen-solve */
    for (size_t c = 0; c < n; c++)
        for (size_t i = 0; i < n; i++) {
            double v = S[c * n + i];
            for (size_t k = 0; k < i; k++)
                v -= L[k * n + i] * Y[c * n + k];
            Y[c * n + i] = v / L[i * n + i];
        }
    for (size_t c = 0; c < n; c++)
        for (size_t i = 0; i < n; i++) {
            double v = Y[i * n + c];
            for (size_t k = 0; k < i; k++)
                v -= L[k * n + i] * X[c * n + k];
            X[c * n + i] = v / L[i * n + i];
        }
    for (size_t j = 0; j < n; j++) /* exactly symmetric, as the dsygst path's mirror */
        for (size_t i = j + 1; i < n; i++)
            X[i * n + j] = X[j * n + i] = 0.5 * (X[i * n + j] + X[j * n + i]);
}

/* X := L^-1 X L^-T (dsygst fills the lower triangle only; mirror it). */
static vibopt_status congruence(vo_cmodes *cm, double *X, const double *src)
{
    size_t n = cm->n;
    if (n <= VO_CHOL_SMALL) {
        congruence_small(cm, X, src);
        return VIBOPT_OK;
    }
    memcpy(X, src, n * n * sizeof(double));
    lapack_int ln = (lapack_int)n;
    if (LAPACKE_dsygst_work(LAPACK_COL_MAJOR, 1, 'L', ln, X, ln, cm->L, ln) != 0)
        return VIBOPT_ENUMERIC;
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++)
            X[i * n + j] = X[j * n + i];
    return VIBOPT_OK;
}

static vibopt_status factor_inputs(vo_cmodes *cm, const double *M, const double *K,
                                   const double *C, char *msg)
{
    size_t n = cm->n;
    lapack_int ln = (lapack_int)n;
    /* M depends on the bodies only: factor it again only when it has changed (bitwise) */
    if (!cm->have_L || memcmp(cm->Mf, M, n * n * sizeof(double)) != 0) {
        cm->have_L = 0;
        memcpy(cm->L, M, n * n * sizeof(double));
        if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', ln, cm->L, ln) != 0)
            return vo_set_error(msg, VIBOPT_ESINGULAR, "mass matrix is not positive definite");
        memcpy(cm->Mf, M, n * n * sizeof(double));
        cm->have_L = 1;
    }
    /* K must be positive definite: a singular K leaves a rigid-body mode free */
    memcpy(cm->A, K, n * n * sizeof(double));
    if (vo_chol_factor(n, cm->A) != 0) /* by hand up to 12 DOFs (solve/chol.c) */
        return vo_set_error(msg, VIBOPT_ESINGULAR,
                            "stiffness matrix is singular (an unrestrained DOF)");
    if (congruence(cm, cm->Kt, K) != VIBOPT_OK || congruence(cm, cm->Ct, C) != VIBOPT_OK)
        return vo_set_error(msg, VIBOPT_ENUMERIC, "dsygst failed");
    return VIBOPT_OK;
}

static void build_state_matrix(vo_cmodes *cm)
{
    size_t n = cm->n, N = cm->N;
    double *A = cm->A;
    memset(A, 0, N * N * sizeof(double));
    for (size_t i = 0; i < n; i++)
        A[(n + i) * N + i] = 1.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            A[j * N + n + i] = -cm->Kt[j * n + i];
            A[(n + j) * N + n + i] = -cm->Ct[j * n + i];
        }
}

/* Reduced mode list and Vq = L^-T V_top from dgeev's packed real pairs (VR's top rows
 * are transformed in place; V, holding the LU, is not touched). */
static vibopt_status collect_modes(vo_cmodes *cm, char *msg)
{
    size_t n = cm->n, N = cm->N;
    lapack_int ln = (lapack_int)n, lN = (lapack_int)N;
    if (LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'L', 'T', 'N', ln, lN, cm->L, ln, cm->VR, lN) != 0)
        return vo_set_error(msg, VIBOPT_ENUMERIC, "triangular solve failed");
    cm->nm = 0;
    cm->omega_min = INFINITY;
    cm->omega_max = 0;
    double big = 0;
    for (size_t j = 0; j < N; j++)
        big = fmax(big, hypot(cm->wr[j], cm->wi[j]));
    for (size_t j = 0; j < N; j++)
        if (hypot(cm->wr[j], cm->wi[j]) <= 1e-6 * big)
            /* K passed Cholesky but is singular to rounding: a nearly free DOF */
            return vo_set_error(msg, VIBOPT_ESINGULAR,
                                "stiffness matrix is singular (an unrestrained DOF)");
    for (size_t j = 0; j < N; j++) {
        if (cm->wi[j] < 0 || (cm->wi[j] > 0 && j + 1 >= N))
            continue;   /* second member of a pair */
        const double *re = cm->VR + j * N;
        double complex l = cm->wr[j] + I * cm->wi[j];
        double mag = cabs(l);
        if (creal(l) > 0) {
            /* K > 0 and C >= 0 make Re <= 0; a small positive real part is rounding */
            if (creal(l) > 1e-8 * mag)
                return vo_set_error(msg, VIBOPT_ENUMERIC, "unstable state matrix");
            l = I * cimag(l);
        }
        size_t m = cm->nm++;
        cm->lam[m] = l;
        cm->weight[m] = cm->wi[j] > 0 ? 2.0 : 1.0;
        cm->col[m] = j;
        for (size_t i = 0; i < n; i++)
            cm->Vq[m * n + i] = cm->wi[j] > 0 ? re[i] + I * re[N + i] : re[i];
        if (mag < cm->omega_min)
            cm->omega_min = mag;
        if (mag > cm->omega_max)
            cm->omega_max = mag;
    }
    return VIBOPT_OK;
}

/* V (p coordinates) from dgeev's packed pairs, then its LU and condition number. */
static vibopt_status factor_eigenvectors(vo_cmodes *cm, char *msg)
{
    size_t N = cm->N;
    lapack_int lN = (lapack_int)N;
    for (size_t j = 0; j < N; j++) {
        const double *re = cm->VR + j * N;
        if (cm->wi[j] == 0) {
            for (size_t i = 0; i < N; i++)
                cm->V[j * N + i] = re[i];
        } else if (cm->wi[j] > 0 && j + 1 < N) {
            for (size_t i = 0; i < N; i++) {
                cm->V[j * N + i] = re[i] + I * re[N + i];
                cm->V[(j + 1) * N + i] = re[i] - I * re[N + i];
            }
        }
    }
    double anorm = LAPACKE_zlange_work(LAPACK_COL_MAJOR, '1', lN, lN, cm->V, lN, cm->rwork);
    if (LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, lN, lN, cm->V, lN, cm->ipiv) != 0)
        return vo_set_error(msg, VIBOPT_ENUMERIC,
                            "state-space eigenvectors are singular (defective system)");
    double rc = 0;
    if (LAPACKE_zgecon_work(LAPACK_COL_MAJOR, '1', lN, cm->V, lN, anorm, &rc, cm->zwork,
                            cm->rwork) != 0)
        rc = 0;
    cm->rcond = rc;
    /* the modal participations are V^-1 b: below the threshold they are rounding error */
    if (!(rc > VO_CMODES_RCOND_MIN))
        return vo_set_error(msg, VIBOPT_ENUMERIC,
                            "state-space eigenvectors are nearly dependent (reciprocal "
                            "condition number %.2g <= %g): a mode is critically damped or the "
                            "system defective, which the modal sum cannot represent; move the "
                            "damping away from critical (change a mount's damping slightly)",
                            rc, VO_CMODES_RCOND_MIN);
    return VIBOPT_OK;
}

vibopt_status vo_cmodes_compute(vo_cmodes *cm, const double *M, const double *K,
                                const double *C, char *msg)
{
    lapack_int lN = (lapack_int)cm->N;
    vibopt_status st = factor_inputs(cm, M, K, C, msg);
    if (st != VIBOPT_OK)
        return st;
    build_state_matrix(cm);
    /* a NaN or infinity would reach dgeev's scaling as an argument error (XERBLA) */
    if (!vo_all_finite(cm->A, cm->N * cm->N))
        return vo_set_error(msg, VIBOPT_ENUMERIC, "the state matrix of the shock has a "
                            "non-finite entry (M, K or C out of range)");
    double dummy = 0;
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', lN, cm->A, lN, cm->wr,
                                         cm->wi, &dummy, 1, cm->VR, lN, cm->work,
                                         (lapack_int)cm->lwork);
    if (info != 0)
        return vo_set_error(msg, VIBOPT_ENUMERIC, "dgeev failed (info %d)", (int)info);
    st = factor_eigenvectors(cm, msg);
    if (st != VIBOPT_OK)
        return st;
    return collect_modes(cm, msg);
}

void vo_cmodes_beta(vo_cmodes *cm, const double *g, double complex *beta)
{
    size_t n = cm->n, N = cm->N;
    lapack_int ln = (lapack_int)n, lN = (lapack_int)N;
    /* b = [0; L^-1 g] in p coordinates; y = L^-1 g by forward substitution. The info of
     * both solves is not checked: vo_cmodes_compute factored L and V successfully (and
     * refused an ill-conditioned V), so only argument errors could be reported here. */
    double *y = cm->rwork;
    memcpy(y, g, n * sizeof(double));
    LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'L', 'N', 'N', ln, 1, cm->L, ln, y, ln);
    for (size_t i = 0; i < n; i++) {
        cm->zb[i] = 0;
        cm->zb[n + i] = y[i];
    }
    LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', lN, 1, cm->V, lN, cm->ipiv, cm->zb, lN);
    for (size_t m = 0; m < cm->nm; m++)
        beta[m] = cm->zb[cm->col[m]];
}

void vo_phi12(double complex z, double complex *phi1, double complex *phi2)
{
    if (cabs(z) < 0.5) {
        /* Taylor: phi1 = sum z^k/(k+1)!, phi2 = sum z^k/(k+2)!; 16 terms reach 1e-18 */
        static const double invf[18] = {
            1.0, 1.0, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720, 1.0 / 5040,
            1.0 / 40320, 1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600,
            1.0 / 6227020800.0, 1.0 / 87178291200.0, 1.0 / 1307674368000.0,
            1.0 / 20922789888000.0, 1.0 / 355687428096000.0};  /* 1/k! */
        double complex p1 = 0, p2 = 0;
        for (int k = 15; k >= 0; k--) {
            p1 = p1 * z + invf[k + 1];
            p2 = p2 * z + invf[k + 2];
        }
        *phi1 = p1;
        *phi2 = p2;
        return;
    }
    double complex e = cexp(z);
    *phi1 = (e - 1.0) / z;
    *phi2 = (e - 1.0 - z) / (z * z);
}
