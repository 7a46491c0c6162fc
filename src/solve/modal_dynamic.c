/* solve/modal_dynamic.c: each mode at its own frequency-consistent storage rates (contract
 * 6.4): f_r = r-th eigenfrequency of (K'(f_r), M), solved by a safeguarded secant method.
 *
 * Two paths compute the same fixed points. The fast one works in the basis of the static
 * modes P0 (P0^T M P0 = I, P0^T K P0 = diag w0^2), where K'(f) is the small matrix
 * A(f) = diag(w0^2) + G D(f) G^T, G = P0^T V, and moves one vector per mode: each step a
 * Rayleigh-quotient (shift-and-invert) step on A(x) instead of a full eigen-solve, then the
 * mode's Rayleigh-quotient model for the next x. The converged pair is certified to be the
 * r-th of A(x) by Sylvester's law of inertia (LDL^T counts just below and above it, with a
 * margin of VO_MODAL_DYN_GAP that a near-degenerate pair fails). The reference path (every
 * step a full eigen-solve of the Cholesky-reduced problem) runs whenever a mode does not
 * certify, two modes are degenerate, or a static mode has no frequency. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "solve/modal_dynamic.h"
#include "solve/jacobi.h"
#include "solve/modal_impl.h"
#include "solve/assemble_impl.h"

#define TRY(x)                                                                            \
    do {                                                                                  \
        vibopt_status try_st_ = (x);                                                      \
        if (try_st_ != VIBOPT_OK)                                                         \
            return try_st_;                                                               \
    } while (0)

/* One dynamic mount axis: its deflection row v (q -> local deflection, at most 12 nonzero
 * entries: the two ends' blocks), its rate k and its form. */
typedef struct dyn_axis {
    size_t mount;
    int axis;
    size_t idx[12];
    double val[12];
    size_t cnt;
    double k;
} dyn_axis;

struct vo_modal_dyn {
    size_t n, nj;          /* DOFs, dynamic axes of the current design */
    size_t cap;            /* most dynamic axes a design can have (count_axes) */
    lapack_int ln;
    dyn_axis *ax;          /* nj */
    double *L;             /* Cholesky factor of M (lower, column-major) */
    double *A0;            /* L^-1 K L^-T on the static rates */
    double *H;             /* n x nj: L^-1 v_j */
    double *A, *ev;        /* solves of A(f) = A0 + H D(f) H^T: vectors and values */
    double *Y;             /* n x n: column r = the converged mode r's reduced vector */
    double *Yp, *evp;      /* the previous mode's converged solve (a degenerate pair) */
    double *c;             /* nj: (h_j^T y)^2 of the current vector */
    double *work;
    lapack_int *iwork, lwork, liwork;
    vibopt_system *sys;    /* K' of frequency-independent rates */
    /* the fast path, in the static modes' basis (file comment) */
    double *P0, *lam0;     /* n x n, n: the static modes and their w^2 */
    double *G;             /* n x nj: column j = P0^T v_j */
    double *dkc;           /* nj: rate change of a frequency-independent axis (else 0) */
    size_t *var, nvar;     /* the frequency-dependent axes */
    double *dkv;           /* nvar: their rate changes at the last x formed */
    double *Ac;            /* n x n: diag(lam0) + the independent axes' G D G^T */
    double *Ap, *Gp;       /* n x n, n x nvar: Ac and the dependent axes' G in mode r's order */
    double *At, *F, *W;    /* n x n: A(x) in that order; L and L D of an LDL^T of A(x) - s I */
    double *dp;            /* 2n: its D and 1 / D */
    double *Z, *wz;        /* n x n, n: mode r's converged z and w^2 */
    double *z, *u, *tmp;   /* n: the current vector, the solve's, scratch */
    size_t *pm;            /* n: mode r's order (set_order) */
    double anorm;          /* a bound on ||A(x)||_2: ||Ac||_F + sum |dk_k| ||g_k||^2 */
    double acf, *gn2;      /* ||Ac||_F, nvar: ||g_k||^2 */
    int exact;             /* 1: the reference path only (vo_modal_dyn_set_exact) */
    size_t fallbacks;      /* runs the reference path took since create */
    char errmsg[VO_ERRMSG_MAX];
};

/* The most dynamic axes a design of p can have: a mount's axis is one when the mount has a
 * form there or a catalogue part it may take has, on the part or on the part's attachment
 * (the optimiser's catalogue stage). */
static size_t count_axes(const vibopt_problem *p)
{
    size_t nj = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++) {
            int dyn = vo_attach_axis_dynamic(&p->mounts[i], a);
            for (size_t q = 0; p->design.present && q < p->design.nparts; q++)
                dyn |= p->design.parts[q].dyn[a].kind != VO_DYN_NONE ||
                       (p->design.parts[q].att.present &&
                        p->design.parts[q].att.dyn[a].kind != VO_DYN_NONE);
            nj += dyn ? 1u : 0u;
        }
    return nj;
}

/* dsyevd's work sizes once, so that a run allocates nothing. */
static int plan_work(vo_modal_dyn *d)
{
    double q;
    lapack_int iq;
    if (LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'L', d->ln, d->A, d->ln, d->ev, &q, -1, &iq,
                            -1) != 0)
        return 0;
    d->lwork = (lapack_int)q;
    d->liwork = iq;
    d->work = malloc((size_t)(d->lwork > 0 ? d->lwork : 1) * sizeof(double));
    d->iwork = malloc((size_t)(d->liwork > 0 ? d->liwork : 1) * sizeof(lapack_int));
    return d->work && d->iwork;
}

