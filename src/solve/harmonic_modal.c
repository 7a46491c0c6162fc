/* solve/harmonic_modal.c: (K - w^2 M + i w C)^-1 F by complex modal superposition.
 *
 * Method. With M = L L^T and p = L^T q, the modes of the quadratic eigenproblem
 * (lambda^2 I + lambda Ct + Kt) p = 0 (Kt = L^-1 K L^-T, Ct = L^-1 C L^-T) are those of the
 * first-order matrix [[0, I], [-Kt, -Ct]] (2n; solve/cmodes.c forms the same; one real Schur
 * decomposition, of which only the eigenvectors' top halves p are formed: schur_top).
 * For symmetric K, C and M the left eigenvectors are the right ones, and
 *   (K + s C + s^2 M)^-1 = sum_j x_j x_j^T / ((s - lambda_j) a_j),  a_j = x_j^T (2 lambda_j M + C) x_j
 * over all 2n semisimple eigenvalues (Tisseur and Meerbergen, SIAM Review 43, 2001, section
 * 3.5), so the response to F at s = i w is sum_j u_j / (i w - lambda_j) with the residue
 * vectors u_j = x_j (x_j^T F) / a_j, planned once; a point then costs 2 n^2 (n^3 for the
 * direct LU). A conjugate pair's partner has the residue conj(u_j): with u = ur + i ui,
 *   u / (s - lambda) + conj(u) / (s - conj(lambda)) = ur (al + be) + i ui (al - be),
 * al = 1 / (s - lambda), be = 1 / (s - conj(lambda)), one matrix product per point.
 *
 * When it is not used (the caller solves directly): hysteretic damping, since i Kh is not
 * a frequency-independent first-order term (i Kh = i eta K would need i eta in the state
 * matrix and is exact only at one frequency); a near-defective mode, whose residue divides
 * by an a_j near zero (|a_j| < DEFECT_MIN ||p||^2 (2 |lambda| + ||Ct||): the left and right
 * eigenvectors nearly orthogonal, as at critical damping); two modes closer than
 * CLUSTER_RTOL whose eigenvectors are not a-orthogonal (the formula needs it within a
 * repeated eigenvalue, where the eigenvector basis is arbitrary); and when the superposition
 * disagrees with a direct LU by more than CHECK_RTOL (of the largest response) at the
 * sweep's first, middle or last frequency: the bounds above are necessary conditions, the
 * check is the proof on the problem at hand. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include <cblas.h>
#include "solve/harmonic_modal.h"
#include "core/error.h"

#define DEFECT_MIN 1e-6
#define CLUSTER_RTOL 1e-6
#define CHECK_RTOL 1e-8
#define RESONANCE_RTOL 1e-8
/* Grid points superposed by one matrix product: U (n x 2nm, megabytes for hundreds of
 * DOFs) is then read and packed once per block instead of once per point. */
#define BLOCK 64

struct vo_hmodal {
    size_t n, N, nm;
    int state;               /* 0: plan at the next point; 1: planned; -1: refused */
    int eig_ok;              /* the eigen-part below belongs to Ks, Ms, Cs */
    const double *F0;        /* the sweep's load pattern (borrowed) */
    double om_check[3];      /* the sweep's first, middle and last angular frequency */
    double *Ks, *Ms, *Cs;    /* the system of the eigen-part, compared bitwise */
    double *L, *Kt, *Ct, *A, *wr, *wi, *VR, *work;
    double *tau, *bal;       /* N: dgehrd's reflectors, dgebal's scaling */
    size_t lwork;
    double *P, *CP;          /* n x 2nm: [Re p_j | Im p_j] and Ct times them */
    double complex *lam, *a; /* nm */
    int *pair;               /* nm: 1 for a conjugate pair (its partner implied) */
    double *U;               /* n x 2nm: [Re u_j | Im u_j] */
    double *g, *W, *Y;       /* n: L^-1 F0; 2nm x 2; n x 2 */
    double complex *Z, *Xd;  /* check: n x n dynamic stiffness, n solution */
    const double *grid;      /* the sweep's frequencies (Hz, borrowed), or NULL */
    size_t ngrid, next;      /* their count; the index the next point should have */
    size_t b0, bn;           /* the block in Yb: grid points b0 .. b0 + bn - 1 */
    double *Wb, *Yb;         /* 2N x 2 BLOCK, n x 2 BLOCK: W and Y of a block of points */
    unsigned char ok[BLOCK]; /* 0 for a block point at an undamped resonance */
    lapack_int *ipiv;
};

