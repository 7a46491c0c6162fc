/* solve/modal_dynamic.c: each mode at its own frequency-consistent storage rates (contract
 * 6.4): f_r = r-th eigenfrequency of (K'(f_r), M), solved by a safeguarded secant method. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "solve/modal_dynamic.h"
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
    size_t n, nj;          /* DOFs, dynamic axes */
    lapack_int ln;
    dyn_axis *ax;          /* nj */
    double *L;             /* Cholesky factor of M (lower, column-major) */
    double *A0;            /* L^-1 K L^-T on the static rates */
    double *H;             /* n x nj: L^-1 v_j */
    double *A, *ev, *work; /* eigenvalues-only solves of A(f) = A0 + H D(f) H^T */
    lapack_int lwork;
    vibopt_system *sys;    /* K'(f_r) of a converged mode (M, C, Kh unused) */
    vibopt_modal *one;     /* its full solve */
    char errmsg[VO_ERRMSG_MAX];
};

static size_t count_axes(const vibopt_problem *p)
{
    size_t nj = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            nj += p->mounts[i].dyn[a].kind != VO_DYN_NONE;
    return nj;
}

vo_modal_dyn *vo_modal_dyn_create(const vibopt_problem *p, const vibopt_system *s)
{
    vo_modal_dyn *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    size_t n = s->n, nn = n ? n * n : 1;
    d->n = n;
    d->ln = (lapack_int)n;
    d->nj = count_axes(p);
    size_t nj1 = d->nj ? d->nj : 1;
    d->ax = calloc(nj1, sizeof *d->ax);
    d->L = malloc(nn * sizeof(double));
    d->A0 = malloc(nn * sizeof(double));
    d->A = malloc(nn * sizeof(double));
    d->H = malloc(n * nj1 * sizeof(double));
    d->ev = malloc((n ? n : 1) * sizeof(double));
    d->sys = vibopt_system_create(p);
    d->one = vibopt_modal_create(s);
    if (!d->ax || !d->L || !d->A0 || !d->A || !d->H || !d->ev || !d->sys || !d->one)
        goto fail;
    memcpy(d->L, s->M, n * n * sizeof(double));
    memcpy(d->sys->M, s->M, n * n * sizeof(double));
    if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', d->ln, d->L, d->ln) != 0)
        goto fail;
    double q;
    if (LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'N', 'L', d->ln, d->A, d->ln, d->ev, &q, -1) != 0)
        goto fail;
    d->lwork = (lapack_int)q;
    if (!(d->work = malloc((size_t)(d->lwork > 0 ? d->lwork : 1) * sizeof(double))))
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
    free(d->H);
    free(d->ev);
    free(d->work);
    vibopt_system_free(d->sys);
    vibopt_modal_free(d->one);
    free(d);
}

const char *vo_modal_dyn_errmsg(const vo_modal_dyn *d) { return d ? d->errmsg : "no workspace"; }

/* The dynamic axes of p's current design: rows v_j, rates, H = L^-1 V and A0. */
static vibopt_status plan_design(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_system *s)
{
    size_t n = d->n, j = 0;
    memset(d->H, 0, n * (d->nj ? d->nj : 1) * sizeof(double));
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double Gb[18], Gt[18];
        vo_mount_map(p, m, Gb, Gt, NULL);
        for (int a = 0; a < 3; a++) {
            if (m->dyn[a].kind == VO_DYN_NONE)
                continue;
            if (j >= d->nj)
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
            for (size_t c = 0; c < x->cnt; c++)
                d->H[j * n + x->idx[c]] += x->val[c];
            j++;
        }
    }
    if (j != d->nj)
        return VO_ERR(d, VIBOPT_EARG, "the design has fewer dynamic axes than planned");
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

/* The change of axis j's rate from static to storage at f: k (Re g(f) - 1). */
static double rate_change(const vo_modal_dyn *d, const vibopt_problem *p, size_t j, double f)
{
    const dyn_axis *x = &d->ax[j];
    double re;
    vo_dyn_factor(&p->mounts[x->mount].dyn[x->axis], f, &re, NULL);
    return x->k * (re - 1);
}