vo_modal_dyn *vo_modal_dyn_create(const vibopt_problem *p, const vibopt_system *s)
{
    vo_modal_dyn *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    size_t n = s->n, nn = n ? n * n : 1, n1 = n ? n : 1;
    d->n = n;
    d->ln = (lapack_int)n;
    d->nj = d->cap = count_axes(p);
    size_t nj1 = d->cap ? d->cap : 1;
    d->ax = calloc(nj1, sizeof *d->ax);
    d->L = malloc(nn * sizeof(double));
    d->A0 = malloc(nn * sizeof(double));
    d->A = malloc(nn * sizeof(double));
    d->Y = malloc(nn * sizeof(double));
    d->Yp = malloc(nn * sizeof(double));
    d->H = malloc(n * nj1 * sizeof(double));
    d->ev = malloc(n1 * sizeof(double));
    d->evp = malloc(n1 * sizeof(double));
    d->c = malloc(nj1 * sizeof(double));
    d->sys = vibopt_system_create(p);
    d->P0 = malloc(nn * sizeof(double));
    d->lam0 = malloc(n1 * sizeof(double));
    d->G = malloc(n * nj1 * sizeof(double));
    d->dkc = malloc(nj1 * sizeof(double));
    d->var = malloc(nj1 * sizeof(size_t));
    d->dkv = malloc(nj1 * sizeof(double));
    d->Ac = malloc(nn * sizeof(double));
    d->At = malloc(nn * sizeof(double));
    d->W = malloc(nn * sizeof(double));
    d->gn2 = malloc(nj1 * sizeof(double));
    d->dp = malloc(2 * n1 * sizeof(double));
    d->Ap = malloc(nn * sizeof(double));
    d->Gp = malloc(n * nj1 * sizeof(double));
    d->F = malloc(nn * sizeof(double));
    d->Z = malloc(nn * sizeof(double));
    d->wz = malloc(n1 * sizeof(double));
    d->z = malloc(n1 * sizeof(double));
    d->u = malloc(n1 * sizeof(double));
    d->tmp = malloc(n1 * sizeof(double));
    d->pm = malloc(n1 * sizeof(size_t));
    if (!d->ax || !d->L || !d->A0 || !d->A || !d->Y || !d->Yp || !d->H || !d->ev || !d->evp ||
        !d->c || !d->sys || !plan_work(d) || !d->P0 || !d->lam0 || !d->G || !d->dkc ||
        !d->var || !d->dkv || !d->Ac || !d->At || !d->F || !d->Z || !d->wz || !d->z || !d->u ||
        !d->tmp || !d->pm || !d->Ap || !d->Gp ||
        !d->W || !d->dp || !d->gn2)
        goto fail;
    memcpy(d->L, s->M, n * n * sizeof(double));
    memcpy(d->sys->M, s->M, n * n * sizeof(double));
    if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', d->ln, d->L, d->ln) != 0)
        goto fail;
    return d;
fail:
    vo_modal_dyn_free(d);
    return NULL;
}

void vo_modal_dyn_free(vo_modal_dyn *d)
{
    if (!d)
        return;
    free(d->ax);
    free(d->L);
    free(d->A0);
    free(d->A);
    free(d->Y);
    free(d->Yp);
    free(d->H);
    free(d->ev);
    free(d->evp);
    free(d->c);
    free(d->work);
    free(d->iwork);
    vibopt_system_free(d->sys);
    double *fast[] = {d->P0, d->lam0, d->G, d->dkc, d->dkv, d->Ac, d->At, d->F, d->Z, d->wz,
                      d->z, d->u, d->tmp, d->Ap, d->Gp, d->W, d->dp, d->gn2};
    for (size_t i = 0; i < sizeof fast / sizeof fast[0]; i++)
        free(fast[i]);
    free(d->var);
    free(d->pm);
    free(d);
}

void vo_modal_dyn_set_exact(vo_modal_dyn *d, int exact) { d->exact = exact != 0; }

size_t vo_modal_dyn_fallbacks(const vo_modal_dyn *d) { return d->fallbacks; }

const char *vo_modal_dyn_errmsg(const vo_modal_dyn *d) { return d ? d->errmsg : "no workspace"; }

/* The dynamic axes of p's current design: rows v_j and rates k_t (p is the problem s was
 * assembled from: at an operating point its linearised view). */