/* LAPACK's Hessenberg QR (the one dhseqr calls above 75 rows), called directly for its
 * ILOZ/IHIZ: it then applies its rotations to rows ILOZ..IHIZ of Z only. */
extern void dlaqr0_(const int *wantt, const int *wantz, const int *n, const int *ilo,
                    const int *ihi, double *h, const int *ldh, double *wr, double *wi,
                    const int *iloz, const int *ihiz, double *z, const int *ldz, double *work,
                    const int *lwork, int *info);

/* The workspace (in doubles) of the Schur steps below, from LAPACK's own queries; 0 when a
 * query fails or the order does not fit an int. */
static size_t schur_workspace(vo_hmodal *h)
{
    if (h->N > 46000) /* N^2 must fit an int for LAPACK */
        return 0;
    int N = (int)h->N, n = (int)h->n, one = 1, t = 1, lw = -1, info = 0;
    double q[3] = {0, 0, 0};
    if (LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, N, 1, N, h->A, N, h->tau, q, -1) != 0 ||
        LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'R', 'N', n, N, 1, N, h->A, N, h->tau, h->CP, n,
                            q + 1, -1) != 0)
        return 0;
    dlaqr0_(&t, &t, &N, &one, &N, h->A, &N, h->wr, h->wi, &one, &n, h->CP, &n, q + 2, &lw,
            &info);
    if (info != 0)
        return 0;
    return (size_t)fmax(fmax(q[0], q[1]), fmax(q[2], 3.0 * N)) + 1;
}

vo_hmodal *vo_hmodal_create(size_t n)
{
    vo_hmodal *h = calloc(1, sizeof *h);
    if (!h || n == 0) {
        free(h);
        return NULL;
    }
    size_t N = 2 * n, nn = n * n;
    h->n = n;
    h->N = N;
    h->Ks = malloc(nn * sizeof(double));
    h->Ms = malloc(nn * sizeof(double));
    h->Cs = malloc(nn * sizeof(double));
    h->L = malloc(nn * sizeof(double));
    h->Kt = malloc(nn * sizeof(double));
    h->Ct = malloc(nn * sizeof(double));
    h->A = malloc(N * N * sizeof(double));
    h->VR = malloc(N * N * sizeof(double));
    h->wr = malloc(N * sizeof(double));
    h->wi = malloc(N * sizeof(double));
    h->tau = malloc(N * sizeof(double));
    h->bal = malloc(N * sizeof(double));
    h->P = malloc(n * 2 * N * sizeof(double));
    h->CP = malloc(n * 2 * N * sizeof(double));
    h->U = malloc(n * 2 * N * sizeof(double));
    h->lam = malloc(N * sizeof *h->lam);
    h->a = malloc(N * sizeof *h->a);
    h->pair = malloc(N * sizeof *h->pair);
    h->g = malloc(n * sizeof(double));
    h->W = malloc(2 * N * 2 * sizeof(double));
    h->Y = malloc(n * 2 * sizeof(double));
    h->Z = malloc(nn * sizeof *h->Z);
    h->Xd = malloc(n * sizeof *h->Xd);
    h->ipiv = malloc(n * sizeof *h->ipiv);
    h->Wb = malloc(2 * N * 2 * BLOCK * sizeof(double));
    h->Yb = malloc(n * 2 * BLOCK * sizeof(double));
    if (!h->Ks || !h->Ms || !h->Cs || !h->L || !h->Kt || !h->Ct || !h->A || !h->VR || !h->wr ||
        !h->wi || !h->tau || !h->bal || !h->P || !h->CP || !h->U || !h->lam || !h->a ||
        !h->pair || !h->g || !h->W || !h->Y || !h->Z || !h->Xd || !h->ipiv || !h->Wb || !h->Yb ||
        !(h->lwork = schur_workspace(h)) || !(h->work = malloc(h->lwork * sizeof(double))))
        goto fail;
    return h;
fail:
    vo_hmodal_free(h);
    return NULL;
}