/* Frequency (Hz) of mode r of (K'(f), M): eigenvalues of A0 + sum_j dk_j h_j h_j^T. */
static vibopt_status mode_frequency(vo_modal_dyn *d, const vibopt_problem *p, size_t r,
                                    double f, double *fr)
{
    size_t n = d->n;
    memcpy(d->A, d->A0, n * n * sizeof(double));
    for (size_t j = 0; j < d->nj; j++) {
        double dk = rate_change(d, p, j, f);
        const double *h = d->H + j * n;
        if (dk == 0)
            continue;
        for (size_t c = 0; c < n; c++)      /* lower triangle is what dsyev reads */
            for (size_t i = c; i < n; i++)
                d->A[c * n + i] += dk * h[i] * h[c];
    }
    lapack_int info = LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'N', 'L', d->ln, d->A, d->ln, d->ev,
                                         d->work, d->lwork);
    if (info != 0 || !isfinite(d->ev[r]))
        return VO_ERR(d, VIBOPT_ENUMERIC, "mode %zu: eigen-solve at %.6g Hz failed (LAPACK "
                      "info %d)", r + 1, f, (int)info);
    *fr = sqrt(fmax(d->ev[r], 0)) / (2 * VO_PI);
    return VIBOPT_OK;
}

static int converged(double x, double fx)
{
    return fabs(fx - x) <= VO_MODAL_DYN_RTOL * fmax(fabs(x), 1e-300);
}

/* Mode r's fixed point from its static-rate frequency f0: fixed-point steps x <- F(x) give
 * the first two points, then the secant method on h(x) = F(x) - x, falling back to a
 * fixed-point step whenever the secant step is not usable (flat h, a step off to f <= 0). */
static vibopt_status fixed_point(vo_modal_dyn *d, const vibopt_problem *p, size_t r, double f0,
                                 double *out)
{
    double x0 = f0, F0, x1, F1;
    TRY(mode_frequency(d, p, r, x0, &F0));
    if (x0 == 0 && F0 == 0) {   /* a rigid-body mode stays one */
        *out = 0;
        return VIBOPT_OK;
    }
    if (converged(x0, F0)) {
        *out = F0;
        return VIBOPT_OK;
    }
    x1 = F0;
    for (int it = 0; it < VO_MODAL_DYN_MAXIT; it++) {
        TRY(mode_frequency(d, p, r, x1, &F1));
        if (converged(x1, F1)) {
            *out = F1;
            return VIBOPT_OK;
        }
        double h0 = F0 - x0, h1 = F1 - x1, x2 = F1;
        if (h1 != h0) {
            double xs = x1 - h1 * (x1 - x0) / (h1 - h0);
            if (isfinite(xs) && xs > 0)
                x2 = xs;
        }
        x0 = x1;
        F0 = F1;
        x1 = x2;
    }
    return VO_ERR(d, VIBOPT_ENUMERIC,
                  "mode %zu: its frequency-consistent storage rates did not converge in %d "
                  "steps (last %.10g Hz, eigenfrequency there %.10g Hz)",
                  r + 1, VO_MODAL_DYN_MAXIT, x1, F1);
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
            if (vo_dyn_depends_on_f(&p->mounts[i].dyn[a]))
                return 0;
    return 1;
}

/* Mode r of the converged problem into column r of res: its own solve, or the previous
 * mode's when the two share a frequency (one basis for a degenerate pair, not two). */
static vibopt_status take_mode(vo_modal_dyn *d, const vibopt_problem *p, const vibopt_system *s,
                               vibopt_modes *res, size_t r, const double *fr)
{
    size_t n = d->n;
    double fp = fr[r ? r - 1 : 0], w2 = fr[r] * fr[r], w2p = fp * fp;
    int reuse = r > 0 && fabs(w2 - w2p) <= VIBOPT_DEGENERATE_RTOL * fmax(w2, 1e-300);
    if (!reuse) {
        assemble_at(d, p, s, fr[r]);
        vibopt_status st = vo_modal_run_fast(d->one, d->sys);
        if (st != VIBOPT_OK)
            return VO_ERR(d, st, "mode %zu at %.6g Hz: %s", r + 1, fr[r],
                          vibopt_modal_errmsg(d->one));
    }
    const vibopt_modes *o = vibopt_modal_get(d->one);
    res->omega2[r] = o->omega2[r];
    res->freq_hz[r] = o->freq_hz[r];
    memcpy(res->phi + r * n, o->phi + r * n, n * sizeof(double));
    return VIBOPT_OK;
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
    TRY(plan_design(d, p, s));
    if (all_constant(p)) {
        /* frequency-independent rates: one problem holds every mode */
        assemble_at(d, p, s, 0);
        if ((st = vo_modal_run_fast(w, d->sys)) != VIBOPT_OK)
            return VO_ERR(d, st, "%s", vibopt_modal_errmsg(w));
    } else {
        /* the fixed points go into freq_hz (static_rate_hz keeps the start points) */
        for (size_t r = 0; r < n; r++)
            TRY(fixed_point(d, p, r, res->static_rate_hz[r], &res->freq_hz[r]));
        for (size_t r = 0; r < n; r++)
            TRY(take_mode(d, p, s, res, r, res->freq_hz));
    }
    vo_modal_finish(w, s);
    res->dynamic = 1;
    return VIBOPT_OK;
}