static vibopt_status plan_rows(vo_modal_dyn *d, const vibopt_problem *p)
{
    size_t j = 0;
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double Gb[18], Gt[18];
        /* the rates k_t below must be those s was assembled with: at an operating point the
         * linearised view's tangents, never a curve's nominal k */
        if (m->nonlinear && p->operating_point != VO_NONE)
            return VO_ERR(d, VIBOPT_EARG, "dynamic rates at an operating point: mount %s has "
                          "a curve; the modes need the operating point's linearised view",
                          m->name);
        vo_mount_map(p, m, Gb, Gt, NULL);
        for (int a = 0; a < 3; a++) {
            if (!vo_attach_axis_dynamic(m, a))
                continue;
            if (j >= d->cap)
                return VO_ERR(d, VIBOPT_EARG, "the design has more dynamic axes than planned");
            dyn_axis *x = &d->ax[j];
            x->mount = i;
            x->axis = a;
            x->k = m->k[a];
            x->cnt = 0;
            for (size_t c = 0; c < 6; c++) {
                x->idx[x->cnt] = 6 * m->body + c;
                x->val[x->cnt++] = Gb[6 * a + (int)c];
                if (m->to != VO_GROUND) {
                    x->idx[x->cnt] = 6 * m->to + c;
                    x->val[x->cnt++] = Gt[6 * a + (int)c];
                }
            }
            j++;
        }
    }
    d->nj = j; /* this design's (a catalogue part may bring fewer than planned) */
    return VIBOPT_OK;
}

/* The reference path's reduced problem: H = L^-1 V and A0 = L^-1 K L^-T. */
static vibopt_status plan_reduced(vo_modal_dyn *d, const vibopt_system *s)
{
    size_t n = d->n;
    memset(d->H, 0, n * (d->nj ? d->nj : 1) * sizeof(double));
    for (size_t j = 0; j < d->nj; j++)
        for (size_t c = 0; c < d->ax[j].cnt; c++)
            d->H[j * n + d->ax[j].idx[c]] += d->ax[j].val[c];
    lapack_int info = d->nj ? LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'L', 'N', 'N', d->ln,
                                                  (lapack_int)d->nj, d->L, d->ln, d->H, d->ln)
                            : 0;
    memcpy(d->A0, s->K, n * n * sizeof(double));
    if (info == 0)
        info = LAPACKE_dsygst_work(LAPACK_COL_MAJOR, 1, 'L', d->ln, d->A0, d->ln, d->L, d->ln);
    if (info != 0)
        return VO_ERR(d, VIBOPT_ENUMERIC, "dynamic rates: reduction failed (LAPACK info %d)",
                      (int)info);
    return VIBOPT_OK;
}

/* The change of axis j's rate from static to storage at f: k_t (Re g(f) - 1). */
static double rate_change(const vo_modal_dyn *d, const vibopt_problem *p, size_t j, double f)
{
    const dyn_axis *x = &d->ax[j];
    const vo_mount *m = &p->mounts[x->mount];
    if (m->att.present) {   /* the series pair's storage rate less the static one in K */
        double ke[3];
        return vo_attach_storage(m, x->axis, f) - vo_attach_static_rates(m, ke)[x->axis];
    }
    double re, im;
    vo_dyn_g(&m->dyn[x->axis], f, &re, &im);
    return x->k * (re - 1);
}

static double hz(double w2) { return sqrt(w2 > 0 ? w2 : 0) / (2 * VO_PI); }

/* Every eigenpair of (K'(f), M) in the reduced form A(f) y = w^2 y: d->ev, d->A; then the
 * energy fractions c_j = (h_j^T y_r)^2 of mode r's vector. */
/* d->A = A(f), the lower triangle (what dsyevd reads) and, when mirror, the upper one too
 * (what the small-matrix Jacobi reads). */
static void form_at(vo_modal_dyn *d, const vibopt_problem *p, double f, int mirror)
{
    size_t n = d->n;
    memcpy(d->A, d->A0, n * n * sizeof(double));
    for (size_t j = 0; j < d->nj; j++) {
        double dk = rate_change(d, p, j, f);
        const double *h = d->H + j * n;
        if (dk == 0)
            continue;
        for (size_t c = 0; c < n; c++)
            for (size_t i = c; i < n; i++)
                d->A[c * n + i] += dk * h[i] * h[c];
    }
    for (size_t c = 0; mirror && c < n; c++)
        for (size_t i = c + 1; i < n; i++)
            d->A[i * n + c] = d->A[c * n + i];
}

static vibopt_status solve_at(vo_modal_dyn *d, const vibopt_problem *p, size_t r, double f)
{
    size_t n = d->n;
    lapack_int info = 0;
    /* up to 12 DOFs the modal module's Jacobi path (LAPACK's call overhead dominates there);
     * LAPACK when it declines */
    form_at(d, p, f, n <= VO_JACOBI_MAX);
    if (n > VO_JACOBI_MAX || vo_jacobi_eigen(n, d->A, d->ev) != 0) {
        form_at(d, p, f, 0);
        info = LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'L', d->ln, d->A, d->ln, d->ev,
                                   d->work, d->lwork, d->iwork, d->liwork);
    }
    if (info != 0 || !isfinite(d->ev[r]))
        return VO_ERR(d, VIBOPT_ENUMERIC, "mode %zu: eigen-solve at %.6g Hz failed (LAPACK "
                      "info %d)", r + 1, f, (int)info);
    const double *y = d->A + r * n;
    for (size_t j = 0; j < d->nj; j++) {
        double s = 0;
        for (size_t i = 0; i < n; i++)
            s += d->H[j * n + i] * y[i];
        d->c[j] = s * s;
    }
    return VIBOPT_OK;
}

static int converged(double x, double fx)
{
    return fabs(fx - x) <= VO_MODAL_DYN_RTOL * fmax(fabs(x), 1e-300);
}