void vo_hmodal_free(vo_hmodal *h)
{
    if (!h)
        return;
    free(h->Ks);
    free(h->Ms);
    free(h->Cs);
    free(h->L);
    free(h->Kt);
    free(h->Ct);
    free(h->A);
    free(h->VR);
    free(h->wr);
    free(h->wi);
    free(h->tau);
    free(h->bal);
    free(h->work);
    free(h->P);
    free(h->CP);
    free(h->U);
    free(h->lam);
    free(h->a);
    free(h->pair);
    free(h->g);
    free(h->W);
    free(h->Y);
    free(h->Z);
    free(h->Xd);
    free(h->ipiv);
    free(h->Wb);
    free(h->Yb);
    free(h);
}

void vo_hmodal_new_sweep(vo_hmodal *h, const double *F0, double om0, double om1)
{
    h->state = 0;
    h->F0 = F0;
    h->om_check[0] = om0;
    h->om_check[1] = 0.5 * (om0 + om1);
    h->om_check[2] = om1;
    h->grid = NULL;
    h->ngrid = h->next = h->bn = 0;
}

void vo_hmodal_expect(vo_hmodal *h, const double *freq_hz, size_t np)
{
    h->grid = freq_hz;
    h->ngrid = np;
    h->next = h->bn = 0;
}

/* X := L^-1 X L^-T, both triangles (dsygst fills the lower one). */
static int congruence(vo_hmodal *h, double *X, const double *src)
{
    size_t n = h->n;
    memcpy(X, src, n * n * sizeof(double));
    if (LAPACKE_dsygst_work(LAPACK_COL_MAJOR, 1, 'L', (lapack_int)n, X, (lapack_int)n, h->L,
                            (lapack_int)n) != 0)
        return 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++)
            X[i * n + j] = X[j * n + i];
    return 1;
}

static double norm1(const double *X, size_t n)
{
    double best = 0;
    for (size_t j = 0; j < n; j++) {
        double c = 0;
        for (size_t i = 0; i < n; i++)
            c += fabs(X[j * n + i]);
        best = fmax(best, c);
    }
    return best;
}

static double dot(const double *x, const double *y, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += x[i] * y[i];
    return s;
}

/* The real Schur form A = Q T Q^T of the balanced first-order matrix in A, and Zt = the top
 * n rows of Q in CP (n x N). dgeev's steps (dgebal, dgehrd, dorghr, dhseqr) except that
 * only the rows of Q that the displacements need are formed and rotated: the top half of
 * every eigenvector is all the superposition uses, and Q's bottom half is half the work
 * of the QR sweeps' accumulation. Scaling only (no permutation), so the top rows stay on
 * top; the scale factors are left in bal. */
static int schur_top(vo_hmodal *h)
{
    int N = (int)h->N, n = (int)h->n, t = 1, lw = (int)h->lwork, info = 0;
    lapack_int ilo = 1, ihi = N;
    double *A = h->A, *Zt = h->CP;
    if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', N, A, N, &ilo, &ihi, h->bal) != 0 ||
        LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, N, ilo, ihi, A, N, h->tau, h->work, lw) != 0)
        return 0;
    memset(Zt, 0, h->n * h->N * sizeof(double));
    for (size_t i = 0; i < h->n; i++)
        Zt[i * h->n + i] = 1.0;
    if (LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'R', 'N', n, N, ilo, ihi, A, N, h->tau, Zt, n,
                            h->work, lw) != 0)
        return 0;
    for (size_t j = 0; j + 2 < h->N; j++) /* the reflectors below the subdiagonal, now used */
        memset(A + j * h->N + j + 2, 0, (h->N - j - 2) * sizeof(double));
    int lo = (int)ilo, hi = (int)ihi, one = 1;
    dlaqr0_(&t, &t, &N, &lo, &hi, A, &N, h->wr, h->wi, &one, &n, Zt, &n, h->work, &lw, &info);
    return info == 0;
}

