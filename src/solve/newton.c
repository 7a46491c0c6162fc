/* solve/newton.c: Newton's method with a backtracking line search for the mounts' static
 * equilibrium, load stepping when it stalls (contract 6.2). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "solve/internal.h"
#include "solve/newton.h"

/* Armijo constant of the line search: accept a step that cuts ||r|| by at least this share
 * of the step length (the Newton direction's own rate of decrease is 1). */
#define LS_ARMIJO 1e-4
/* Halvings of the step before the line search gives up (2^-40 ~ 1e-12). */
#define LS_MAX_HALVINGS 40

struct vo_newton {
    size_t n, nm;
    size_t max_iter;
    double *Kt;            /* n x n tangent at the iterate, then its Cholesky factor */
    double *r, *r_try;     /* n residuals fint - F */
    double *q_try, *dq;    /* n */
    double *q0, *Fstep;    /* n: the start (restored on failure) and the load of a step */
    double *d, *kt;        /* 3 nm local deflections and tangent rates (scratch) */
};

vo_newton *vo_newton_create(const vibopt_problem *p)
{
    vo_newton *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->n = 6 * p->nbodies;
    w->nm = p->nmounts;
    w->max_iter = VO_NEWTON_MAX_ITER;
    size_t n1 = w->n ? w->n : 1, m1 = 3 * (w->nm ? w->nm : 1);
    w->Kt = malloc(n1 * n1 * sizeof(double));
    w->r = malloc(n1 * sizeof(double));
    w->r_try = malloc(n1 * sizeof(double));
    w->q_try = malloc(n1 * sizeof(double));
    w->dq = malloc(n1 * sizeof(double));
    w->q0 = malloc(n1 * sizeof(double));
    w->Fstep = malloc(n1 * sizeof(double));
    w->d = malloc(m1 * sizeof(double));
    w->kt = malloc(m1 * sizeof(double));
    if (!w->Kt || !w->r || !w->r_try || !w->q_try || !w->dq || !w->q0 ||
        !w->Fstep || !w->d || !w->kt) {
        vo_newton_free(w);
        return NULL;
    }
    return w;
}

void vo_newton_free(vo_newton *w)
{
    if (!w)
        return;
    free(w->Kt);
    free(w->r);
    free(w->r_try);
    free(w->q_try);
    free(w->dq);
    free(w->q0);
    free(w->Fstep);
    free(w->d);
    free(w->kt);
    free(w);
}

void vo_newton_set_max_iter(vo_newton *w, size_t max_iter)
{
    w->max_iter = max_iter ? max_iter : VO_NEWTON_MAX_ITER;
}

/* ||x||_2 that neither overflows nor underflows (issue 21 item 3: a load above 1.3e154 N
 * squared to inf, and `rn <= tol * inf` accepted q = 0). The plain sum where it is safe
 * (the same bits as before), else scaled by the largest |x_i| as LAPACK's dnrm2 does;
 * NaN when some x_i is NaN, inf only when some x_i is. */
static double norm2(const double *x, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += x[i] * x[i];
    if (s < DBL_MAX && s > 0x1p-900)
        return sqrt(s);
    double big = 0;
    for (size_t i = 0; i < n; i++) {
        double a = fabs(x[i]);
        if (!(a <= big))   /* NaN too */
            big = a;
    }
    if (!(big > 0) || !isfinite(big))
        return big;
    s = 0;
    for (size_t i = 0; i < n; i++)
        s += (x[i] / big) * (x[i] / big);
    return big * sqrt(s);
}

/* r = fint(q) - F (and Kt at q when Kt != NULL); returns ||r||; *fbig the largest mount force magnitude. */
static double residual(vo_newton *w, const vibopt_problem *p, const double *F, const double *q,
                       double *r, double *Kt, double *fbig)
{
    vo_internal_force(p, q, r, Kt, w->d, w->kt);
    double big = 0;
    for (size_t m = 0; m < w->nm; m++) {
        double f[3];
        for (int a = 0; a < 3; a++) {
            const vo_mount *mt = &p->mounts[m];
            f[a] = vo_attach_force(mt, a, w->d[3 * m + (size_t)a], NULL, NULL);
        }
        big = fmax(big, norm2(f, 3));
    }
    *fbig = big;
    for (size_t i = 0; i < w->n; i++)
        r[i] -= F[i];
    return norm2(r, w->n);
}

/* The Newton direction dq = -Kt^-1 r (Kt is overwritten by its Cholesky factor). */
static int direction(vo_newton *w)
{
    lapack_int ln = (lapack_int)w->n;
    for (size_t i = 0; i < w->n; i++)
        w->dq[i] = -w->r[i];
    return LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'L', ln, 1, w->Kt, ln, w->dq, ln);
}