/* The scalar model of a mode about a solve whose vector has the energy fractions d->c and
 * whose eigenvalue is base + sum_j dk_j c_j: the Rayleigh quotient of that vector,
 * w^2(f) = base + sum_j dk_j(f) c_j, whose error is second order in the change of the
 * vector. Its own fixed point f = hz(w^2(f)) by the secant method from x0; returns the
 * last iterate (a proposal: the caller checks it by an exact solve). */
static double model_root(const vo_modal_dyn *d, const vibopt_problem *p, double base, double x0)
{
    double a = x0, fa = 0, b = 0, fb;
    double w2 = base;
    for (size_t j = 0; j < d->nj; j++)
        w2 += rate_change(d, p, j, a) * d->c[j];
    fa = hz(w2) - a;
    b = a + fa;
    for (int it = 0; it < 60; it++) {
        w2 = base;
        for (size_t j = 0; j < d->nj; j++)
            w2 += rate_change(d, p, j, b) * d->c[j];
        fb = hz(w2) - b;
        if (fabs(fb) <= 1e-15 * b || fb == fa)
            break;
        double nb = b - fb * (b - a) / (fb - fa);
        if (!(isfinite(nb) && nb > 0))
            break;
        a = b;
        fa = fb;
        b = nb;
    }
    return b;
}

/* base of the model about the last solve at x (mode r): its eigenvalue less the rate
 * changes it already holds */
static double solve_base(const vo_modal_dyn *d, const vibopt_problem *p, size_t r, double x)
{
    double base = d->ev[r];
    for (size_t j = 0; j < d->nj; j++)
        base -= rate_change(d, p, j, x) * d->c[j];
    return base;
}

/* The first proposal of mode r: the model of its static-rate vector phi_r (c_j = (v_j^T
 * phi_r)^2, the static solve holding no rate change), with no solve at all. */
static double static_proposal(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_modes *st,
                              size_t r)
{
    const double *phi = st->phi + r * d->n;
    for (size_t j = 0; j < d->nj; j++) {
        const dyn_axis *x = &d->ax[j];
        double s = 0;
        for (size_t c = 0; c < x->cnt; c++)
            s += x->val[c] * phi[x->idx[c]];
        d->c[j] = s * s;
    }
    if (st->freq_hz[r] == 0)
        return 0;
    return model_root(d, p, st->omega2[r], st->freq_hz[r]);
}

/* Mode r's fixed point from the proposal x. Each step solves (K'(x), M) exactly and moves to
 * the root of the mode's Rayleigh-quotient model there (quadratic convergence: the model's
 * error is the square of the vector's change); when a step does not halve the residual
 * |F(x) - x|, the secant through the last two exact points is taken instead. On success
 * d->A, d->ev hold the converged solve and *out its frequency. */
static vibopt_status fixed_point(vo_modal_dyn *d, const vibopt_problem *p, size_t r, double x,
                                 double *out)
{
    double xp = 0, hp = 0;
    int have_prev = 0;
    for (int it = 0; it < VO_MODAL_DYN_MAXIT; it++) {
        TRY(solve_at(d, p, r, x));
        double F = hz(d->ev[r]), h = F - x;
        if (converged(x, F) || (x == 0 && F == 0)) {
            *out = F;
            return VIBOPT_OK;
        }
        double next = model_root(d, p, solve_base(d, p, r, x), x);
        if (have_prev && !(fabs(h) <= 0.5 * fabs(hp)) && h != hp) {
            double xs = x - h * (x - xp) / (h - hp);
            next = (isfinite(xs) && xs > 0) ? xs : F;
        }
        if (!(isfinite(next) && next >= 0))
            next = F;
        xp = x;
        hp = h;
        have_prev = 1;
        x = next;
    }
    return VO_ERR(d, VIBOPT_ENUMERIC,
                  "mode %zu: its frequency-consistent storage rates did not converge in %d "
                  "steps (last %.10g Hz)", r + 1, VO_MODAL_DYN_MAXIT, x);
}

/* K'(f) into d->sys->K: s->K plus each dynamic axis' rate change k (Re g(f) - 1) v v^T
 * (v v^T formed first, so that the matrix stays exactly symmetric). */
static void assemble_at(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_system *s,
                        double f)
{
    size_t n = d->n;
    double *K = d->sys->K;
    memcpy(K, s->K, n * n * sizeof(double));
    for (size_t j = 0; j < d->nj; j++) {
        const dyn_axis *x = &d->ax[j];
        double dk = rate_change(d, p, j, f);
        if (dk == 0)
            continue;
        for (size_t b = 0; b < x->cnt; b++)
            for (size_t a = 0; a < x->cnt; a++)
                K[x->idx[b] * n + x->idx[a]] += dk * (x->val[a] * x->val[b]);
    }
}

static int all_constant(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            if (vo_attach_axis_depends_on_f(&p->mounts[i], a))
                return 0;
    return 1;
}

/* 1 when every axis' storage ratio is 1 at every frequency (ratio 1 written, whatever the
 * loss): K'(f) = K, so the static-rate modes are the answer, to the last bit. */
static int storage_is_static(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++) {
            if (p->mounts[i].att.present && vo_attach_axis_dynamic(&p->mounts[i], a))
                return 0;
            if (!vo_dyn_storage_static(&p->mounts[i].dyn[a]))
                return 0;
        }
    return 1;
}

