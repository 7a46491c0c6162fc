/* solve/modal.c: K phi = w^2 M phi through M's Cholesky factor (dsygst + dsyevd, or Jacobi
 * for at most two bodies), KED, labels. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "solve/modal_impl.h"
#include "solve/jacobi.h"
#include "model/problem_impl.h"
#include "core/blas.h"

/* The small-matrix steps are inlined into a body per order: with the order of one body a
 * constant the compiler unrolls the short loops (the same operations: the same bits). */
#if defined(__GNUC__)
#define SMALL_STEP static inline __attribute__((always_inline))
#else
#define SMALL_STEP static inline
#endif

struct vibopt_modal {
    size_t n;
    lapack_int ln;
    double *L;          /* Cholesky factor of M (lower, column-major) */
    double *A;          /* work: L^-1 K L^-T, then its eigenvectors */
    double *Mphi;       /* M phi */
    double *work;
    lapack_int *iwork;
    lapack_int lwork, liwork;
    double *svd;        /* degenerate-cluster alignment scratch */
    double *svdwork;
    lapack_int lsvdwork;
    lapack_int *jpvt;
    lapack_int *rows;   /* n: a cluster's chosen DOFs (align_cluster) */
    size_t *lfirst, *llast; /* L's envelope: row i from column lfirst[i], column i to row llast[i] */
    int rigid_m;        /* 1: M is m I3 then J per body, nothing else (assemble_mass's) */
    vibopt_modes res;
    char errmsg[VO_ERRMSG_MAX];
};

static int alloc_result(vibopt_modes *r, size_t n)
{
    size_t nn = n * n;
    r->n = n;
    r->omega2 = calloc(n, sizeof(double));
    r->freq_hz = calloc(n, sizeof(double));
    r->phi = calloc(nn, sizeof(double));
    r->shape = calloc(nn, sizeof(double));
    r->ked = calloc(nn, sizeof(double));
    r->dominant = calloc(n, sizeof(size_t));
    r->decoupling = calloc(n, sizeof(double));
    r->cluster = calloc(n, sizeof(size_t));
    r->static_rate_hz = malloc((n ? n : 1) * sizeof(double));
    for (size_t k = 0; r->static_rate_hz && k < n; k++)
        r->static_rate_hz[k] = NAN; /* none: only a dynamic solve fills them (a workspace is
                                     * run dynamic always or never) */
    return r->omega2 && r->freq_hz && r->phi && r->shape && r->ked && r->dominant &&
           r->decoupling && r->cluster && r->static_rate_hz;
}

/* Ask LAPACK for the work sizes once, so that solving never allocates. */
static int plan_work(vibopt_modal *w)
{
    double q;
    lapack_int iq;
    lapack_int info = LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'L', w->ln, w->A, w->ln,
                                          w->res.omega2, &q, -1, &iq, -1);
    if (info != 0)
        return 0;
    w->lwork = (lapack_int)q;
    w->liwork = iq;
    w->work = malloc((size_t)w->lwork * sizeof(double));
    w->iwork = malloc((size_t)w->liwork * sizeof(lapack_int));
    /* SVD of at most n x n plus pivoted QR of an n x n matrix */
    w->lsvdwork = (lapack_int)(8 * w->n + 64);
    w->svdwork = malloc((size_t)w->lsvdwork * sizeof(double));
    w->svd = malloc((4 * w->n * w->n + 2 * w->n) * sizeof(double));
    w->jpvt = malloc((w->n ? w->n : 1) * sizeof(lapack_int));
    w->rows = malloc((w->n ? w->n : 1) * sizeof(lapack_int));
    return w->work && w->iwork && w->svdwork && w->svd && w->jpvt && w->rows;
}

/* 1 when each body's 6x6 block of M is m I3 then J, nothing coupling translation and
 * rotation (as assemble_mass builds it; the KED then skips the zero products). */