static void swap(double **a, double **b)
{
    double *t = *a;
    *a = *b;
    *b = t;
}

/* Newton from q for load F: 1 converged, 0 stalled or out of steps, -1 Kt not positive
 * definite, -2 the residual or the load scale at the start is not finite (the response
 * cannot be represented: no iterate is accepted whose residual is not below a finite one).
 * *rn the last residual norm, *scale the load scale there. */
static int newton(vo_newton *w, const vibopt_problem *p, const double *F, double *q,
                  size_t *iters, double *rn, double *scale)
{
    size_t n = w->n;
    double fbig, fn = norm2(F, n);
    /* the tangent is assembled only where a step is taken: a converged start (the
     * optimiser's repeated design) costs one residual */
    *rn = residual(w, p, F, q, w->r, NULL, &fbig);
    for (size_t it = 0;; it++) {
        *scale = fmax(fn, fbig);
        if (!isfinite(*rn) || !isfinite(*scale))
            return -2;
        if (*rn <= VO_NEWTON_TOL * *scale)
            return 1;
        if (it >= w->max_iter)
            return 0;
        vo_internal_force(p, q, w->r_try, w->Kt, NULL, NULL);
        if (direction(w) != 0)
            return -1;
        ++*iters;
        double t = 1, rt = 0, ft = 0;
        int h;
        for (h = 0; h <= LS_MAX_HALVINGS; h++, t *= 0.5) {
            for (size_t i = 0; i < n; i++)
                w->q_try[i] = q[i] + t * w->dq[i];
            rt = residual(w, p, F, w->q_try, w->r_try, NULL, &ft);
            if (rt <= (1 - LS_ARMIJO * t) * *rn)
                break;
        }
        if (h > LS_MAX_HALVINGS)
            return 0;
        memcpy(q, w->q_try, n * sizeof(double));
        swap(&w->r, &w->r_try);
        *rn = rt;
        fbig = ft;
    }
}

/* The load in nsteps equal steps from q = 0 (the exact equilibrium of no load, whatever the
 * start was), Newton at each. */
static int stepped(vo_newton *w, const vibopt_problem *p, const double *F, double *q,
                   size_t nsteps, size_t *iters, double *rn, double *scale)
{
    memset(q, 0, w->n * sizeof(double));
    for (size_t s = 1; s <= nsteps; s++) {
        double lam = (double)s / (double)nsteps;
        for (size_t i = 0; i < w->n; i++)
            w->Fstep[i] = lam * F[i];
        int ok = newton(w, p, w->Fstep, q, iters, rn, scale);
        if (ok != 1)
            return ok;
    }
    return 1;
}

vibopt_status vo_newton_solve(vo_newton *w, const vibopt_problem *p, const double *F, double *q,
                              size_t *iters, char *msg, size_t len)
{
    size_t n = w->n;
    *iters = 0;
    if (norm2(F, n) == 0) {
        /* fint(0) = 0 exactly and the equilibrium is unique (every law increases strictly) */
        memset(q, 0, n * sizeof(double));
        return VIBOPT_OK;
    }
    memcpy(w->q0, q, n * sizeof(double));
    double rn = 0, scale = 0;
    int ok = newton(w, p, F, q, iters, &rn, &scale);
    static const size_t steps[] = {4, 16, 64};
    for (size_t k = 0; ok == 0 && k < sizeof steps / sizeof steps[0]; k++)
        ok = stepped(w, p, F, q, steps[k], iters, &rn, &scale);
    if (ok == 1)
        return VIBOPT_OK;
    memcpy(q, w->q0, n * sizeof(double));
    if (ok == -2) {
        double fn = norm2(F, n);
        char what[64] = "a load vector that is not finite";
        if (isfinite(fn))
            snprintf(what, sizeof what, "a load of %.3g N, N m", fn);
        snprintf(msg, len, "the response cannot be represented in double precision (%s: the "
                 "residual of the equilibrium overflows)", what);
        return VIBOPT_ENUMERIC;
    }
    if (ok < 0) {
        snprintf(msg, len, "the tangent stiffness is not positive definite");
        return VIBOPT_ESINGULAR;
    }
    snprintf(msg, len, "Newton's method did not converge (%zu steps, load stepping included): "
             "residual %.3g against the criterion %.3g (1e-10 of the load scale %.3g N)",
             *iters, rn, VO_NEWTON_TOL * scale, scale);
    return VIBOPT_ENUMERIC;
}