/* The top halves of the eigenvectors, unbalanced, into U (n x N, dgeev's column layout):
 * Zt times T's eigenvectors (upper triangular: dtrevc puts a pair's real part on the
 * block's first row and its imaginary part on the second). */
static int eigvec_top(vo_hmodal *h)
{
    lapack_int N = (lapack_int)h->N, n = (lapack_int)h->n, m = 0;
    double dummy = 0;
    if (LAPACKE_dtrevc_work(LAPACK_COL_MAJOR, 'R', 'A', NULL, N, h->A, N, &dummy, 1, h->VR, N,
                            N, &m, h->work) != 0)
        return 0;
    memcpy(h->U, h->CP, h->n * h->N * sizeof(double));
    cblas_dtrmm(CblasColMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, n, N, 1.0,
                h->VR, N, h->U, n);
    for (size_t j = 0; j < h->N; j++)
        for (size_t i = 0; i < h->n; i++)
            h->U[j * h->n + i] *= h->bal[i];
    return 1;
}

/* Modes of the first-order form: eigenvalues with Im >= 0 and the tops p of their vectors
 * (each scaled to unit norm: the residues do not depend on the scale). */
static int decompose(vo_hmodal *h)
{
    size_t n = h->n, N = h->N;
    double *A = h->A;
    memset(A, 0, N * N * sizeof(double));
    for (size_t i = 0; i < n; i++)
        A[(n + i) * N + i] = 1.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            A[j * N + n + i] = -h->Kt[j * n + i];
            A[(n + j) * N + n + i] = -h->Ct[j * n + i];
        }
    if (!schur_top(h) || !eigvec_top(h))
        return 0;
    size_t nm = 0;
    for (size_t j = 0; j < N; j++) {
        int pr = h->wi[j] != 0;
        if (pr && (h->wi[j] < 0 || j + 1 >= N))
            return 0; /* the Schur form puts the Im > 0 member first; anything else is not expected */
        double *re = h->P + nm * n, *im = h->P + (N + nm) * n;
        memcpy(re, h->U + j * n, n * sizeof(double));
        if (pr)
            memcpy(im, h->U + (j + 1) * n, n * sizeof(double));
        else
            memset(im, 0, n * sizeof(double));
        double nrm = sqrt(dot(re, re, n) + dot(im, im, n));
        if (!(nrm > 0))
            return 0;
        for (size_t i = 0; i < n; i++) {
            re[i] /= nrm;
            im[i] /= nrm;
        }
        h->lam[nm] = h->wr[j] + I * h->wi[j];
        h->pair[nm] = pr;
        nm++;
        j += (size_t)pr;
    }
    h->nm = nm;
    return 1;
}

/* p_k^T B p_j (non-conjugate) for the complex columns of P (B = I) or of CP (B = Ct). */
static double complex bilinear(const vo_hmodal *h, const double *Q, size_t k, size_t j)
{
    size_t n = h->n, N = h->N;
    const double *pkr = h->P + k * n, *pki = h->P + (N + k) * n;
    const double *qjr = Q + j * n, *qji = Q + (N + j) * n;
    return dot(pkr, qjr, n) - dot(pki, qji, n) + I * (dot(pkr, qji, n) + dot(pki, qjr, n));
}