static int rigid_mass(const double *M, size_t n)
{
    for (size_t b0 = 0; b0 < n; b0 += 6)
        for (size_t c = b0; c < b0 + 6; c++)
            for (size_t i = b0; i < b0 + 6; i++) {
                int rot_c = c >= b0 + 3, rot_i = i >= b0 + 3;
                if (rot_c != rot_i || (!rot_c && i != c))
                    if (M[c * n + i] != 0)
                        return 0;
            }
    return 1;
}

vibopt_modal *vibopt_modal_create(const vibopt_system *s)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(s, NULL);
    vibopt_modal *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    size_t n = s->n;
    w->n = n;
    w->ln = (lapack_int)n;
    w->L = malloc(n * n * sizeof(double));
    w->A = malloc(n * n * sizeof(double));
    w->Mphi = malloc(n * n * sizeof(double));
    if (!w->L || !w->A || !w->Mphi || !alloc_result(&w->res, n) || !plan_work(w))
        goto fail;
    memcpy(w->L, s->M, n * n * sizeof(double));
    if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', w->ln, w->L, w->ln) != 0)
        goto fail; /* M not positive definite: the parser rejects such inertia */
    /* M is block diagonal (m I and J per body), so L is mostly zeros: the substitutions of
     * the small path skip them (exactly: only zero products are left out) */
    w->lfirst = malloc((n ? n : 1) * sizeof(size_t));
    w->llast = malloc((n ? n : 1) * sizeof(size_t));
    if (!w->lfirst || !w->llast)
        goto fail;
    for (size_t i = 0; i < n; i++) {
        w->lfirst[i] = i;
        w->llast[i] = i;
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++)
            if (w->L[j * n + i] != 0) {
                if (j < w->lfirst[i])
                    w->lfirst[i] = j;
                w->llast[j] = i;
            }
    w->rigid_m = rigid_mass(s->M, n);
    return w;
fail:
    vibopt_modal_free(w);
    return NULL;
}

void vibopt_modal_free(vibopt_modal *w)
{
    if (!w)
        return;
    free(w->L);
    free(w->A);
    free(w->Mphi);
    free(w->work);
    free(w->iwork);
    free(w->svd);
    free(w->svdwork);
    free(w->jpvt);
    free(w->rows);
    free(w->lfirst);
    free(w->llast);
    free(w->res.omega2);
    free(w->res.freq_hz);
    free(w->res.phi);
    free(w->res.shape);
    free(w->res.ked);
    free(w->res.dominant);
    free(w->res.decoupling);
    free(w->res.cluster);
    free(w->res.static_rate_hz);
    free(w);
}

/* Up to VO_JACOBI_MAX DOFs: A = L^-1 K L^-T and phi = L^-T Y by plain substitution around
 * the Jacobi solve, since LAPACK's call overhead dominates at this size (README, "How
 * vibopt computes"). Returns 0 when Jacobi declined (the LAPACK path then runs). */
SMALL_STEP int run_small_n(vibopt_modal *w, const vibopt_system *s, size_t n)
{
    const double *L = w->L, *K = s->K;
    double *Y = w->Mphi, *A = w->A, *phi = w->res.phi; /* Mphi is free until the KED */
    for (size_t c = 0; c < n; c++)    /* Y = L^-1 K */
#pragma GCC unroll 6
        for (size_t i = 0; i < n; i++) {
            double v = K[c * n + i];
            for (size_t k = w->lfirst[i]; k < i; k++)
                v -= L[k * n + i] * Y[c * n + k];
            Y[c * n + i] = v / L[i * n + i];
        }
    /* A = L^-1 Y^T = L^-1 K L^-T (K symmetric); its upper triangle only (what Jacobi
     * reads), each column's rows down to the diagonal needing none below it */
    for (size_t c = 0; c < n; c++)
#pragma GCC unroll 6
        for (size_t i = 0; i <= c; i++) {
            double v = Y[i * n + c];
            for (size_t k = w->lfirst[i]; k < i; k++)
                v -= L[k * n + i] * A[c * n + k];
            A[c * n + i] = v / L[i * n + i];
        }
    if (vo_jacobi_eigen(n, A, w->res.omega2) != 0)
        return 0;
    for (size_t c = 0; c < n; c++)    /* phi = L^-T Y: back substitution */
#pragma GCC unroll 6
        for (size_t i = n; i-- > 0;) {
            double v = A[c * n + i];
            for (size_t k = i + 1; k <= w->llast[i]; k++)
                v -= L[i * n + k] * phi[c * n + k];
            phi[c * n + i] = v / L[i * n + i];
        }
    return 1;
}