/* Every mode's fixed point; column r of d->Y gets its reduced vector (the previous mode's
 * solve when the two share a frequency: one basis for a degenerate pair, not two), then
 * phi = L^-T Y in one triangular solve, as the modal module does. */
static vibopt_status all_fixed_points(vo_modal_dyn *d, const vibopt_problem *p,
                                      vibopt_modes *res)
{
    size_t n = d->n;
    for (size_t r = 0; r < n; r++) {
        double f;
        TRY(fixed_point(d, p, r, static_proposal(d, p, res, r), &f));
        double w2 = d->ev[r];
        int reuse = r > 0 && fabs(w2 - res->omega2[r - 1]) <=
                                 VIBOPT_DEGENERATE_RTOL * fmax(fabs(w2), 1e-300);
        const double *Ysrc = reuse ? d->Yp : d->A, *evsrc = reuse ? d->evp : d->ev;
        res->omega2[r] = evsrc[r];
        res->freq_hz[r] = hz(evsrc[r]);
        memcpy(d->Y + r * n, Ysrc + r * n, n * sizeof(double));
        if (!reuse) {
            memcpy(d->Yp, d->A, n * n * sizeof(double));
            memcpy(d->evp, d->ev, n * sizeof(double));
        }
    }
    memcpy(res->phi, d->Y, n * n * sizeof(double));
    lapack_int info = LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'L', 'T', 'N', d->ln, d->ln, d->L,
                                          d->ln, res->phi, d->ln);
    if (info != 0)
        return VO_ERR(d, VIBOPT_ENUMERIC, "triangular solve failed (LAPACK info %d)", (int)info);
    return VIBOPT_OK;
}

/* ---- the fast path (file comment) ------------------------------------------------------ */

/* The small kernels below come twice: for one body (n = 6, the common case) with n a
 * constant, which with their loops unrolled loses the loop overhead that is most of their
 * cost at this size (about 2x fewer instructions), and for any n. */
#if defined(__GNUC__) && !defined(__clang__)
#define UNROLL _Pragma("GCC unroll 12")
#else
#define UNROLL   /* Clang: its own heuristics (the pragma warns where it does not apply) */
#endif

/* The static modes' basis: P0, lam0, G = P0^T V, the axes split by frequency dependence,
 * and Ac = diag(lam0) + sum over the frequency-independent axes of dk_j g_j g_j^T. */
static void plan_modal(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_modes *st)
{
    size_t n = d->n;
    memcpy(d->P0, st->phi, n * n * sizeof(double));
    memcpy(d->lam0, st->omega2, n * sizeof(double));
    memset(d->Ac, 0, n * n * sizeof(double));
    for (size_t i = 0; i < n; i++)
        d->Ac[i * n + i] = d->lam0[i];
    d->nvar = 0;
    for (size_t j = 0; j < d->nj; j++) {
        const dyn_axis *x = &d->ax[j];
        double *g = d->G + j * n;
        memset(g, 0, n * sizeof(double));
        for (size_t c = 0; c < x->cnt; c++) {
            const double v = x->val[c], *row = d->P0 + x->idx[c];
            for (size_t r = 0; r < n; r++)
                g[r] += v * row[r * n];
        }
        d->dkc[j] = 0;
        if (vo_attach_axis_depends_on_f(&p->mounts[x->mount], x->axis)) {
            double g2 = 0;
            for (size_t r = 0; r < n; r++)
                g2 += g[r] * g[r];
            d->gn2[d->nvar] = g2;
            d->var[d->nvar++] = j;
            continue;
        }
        double dk = d->dkc[j] = rate_change(d, p, j, 0);
        for (size_t c = 0; c < n; c++)
            for (size_t i = c; i < n; i++)
                d->Ac[c * n + i] += dk * (g[i] * g[c]);
    }
    double ss = 0, sd = 0;
    for (size_t c = 0; c < n; c++) {
        sd += d->Ac[c * n + c] * d->Ac[c * n + c];
        for (size_t i = c + 1; i < n; i++)
            ss += d->Ac[c * n + i] * d->Ac[c * n + i];
    }
    d->acf = sqrt(2 * ss + sd);
}

/* Mode r's own order of the basis, mode r last (d->pm: position -> static mode), so that in
 * the LDL^T below the pivot near zero (the shift sits at mode r's eigenvalue) comes last
 * and causes no growth: d->Ap and d->Gp are Ac and the dependent axes' G in that order. */
static void set_order(vo_modal_dyn *d, size_t r)
{
    size_t n = d->n;
    for (size_t k = 0; k + 1 < n; k++)
        d->pm[k] = k < r ? k : k + 1;
    d->pm[n - 1] = r;
    for (size_t c = 0; c < n; c++)
        for (size_t i = c; i < n; i++) {
            size_t a = d->pm[i], b = d->pm[c];
            d->Ap[c * n + i] = a >= b ? d->Ac[b * n + a] : d->Ac[a * n + b];
        }
    for (size_t k = 0; k < d->nvar; k++)
        for (size_t i = 0; i < n; i++)
            d->Gp[k * n + i] = d->G[d->var[k] * n + d->pm[i]];
}

/* d->At = A(x) in mode r's order (lower triangle), d->dkv the dependent axes' changes,
 * d->anorm the bound on its norm. */
