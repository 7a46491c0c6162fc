/* solve/modal_dynamic.c: each mode at its own frequency-consistent storage rates (contract
 * 6.4): f_r = r-th eigenfrequency of (K'(f_r), M), solved by a safeguarded secant method. */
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
    size_t n, nj;          /* DOFs, dynamic axes */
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
    d->nj = count_axes(p);
    size_t nj1 = d->nj ? d->nj : 1;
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
    if (!d->ax || !d->L || !d->A0 || !d->A || !d->Y || !d->Yp || !d->H || !d->ev || !d->evp ||
        !d->c || !d->sys || !plan_work(d))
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

static double hz(double w2) { return sqrt(fmax(w2, 0)) / (2 * VO_PI); }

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
            if (vo_dyn_depends_on_f(&p->mounts[i].dyn[a]))
                return 0;
    return 1;
}

/* 1 when every axis' storage ratio is 1 at every frequency (ratio 1 written, whatever the
 * loss): K'(f) = K, so the static-rate modes are the answer, to the last bit. */
static int storage_is_static(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++) {
            const vo_dyn *x = &p->mounts[i].dyn[a];
            if (x->kind == VO_DYN_HYDRO || (x->kind == VO_DYN_CONST && x->ratio != 1))
                return 0;
            for (size_t k = 0; x->kind == VO_DYN_TABLE && k < x->nrows; k++)
                if (x->rows[3 * k + 1] != 1)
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
    if (storage_is_static(p)) {
        ; /* the modes just solved are the storage-rate modes */
    } else if (all_constant(p)) {
        /* frequency-independent rates: one problem holds every mode */
        assemble_at(d, p, s, 0);
        if ((st = vo_modal_run_fast(w, d->sys)) != VIBOPT_OK)
            return VO_ERR(d, st, "%s", vibopt_modal_errmsg(w));
    } else {
        TRY(all_fixed_points(d, p, res));
    }
    vo_modal_finish(w, s);
    res->dynamic = 1;
    return VIBOPT_OK;
}