static int run_small(vibopt_modal *w, const vibopt_system *s)
{
    return w->n == 6    ? run_small_n(w, s, 6)
           : w->n == 12 ? run_small_n(w, s, 12)   /* two bodies: a link's rod, a subframe */
                        : run_small_n(w, s, w->n);
}

static vibopt_status run_lapack(vibopt_modal *w, const vibopt_system *s)
{
    size_t n = w->n;
    lapack_int ln = w->ln, info;
    memcpy(w->A, s->K, n * n * sizeof(double));
    info = LAPACKE_dsygst_work(LAPACK_COL_MAJOR, 1, 'L', ln, w->A, ln, w->L, ln);
    if (info == 0)
        info = LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'L', ln, w->A, ln, w->res.omega2,
                                   w->work, w->lwork, w->iwork, w->liwork);
    if (info != 0)
        return VO_ERR(w, VIBOPT_ENUMERIC, "eigen-solver failed (LAPACK info %d)", (int)info);
    /* phi = L^-T y keeps phi^T M phi = I */
    memcpy(w->res.phi, w->A, n * n * sizeof(double));
    info = LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'L', 'T', 'N', ln, ln, w->L, ln, w->res.phi, ln);
    if (info != 0)
        return VO_ERR(w, VIBOPT_ENUMERIC, "triangular solve failed (LAPACK info %d)", (int)info);
    return VIBOPT_OK;
}

vibopt_status vo_modal_run_fast(vibopt_modal *w, const vibopt_system *s)
{
    size_t n = w->n;
    w->res.valid = 0;
    w->res.dynamic = 0;
    if (n > VO_JACOBI_MAX || !run_small(w, s)) {
        vibopt_status st = run_lapack(w, s);
        if (st != VIBOPT_OK)
            return st;
    }
    for (size_t r = 0; r < n; r++) {
        double w2 = w->res.omega2[r];
        if (!isfinite(w2))
            return VO_ERR(w, VIBOPT_ENUMERIC, "eigenvalue %zu is not finite", r + 1);
        w->res.freq_hz[r] = sqrt(w2 > 0 ? w2 : 0) / (2 * VO_PI);
    }
    w->res.valid = 1;
    return VIBOPT_OK;
}

/* Group modes whose w^2 agree to VIBOPT_DEGENERATE_RTOL (relative to the largest). */
static void find_clusters(vibopt_modes *r)
{
    double scale = fabs(r->omega2[r->n ? r->n - 1 : 0]);
    r->any_degenerate = 0;
    for (size_t i = 0; i < r->n; i++) {
        r->cluster[i] = i;
        double big = fabs(r->omega2[i]), lo = 1e-3 * scale;
        if (i > 0 && fabs(r->omega2[i] - r->omega2[i - 1]) <=
                         VIBOPT_DEGENERATE_RTOL * (big > lo || isnan(lo) ? big : lo)) { /* fmax */
            r->cluster[i] = r->cluster[i - 1];
            r->any_degenerate = 1;
        }
    }
}