static inline void form_n(vo_modal_dyn *d, const vibopt_problem *p, double x, const size_t n)
{
    memcpy(d->At, d->Ap, n * n * sizeof(double));
    d->anorm = d->acf;
    for (size_t k = 0; k < d->nvar; k++) {
        double dk = d->dkv[k] = rate_change(d, p, d->var[k], x);
        d->anorm += fabs(dk) * d->gn2[k];
        const double *g = d->Gp + k * n;
UNROLL
        for (size_t c = 0; c < n; c++) {
            double gc = dk * g[c];
UNROLL
            for (size_t i = c; i < n; i++)
                d->At[c * n + i] += gc * g[i];
        }
    }
}

static void form_fast(vo_modal_dyn *d, const vibopt_problem *p, double x)
{
    if (d->n == 6)
        form_n(d, p, x, 6);
    else if (d->n == 12)   /* two bodies (a link's rod, a subframe) */
        form_n(d, p, x, 12);
    else
        form_n(d, p, x, d->n);
}

/* LDL^T of A(x) - s I (mode r's order), by rows (Crout: each entry one dot product):
 * d->F[i n + k] = L_ik (k < i), d->W[i n + k] = L_ik D_k, d->dp = D, 1 / D. A pivot smaller than
 * floor in magnitude is set to +-floor (floor 0: an exact zero fails). *neg = the count of
 * negative pivots, which by Sylvester's law is the count of eigenvalues below s of the
 * matrix the factors represent, A(x) + E with ||E||_2 <= *err (the componentwise bound
 * |E| <= gamma_n |L||D||L^T|, whose entries Cauchy-Schwarz bounds by the largest diagonal
 * one). Returns 0, -1 on a zero or non-finite pivot. */
static inline int ldl_n(vo_modal_dyn *d, const size_t n, double s, double floor, size_t *neg,
                        double *err)
{
    double *L = d->F, *W = d->W, *D = d->dp, *Dinv = d->dp + n, worst = 0;
    *neg = 0;
UNROLL
    for (size_t i = 0; i < n; i++) {
        double *Li = L + i * n, *Wi = W + i * n;
UNROLL
        for (size_t j = 0; j < i; j++) {
            const double *Wj = W + j * n;
            double acc = d->At[j * n + i];
UNROLL
            for (size_t k = 0; k < j; k++)
                acc -= Li[k] * Wj[k];
            Wi[j] = acc;
            Li[j] = acc * Dinv[j];
        }
        double di = d->At[i * n + i] - s, row = 0;
UNROLL
        for (size_t k = 0; k < i; k++) {
            double t = Li[k] * Wi[k];
            di -= t;
            row += fabs(t);
        }
        if (!isfinite(di) || (di == 0 && floor == 0))
            return -1;
        if (fabs(di) < floor)
            di = di < 0 ? -floor : floor;
        D[i] = di;
        Dinv[i] = 1 / di;
        *neg += di < 0;
        row += fabs(di);
        worst = row > worst ? row : worst;
    }
    double nd = (double)n;
    *err = 2 * nd * nd * DBL_EPSILON * worst;
    return 0;
}

static int ldl_shifted(vo_modal_dyn *d, double s, double floor, size_t *neg, double *err)
{
    return d->n == 6    ? ldl_n(d, 6, s, floor, neg, err)
           : d->n == 12 ? ldl_n(d, 12, s, floor, neg, err)
                        : ldl_n(d, d->n, s, floor, neg, err);
}

/* d->u = (A(x) - s I)^-1 d->z from the factor of ldl_shifted. */
static inline void ldl_solve_n(vo_modal_dyn *d, const size_t n)
{
    const double *L = d->F;
    double *b = d->u;
UNROLL
    for (size_t i = 0; i < n; i++) {
        double acc = d->z[i];
UNROLL
        for (size_t k = 0; k < i; k++)
            acc -= L[i * n + k] * b[k];
        b[i] = acc;
    }
UNROLL
    for (size_t i = 0; i < n; i++)
        b[i] *= d->dp[n + i];   /* 1 / D_i */
UNROLL
    for (size_t k = n; k-- > 0;)
UNROLL
        for (size_t i = 0; i < k; i++)
            b[i] -= L[k * n + i] * b[k];
}

static void ldl_solve(vo_modal_dyn *d)
{
    if (d->n == 6)
        ldl_solve_n(d, 6);
    else if (d->n == 12)
        ldl_solve_n(d, 12);
    else
        ldl_solve_n(d, d->n);
}

/* rho = z^T A(x) z and ||A(x) z - rho z|| of the unit vector z, plus its rounding (the
 * product's error is at most gamma_n || |A| |z| || <= gamma_n ||A||_F). */
static inline double rayleigh_n(const vo_modal_dyn *d, const double *z, double *res,
                                const size_t n)
{
    const double *A = d->At;
    double rho = 0, rr = 0, *y = d->tmp;
    memset(y, 0, n * sizeof(double));
UNROLL
    for (size_t c = 0; c < n; c++) {
        double yc = A[c * n + c] * z[c], zc = z[c];
UNROLL
        for (size_t i = c + 1; i < n; i++) {
            yc += A[c * n + i] * z[i];
            y[i] += A[c * n + i] * zc;
        }
        y[c] += yc;
    }
UNROLL
    for (size_t i = 0; i < n; i++)
        rho += z[i] * y[i];
UNROLL
    for (size_t i = 0; i < n; i++) {
        double e = y[i] - rho * z[i];
        rr += e * e;
    }
    *res = sqrt(rr) + 2 * (double)(n + 2) * DBL_EPSILON * d->anorm;
    return rho;
}