/* a_j = 2 lambda_j p^T p + p^T Ct p, and the refusals of the file comment. */
static int residue_scales(vo_hmodal *h)
{
    size_t n = h->n, N = h->N, nm = h->nm;
    /* CP = Ct [Pr | Pi] (the imaginary half starts at column N) */
    for (size_t half = 0; half < 2; half++)
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nm, (int)n, 1.0,
                    h->Ct, (int)n, h->P + half * N * n, (int)n, 0.0, h->CP + half * N * n,
                    (int)n);
    double nc = norm1(h->Ct, n);
    for (size_t j = 0; j < nm; j++) {
        double complex l = h->lam[j];
        h->a[j] = 2 * l * bilinear(h, h->P, j, j) + bilinear(h, h->CP, j, j);
        double pp = dot(h->P + j * n, h->P + j * n, n) +
                    dot(h->P + (N + j) * n, h->P + (N + j) * n, n);
        if (!(cabs(h->a[j]) >= DEFECT_MIN * pp * (2 * cabs(l) + nc)))
            return 0;
    }
    for (size_t j = 0; j < nm; j++)
        for (size_t k = j + 1; k < nm; k++) {
            double complex lj = h->lam[j], lk = h->lam[k];
            if (!(cabs(lj - lk) <= CLUSTER_RTOL * cabs(lj)))
                continue;
            /* x_k^T ((l_j + l_k) M + C) x_j = 0 for distinct eigenvalues; needed here too */
            double complex b = (lj + lk) * bilinear(h, h->P, k, j) + bilinear(h, h->CP, k, j);
            if (!(cabs(b) <= 1e-8 * sqrt(cabs(h->a[j]) * cabs(h->a[k]))))
                return 0;
        }
    return 1;
}

/* The eigen-part for s: reused when s is bitwise the system it was made for. */
static int plan_system(vo_hmodal *h, const vibopt_system *s)
{
    size_t n = h->n, nb = n * n * sizeof(double);
    if (h->eig_ok && memcmp(h->Ks, s->K, nb) == 0 && memcmp(h->Ms, s->M, nb) == 0 &&
        memcmp(h->Cs, s->C, nb) == 0)
        return 1;
    h->eig_ok = 0;
    for (size_t i = 0; i < n * n; i++)
        if (s->Kh[i] != 0)
            return 0;
    memcpy(h->L, s->M, nb);
    if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, h->L, (lapack_int)n) != 0 ||
        !congruence(h, h->Kt, s->K) || !congruence(h, h->Ct, s->C) || !decompose(h) ||
        !residue_scales(h))
        return 0;
    memcpy(h->Ks, s->K, nb);
    memcpy(h->Ms, s->M, nb);
    memcpy(h->Cs, s->C, nb);
    h->eig_ok = 1;
    return 1;
}

/* U = L^-T [p_j c_j], c_j = p_j^T g / a_j, g = L^-1 F0. */
static int plan_load(vo_hmodal *h)
{
    size_t n = h->n, N = h->N;
    memcpy(h->g, h->F0, n * sizeof(double));
    cblas_dtrsv(CblasColMajor, CblasLower, CblasNoTrans, CblasNonUnit, (int)n, h->L, (int)n,
                h->g, 1);
    for (size_t j = 0; j < h->nm; j++) {
        const double *pr = h->P + j * n, *pi = h->P + (N + j) * n;
        double complex c = (dot(pr, h->g, n) + I * dot(pi, h->g, n)) / h->a[j];
        double cr = creal(c), ci = cimag(c);
        double *ur = h->U + j * n, *ui = h->U + (h->nm + j) * n;
        for (size_t i = 0; i < n; i++) {
            ur[i] = pr[i] * cr - pi[i] * ci;
            ui[i] = pr[i] * ci + pi[i] * cr;
        }
    }
    return LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'L', 'T', 'N', (lapack_int)n,
                               (lapack_int)(2 * h->nm), h->L, (lapack_int)n, h->U,
                               (lapack_int)n) == 0;
}

/* The two columns of W for om (the second at w + ld); 0 when om is at an undamped
 * resonance. */
static int weights(const vo_hmodal *h, double om, double *w, size_t ld)
{
    size_t nm = h->nm;
    double complex s = I * om;
    for (size_t j = 0; j < nm; j++) {
        double complex l = h->lam[j], d = s - l;
        if (!(cabs(d) > RESONANCE_RTOL * cabs(l)))
            return 0;
        double complex al = 1 / d, be = h->pair[j] ? 1 / (s - conj(l)) : 0;
        double complex sum = al + be, dif = al - be;
        /* [Ur | Ui] W = [Re X | Im X]: Re X = Ur Re(sum) - Ui Im(dif), Im X = Ur Im(sum) + Ui Re(dif) */
        w[j] = creal(sum);
        w[nm + j] = -cimag(dif);
        w[ld + j] = cimag(sum);
        w[ld + nm + j] = creal(dif);
    }
    return 1;
}