/* Rotate the m mass-normalised modes phi[:, c0..c0+m) within their degenerate subspace so
 * that each is as close as possible to one DOF axis: pick m DOFs by pivoted QR of the
 * block's rows, and apply the orthogonal polar factor that makes that m x m block
 * symmetric positive definite (diagonal when the axes are exactly representable). Any m up
 * to n: a cluster of 100 identical bodies' modes is rotated whole (an earlier cap of 64
 * chosen rows against the SVD's m x m broke such clusters' shapes, issue 21 item 5). */
static void align_cluster(vibopt_modal *w, size_t c0, size_t m)
{
    size_t n = w->n;
    double *P = w->res.phi + c0 * n;
    double *Pt = w->svd;                 /* m x n: P^T, column-major */
    double *S = Pt + n * n;              /* m x m; then Q */
    double *U = S + n * n, *VT = U + n * n, *tau = VT + n * n, *sv = tau + n;
    lapack_int lm = (lapack_int)m, ln = (lapack_int)n, *rows = w->rows;
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < m; j++)
            Pt[k * m + j] = P[j * n + k];
    memset(w->jpvt, 0, n * sizeof(lapack_int));
    if (LAPACKE_dgeqp3_work(LAPACK_COL_MAJOR, lm, ln, Pt, lm, w->jpvt, tau, w->svdwork,
                            w->lsvdwork) != 0)
        return;
    /* sort the chosen DOFs so the rotated modes keep DOF order */
    for (size_t j = 0; j < m; j++)
        rows[j] = w->jpvt[j] - 1;
    for (size_t a = 1; a < m; a++)
        for (size_t b = a; b > 0 && rows[b - 1] > rows[b]; b--) {
            lapack_int t = rows[b];
            rows[b] = rows[b - 1];
            rows[b - 1] = t;
        }
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++)
            S[j * m + i] = P[j * n + (size_t)rows[i]];
    if (LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', lm, lm, S, lm, sv, U, lm, VT, lm,
                            w->svdwork, w->lsvdwork) != 0)
        return;
    /* Q = V U^T into S (dgesvd is done with it): (V U^T)[l][j] = sum_t V[l][t] U[j][t] */
    for (size_t j = 0; j < m; j++)
        for (size_t l = 0; l < m; l++) {
            double q = 0;
            for (size_t t = 0; t < m; t++)
                q += VT[l * m + t] * U[t * m + j];
            S[j * m + l] = q;
        }
    /* P <- P Q (written into Pt as scratch, n x m column-major); each entry summed over l in
     * order from 0, the innermost loop running down the columns (contiguous) */
    memset(Pt, 0, n * m * sizeof(double));
    for (size_t j = 0; j < m; j++)
        for (size_t l = 0; l < m; l++) {
            const double q = S[j * m + l], *pl = P + l * n;
            double *out = Pt + j * n;
            for (size_t k = 0; k < n; k++)
                out[k] += pl[k] * q;
        }
    for (size_t j = 0; j < m; j++)
        memcpy(P + j * n, Pt + j * n, n * sizeof(double));
}

/* Mphi = M phi; M is block-diagonal (one 6x6 block per body), so n^2 * 6, not n^3. With
 * M as assemble_mass builds it (rigid_m) a translational row has one product and a
 * rotational row three: the ones left out are exact zeros. */
SMALL_STEP void mass_phi_n(const vibopt_modal *w, const double *M, const double *phi,
                           double *Mphi, size_t n)
{
    for (size_t c = 0; c < n; c++) {
        const double *ph = phi + c * n;
        double *mp = Mphi + c * n;
        for (size_t b0 = 0; b0 < n; b0 += 6) {
            if (!w->rigid_m) {
                for (size_t i = b0; i < b0 + 6; i++) {
                    double acc = 0;
                    for (size_t k = b0; k < b0 + 6; k++)
                        acc += M[k * n + i] * ph[k];
                    mp[i] = acc;
                }
                continue;
            }
            for (size_t i = b0; i < b0 + 3; i++)
                mp[i] = M[i * n + i] * ph[i];
            const double *J3 = M + (b0 + 3) * n, *J4 = J3 + n, *J5 = J4 + n;
            for (size_t i = b0 + 3; i < b0 + 6; i++)
                mp[i] = J3[i] * ph[b0 + 3] + J4[i] * ph[b0 + 4] + J5[i] * ph[b0 + 5];
        }
    }
}