static double rayleigh(const vo_modal_dyn *d, const double *z, double *res)
{
    return d->n == 6    ? rayleigh_n(d, z, res, 6)
           : d->n == 12 ? rayleigh_n(d, z, res, 12)
                        : rayleigh_n(d, z, res, d->n);
}

/* One shift-and-invert step on A(x) from d->z at the shift sigma; d->z normalised. */
static int rqi_step(vo_modal_dyn *d, double sigma)
{
    size_t n = d->n, neg;
    double err;
    if (ldl_shifted(d, sigma, DBL_EPSILON * d->anorm, &neg, &err) != 0)
        return -1;
    ldl_solve(d);
    double nu = 0;
    for (size_t i = 0; i < n; i++)
        nu += d->u[i] * d->u[i];
    nu = sqrt(nu);
    if (!(nu > 0 && isfinite(nu)))
        return -1;
    double inv = 1 / nu;
    for (size_t i = 0; i < n; i++)
        d->z[i] = d->u[i] * inv;
    return 0;
}

/* 1 when (rho, z) with residual res is certified the r-th eigenpair of A(x): exactly r
 * eigenvalues below rho - delta and r + 1 below rho + delta, delta = VO_MODAL_DYN_GAP rho,
 * the factors' error and the residual well inside delta. Then the other eigenvalues lie
 * beyond delta / 2 of rho, so |w_r^2 - rho| <= res^2 / (delta / 2), which must be far
 * below the tolerance. -1 when the pair is certified another index's (the vector went to a
 * neighbour), 0 when nothing is certified. */
static int certify(vo_modal_dyn *d, size_t r, double rho, double res)
{
    double delta = VO_MODAL_DYN_GAP * rho, elo, ehi;
    size_t nlo, nhi;
    if (!(rho > 0) || res > 0.25 * delta ||
        res * res > 0.5 * delta * 1e-3 * VO_MODAL_DYN_RTOL * rho)
        return 0;
    if (ldl_shifted(d, rho - delta, 0, &nlo, &elo) != 0 || elo > 0.25 * delta ||
        ldl_shifted(d, rho + delta, 0, &nhi, &ehi) != 0 || ehi > 0.25 * delta ||
        nhi != nlo + 1)
        return 0;
    return nlo == r ? 1 : -1;
}

/* d->z = the r-th eigenvector of A(x) by a full eigen-solve (the repair of a vector that
 * went to a neighbour); 0, or -1 when the solve fails. */
static int full_vector(vo_modal_dyn *d, size_t r)
{
    size_t n = d->n;
    lapack_int info = 0;
    for (int pass = 0; pass < 2; pass++) {   /* both triangles: Jacobi reads the upper */
        for (size_t c = 0; c < n; c++)
            for (size_t i = c; i < n; i++)
                d->A[c * n + i] = d->A[i * n + c] = d->At[c * n + i];
        if (pass == 0 && n <= VO_JACOBI_MAX && vo_jacobi_eigen(n, d->A, d->ev) == 0)
            break;
        if (pass == 1)
            info = LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'L', d->ln, d->A, d->ln, d->ev,
                                       d->work, d->lwork, d->iwork, d->liwork);
    }
    if (info != 0)
        return -1;
    memcpy(d->z, d->A + r * n, n * sizeof(double));
    return 0;
}

/* w^2(f) of the model about the vector d->c: base + the dependent axes' changes at f. */
static double fast_w2(const vo_modal_dyn *d, const vibopt_problem *p, double base, double f)
{
    double w2 = base;
    for (size_t k = 0; k < d->nvar; k++)
        w2 += rate_change(d, p, d->var[k], f) * d->c[k];
    return w2;
}

/* model_root on the dependent axes only (the others' changes are in base), from x0 whose
 * model value w0 = fast_w2(base, x0) the caller knows. */
static double fast_root(const vo_modal_dyn *d, const vibopt_problem *p, double base, double x0,
                        double w0)
{
    double a = x0, fa = hz(w0) - a, b = a + fa, fb;
    for (int it = 0; it < 60; it++) {
        fb = hz(fast_w2(d, p, base, b)) - b;
        if (fabs(fb) <= 1e-15 * b || fb == fa)
            break;
        double nb = b - fb * (b - a) / (fb - fa);
        if (!(isfinite(nb) && nb > 0))
            break;
        a = b;
        fa = fb;
        b = nb;
    }
    return b;
}

/* d->c (k-th dependent axis) for d->z, and the model's base about A(x): rho less the
 * dependent axes' changes at x it holds. */
static double fast_base(vo_modal_dyn *d, double rho)
{
    size_t n = d->n;
    double base = rho;
    for (size_t k = 0; k < d->nvar; k++) {
        const double *g = d->Gp + k * n;
        double s = 0;
        for (size_t i = 0; i < n; i++)
            s += g[i] * d->z[i];
        d->c[k] = s * s;
        base -= d->dkv[k] * d->c[k];
    }
    return base;
}