/* The superposition at om, unscaled; 0 when om is at an undamped resonance. */
static int superpose(vo_hmodal *h, double om, double complex *X)
{
    size_t n = h->n, nm = h->nm;
    if (!weights(h, om, h->W, 2 * nm))
        return 0;
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, 2, (int)(2 * nm), 1.0, h->U,
                (int)n, h->W, (int)(2 * nm), 0.0, h->Y, (int)n);
    for (size_t i = 0; i < n; i++)
        X[i] = h->Y[i] + I * h->Y[n + i];
    return 1;
}

/* Yb: the superposition at the expected grid points b0 .. b0 + BLOCK - 1 (or to the end),
 * one product for all of them; a point at a resonance gets a zero column and ok 0. */
static void superpose_block(vo_hmodal *h, size_t b0)
{
    size_t n = h->n, ld = 2 * h->nm, bn = h->ngrid - b0 < BLOCK ? h->ngrid - b0 : BLOCK;
    for (size_t k = 0; k < bn; k++) {
        double *w = h->Wb + 2 * k * ld;
        h->ok[k] = (unsigned char)weights(h, 2 * VO_PI * h->grid[b0 + k], w, ld);
        if (!h->ok[k])
            memset(w, 0, 2 * ld * sizeof(double));
    }
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)(2 * bn), (int)ld, 1.0,
                h->U, (int)n, h->Wb, (int)ld, 0.0, h->Yb, (int)n);
    h->b0 = b0;
    h->bn = bn;
}

/* The superposition at om from the block of expected points, when om is the next one
 * expected: 1 written, 0 at a resonance, -1 when om is not the next grid point. */
static int from_block(vo_hmodal *h, double om, double complex *X)
{
    if (!h->grid || h->next >= h->ngrid || om != 2 * VO_PI * h->grid[h->next])
        return -1;
    size_t i = h->next++;
    if (!(h->bn && i >= h->b0 && i < h->b0 + h->bn))
        superpose_block(h, i);
    size_t k = i - h->b0, n = h->n;
    if (!h->ok[k])
        return 0;
    const double *re = h->Yb + 2 * k * n, *im = re + n;
    for (size_t r = 0; r < n; r++)
        X[r] = re[r] + I * im[r];
    return 1;
}

/* The superposition against a direct LU at om: 1 when they agree, 0 when not, -1 when om
 * is at a resonance (no verdict there). */
static int check_at(vo_hmodal *h, const vibopt_system *s, double om)
{
    size_t n = h->n;
    for (size_t i = 0; i < n * n; i++)
        h->Z[i] = s->K[i] - om * om * s->M[i] + I * om * s->C[i];
    for (size_t i = 0; i < n; i++)
        h->Xd[i] = h->F0[i];
    double complex *X = (double complex *)h->A; /* free after decompose */
    if (LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, h->Z, (lapack_int)n, h->ipiv,
                           h->Xd, (lapack_int)n) != 0 ||
        !superpose(h, om, X))
        return -1;
    double err = 0, big = 0;
    for (size_t i = 0; i < n; i++) {
        err = fmax(err, cabs(X[i] - h->Xd[i]));
        big = fmax(big, cabs(h->Xd[i]));
    }
    return err <= CHECK_RTOL * big;
}

static int check(vo_hmodal *h, const vibopt_system *s)
{
    int verdicts = 0;
    for (int k = 0; k < 3; k++) {
        int c = check_at(h, s, h->om_check[k]);
        if (c == 0)
            return 0;
        verdicts += c > 0;
    }
    return verdicts > 0;
}

int vo_hmodal_point(vo_hmodal *h, const vibopt_system *s, double om, double scale,
                    double complex *X)
{
    if (h->state == 0)
        h->state = (h->F0 && s->n == h->n && plan_system(h, s) && plan_load(h) && check(h, s))
                   ? 1 : -1;
    if (h->state != 1)
        return 0;
    int got = from_block(h, om, X);
    if (got < 0)
        got = superpose(h, om, X);
    if (!got)
        return 0;
    for (size_t i = 0; i < h->n; i++)
        X[i] *= scale;
    return 1;
}