SMALL_STEP void compute_ked_n(vibopt_modal *w, const vibopt_system *s, size_t n)
{
    vibopt_modes *r = &w->res;
    mass_phi_n(w, s->M, r->phi, w->Mphi, n);
    for (size_t c = 0; c < n; c++) {
        const double *ph = r->phi + c * n, *mp = w->Mphi + c * n;
        double *ked = r->ked + c * n;
        double tot = 0;
#pragma GCC unroll 6
        for (size_t k = 0; k < n; k++)
            tot += ph[k] * mp[k];
        size_t best = 0;
        double kbest = 0;
#pragma GCC unroll 6
        for (size_t k = 0; k < n; k++) {
            double e = ph[k] * mp[k] / tot;
            ked[k] = e;
            if (k == 0 || e > kbest) {
                best = k;
                kbest = e;
            }
        }
        r->dominant[c] = best;
        r->decoupling[c] = kbest;
    }
}

/* shape: largest |component| scaled to +1; phi gets the same sign so both agree. */
SMALL_STEP void compute_shapes_n(vibopt_modes *r, size_t n)
{
    for (size_t c = 0; c < n; c++) {
        double *ph = r->phi + c * n, *sh = r->shape + c * n;
        size_t imax = 0;
        double a = ph[0];
#pragma GCC unroll 6
        for (size_t k = 1; k < n; k++)
            if (fabs(ph[k]) > fabs(a) * (1 + 1e-12)) {
                imax = k;
                a = ph[k];
            }
        if (a < 0) {
#pragma GCC unroll 6
            for (size_t k = 0; k < n; k++)
                ph[k] = -ph[k];
        }
        a = fabs(a);
#pragma GCC unroll 6
        for (size_t k = 0; k < n; k++)
            sh[k] = a > 0 ? ph[k] / a : 0;
        sh[imax] = 1.0;
    }
}

static void compute_ked(vibopt_modal *w, const vibopt_system *s)
{
    if (w->n == 6)
        compute_ked_n(w, s, 6);
    else
        compute_ked_n(w, s, w->n);
}

static void compute_shapes(vibopt_modes *r)
{
    if (r->n == 6)
        compute_shapes_n(r, 6);
    else
        compute_shapes_n(r, r->n);
}

void vo_modal_finish(vibopt_modal *w, const vibopt_system *s)
{
    vibopt_modes *r = &w->res;
    if (!r->valid)
        return;
    find_clusters(r);
    for (size_t i = 0; i < r->n;) {
        size_t j = i + 1;
        while (j < r->n && r->cluster[j] == i)
            j++;
        if (j - i > 1)
            align_cluster(w, i, j - i);
        i = j;
    }
    compute_shapes(r);
    compute_ked(w, s);
    r->valid = 2;
}

vibopt_status vibopt_modal_run(vibopt_modal *w, const vibopt_system *s)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(w, VIBOPT_EARG);
    VO_ARG_MSG(w, s && s->n == w->n,
               "vibopt_modal_run: no system (NULL), or not of the planned size");
    vibopt_status st = vo_modal_run_fast(w, s);
    if (st == VIBOPT_OK)
        vo_modal_finish(w, s);
    return st;
}

const vibopt_modes *vibopt_modal_get(const vibopt_modal *w) { return w ? &w->res : NULL; }
vibopt_modes *vo_modal_result(vibopt_modal *w) { return &w->res; }
const char *vibopt_modal_errmsg(const vibopt_modal *w) { return w ? w->errmsg : VO_NO_HANDLE; }