/* The first x of mode r: the root of its static vector's model (as static_proposal). */
static double fast_start(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_modes *st,
                         size_t r)
{
    size_t n = d->n;
    double base = d->lam0[r];
    for (size_t j = 0; j < d->nj; j++) {
        double g = d->G[j * n + r];
        base += d->dkc[j] * (g * g);
    }
    for (size_t k = 0; k < d->nvar; k++) {
        double g = d->G[d->var[k] * n + r];
        d->c[k] = g * g;
    }
    double x0 = st->freq_hz[r];
    return fast_root(d, p, base, x0, fast_w2(d, p, base, x0));
}

/* Mode r by the fast path: from the static mode (its model's root the first x), the steps
 * of fixed_point with a Rayleigh-quotient step on A(x) for the exact solve (a full solve
 * once when the pair certified is a neighbour's). Returns 1 with d->Z column r and
 * d->wz[r] when certified, 0 otherwise. */
static int fast_mode(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_modes *st,
                     size_t r)
{
    size_t n = d->n;
    if (!(d->lam0[r] > 0 && st->freq_hz[r] > 0))
        return 0;
    set_order(d, r);
    memset(d->z, 0, n * sizeof(double));
    d->z[n - 1] = 1;   /* the static mode r, last in its order */
    double x = fast_start(d, p, st, r), xp = 0, hp = 0;
    int have_prev = 0, repair = 0, repaired = 0;
    for (int it = 0; it < VO_MODAL_DYN_FAST_MAXIT; it++) {
        if (!(isfinite(x) && x > 0))
            return 0;
        form_fast(d, p, x);
        /* the shift: at the fixed point w^2 = (2 pi x)^2, and x is the root of the model,
         * z's Rayleigh quotient on A(x) */
        double om = 2 * VO_PI * x;
        if (repair ? full_vector(d, r) != 0 : rqi_step(d, om * om) != 0)
            return 0;
        repair = 0;
        double res, rho = rayleigh(d, d->z, &res), F = hz(rho), h = F - x;
        double tau = fmax(1e-12 * rho, 16 * (double)n * DBL_EPSILON * d->anorm);
        if (converged(x, F) && res <= tau) {
            int c = certify(d, r, rho, res);
            if (c == 1) {
                for (size_t i = 0; i < n; i++)
                    d->Z[r * n + d->pm[i]] = d->z[i];
                d->wz[r] = rho;
                return 1;
            }
            if (c == 0 || repaired)
                return 0;
            repair = repaired = 1;   /* a neighbour's fixed point: once from mode r's vector */
            have_prev = 0;
            continue;
        }
        double next = fast_root(d, p, fast_base(d, rho), x, rho);
        if (have_prev && !(fabs(h) <= 0.5 * fabs(hp)) && h != hp) {
            double xs = x - h * (x - xp) / (h - hp);
            next = (isfinite(xs) && xs > 0) ? xs : F;
        }
        if (!(isfinite(next) && next >= 0))
            next = F;
        xp = x;
        hp = h;
        have_prev = 1;
        x = next;
    }
    return 0;
}

/* Every mode by the fast path into res (phi = P0 Z), or 0 with res untouched when some
 * mode does not certify or two are degenerate (the reference path then runs). */
static int fast_fixed_points(vo_modal_dyn *d, const vibopt_problem *p, vibopt_modes *res)
{
    size_t n = d->n;
    plan_modal(d, p, res);
    for (size_t r = 0; r < n; r++) {
        if (!fast_mode(d, p, res, r))
            return 0;
        if (r > 0 && fabs(d->wz[r] - d->wz[r - 1]) <=
                         VIBOPT_DEGENERATE_RTOL * fmax(fabs(d->wz[r]), 1e-300))
            return 0;
    }
    for (size_t r = 0; r < n; r++) {
        res->omega2[r] = d->wz[r];
        res->freq_hz[r] = hz(d->wz[r]);
        double *ph = res->phi + r * n;
        const double *zr = d->Z + r * n;
        for (size_t i = 0; i < n; i++) {
            double acc = 0;
            for (size_t k = 0; k < n; k++)
                acc += d->P0[k * n + i] * zr[k];
            ph[i] = acc;
        }
    }
    return 1;
}

vibopt_status vo_modal_dyn_run(vo_modal_dyn *d, vibopt_modal *w, const vibopt_problem *p,
                               const vibopt_system *s)
{
    size_t n = d->n;
    vibopt_status st = vo_modal_run_fast(w, s);
    if (st != VIBOPT_OK)
        return VO_ERR(d, st, "%s", vibopt_modal_errmsg(w));
    vibopt_modes *res = vo_modal_result(w);
    memcpy(res->static_rate_hz, res->freq_hz, n * sizeof(double));
    TRY(plan_rows(d, p));
    if (storage_is_static(p)) {
        ; /* the modes just solved are the storage-rate modes */
    } else if (all_constant(p)) {
        /* frequency-independent rates: one problem holds every mode */
        assemble_at(d, p, s, 0);
        if ((st = vo_modal_run_fast(w, d->sys)) != VIBOPT_OK)
            return VO_ERR(d, st, "%s", vibopt_modal_errmsg(w));
    } else if (d->exact || !fast_fixed_points(d, p, res)) {
        d->fallbacks++;
        TRY(plan_reduced(d, s));
        TRY(all_fixed_points(d, p, res));
    }
    vo_modal_finish(w, s);
    res->dynamic = 1;
    return VIBOPT_OK;
}
