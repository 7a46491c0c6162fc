/* solve/static.c: every load case's equilibrium (K q = F, or Newton's method on the mounts'
 * force-deflection laws), with per-body tilt and per-mount deflection, force and rates. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "vibopt/static.h"
#include "solve/assemble_impl.h"
#include "solve/internal.h"
#include "solve/newton.h"
#include "solve/static_impl.h"
#include "solve/chol.h"
#include "core/blas.h"

/* Farthest centre of rotation reported, in units of the body's RMS mount distance. */
#define VO_CENTER_OF_ROTATION_MAX 1000.0
/* Largest |q| (m, rad) of a static response: its square, which outputs form, stays finite
 * with room (sqrt(DBL_MAX) = 1.3e154). */
#define VO_STATIC_Q_MAX 1e150
/* Smallest reciprocal condition number of K for which a static solution is meaningful. */
#define VO_STATIC_RCOND_MIN 1e-12

struct vibopt_static {
    size_t n, ncases, nbodies, nmounts;
    double *Kf;                 /* Cholesky factor of K */
    double *rhs;                /* n x ncases */
    double *ev, *evwork;        /* eigen-solve that names the free DOFs of a singular K */
    lapack_int levwork;
    double *cwork;              /* 3n: norm and condition estimate (dlansy, dpocon) */
    lapack_int *iwork;          /* n: dpocon */
    double rcond;               /* reciprocal condition number of K, last solve: dpocon's
                                 * estimate, or a lower bound when that clears the
                                 * threshold (vo_chol_rcond_bound) */
    double *K0;                 /* n x n: K at zero deflection (nonlinear mounts) */
    double *fint;               /* n: scratch of the internal force */
    vo_newton *newton;          /* the nonlinear equilibrium's workspace */
    int warm;                   /* 1: Newton starts from each case's last solution */
    int *have_q;                /* per case: cases[i].q is a converged equilibrium */
    vibopt_static_case *cases;
    char errmsg[VO_ERRMSG_MAX];
};

vibopt_static *vibopt_static_create(const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(p, NULL);
    if (!p->nbodies)
        return NULL;  /* an empty problem (never loaded) */
    vibopt_static *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->n = 6 * p->nbodies;
    w->ncases = p->nloads;
    w->nbodies = p->nbodies;
    w->nmounts = p->nmounts;
    size_t nc = w->ncases ? w->ncases : 1;
    w->Kf = malloc(w->n * w->n * sizeof(double));
    w->rhs = calloc(w->n * nc, sizeof(double));
    w->cases = calloc(nc, sizeof *w->cases);
    w->K0 = malloc((w->n ? w->n * w->n : 1) * sizeof(double));
    w->fint = malloc((w->n ? w->n : 1) * sizeof(double));
    w->have_q = calloc(nc, sizeof *w->have_q);
    w->newton = vo_newton_create(p);
    if (!w->Kf || !w->rhs || !w->cases || !w->K0 || !w->fint || !w->have_q || !w->newton)
        goto fail;
    /* planned here so that a singular trial design in the optimiser allocates nothing */
    double q = 0;
    w->ev = malloc((w->n ? w->n : 1) * sizeof(double));
    if (!w->ev || LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'L', (lapack_int)w->n, w->Kf,
                                     (lapack_int)w->n, w->ev, &q, -1) != 0)
        goto fail;
    w->levwork = (lapack_int)q + 1;
    w->evwork = malloc((size_t)w->levwork * sizeof(double));
    w->cwork = malloc(3 * (w->n ? w->n : 1) * sizeof(double));
    w->iwork = malloc((w->n ? w->n : 1) * sizeof(lapack_int));
    if (!w->evwork || !w->cwork || !w->iwork)
        goto fail;
    for (size_t i = 0; i < w->ncases; i++) {
        vibopt_static_case *c = &w->cases[i];
        c->q = calloc(w->n, sizeof(double));
        c->f = calloc(w->n, sizeof(double));
        c->bodies = calloc(w->nbodies, sizeof *c->bodies);
        c->mounts = calloc(w->nmounts ? w->nmounts : 1, sizeof *c->mounts);
        if (!c->q || !c->f || !c->bodies || !c->mounts)
            goto fail;
    }
    return w;
fail:
    vibopt_static_free(w);
    return NULL;
}

void vibopt_static_free(vibopt_static *w)
{
    if (!w)
        return;
    for (size_t i = 0; w->cases && i < w->ncases; i++) {
        free(w->cases[i].q);
        free(w->cases[i].f);
        free(w->cases[i].bodies);
        free(w->cases[i].mounts);
    }
    free(w->cases);
    free(w->K0);
    free(w->fint);
    free(w->have_q);
    vo_newton_free(w->newton);
    free(w->Kf);
    free(w->rhs);
    free(w->ev);
    free(w->evwork);
    free(w->cwork);
    free(w->iwork);
    free(w);
}

void vo_static_set_warm(vibopt_static *w, int on) { w->warm = on != 0; }

void vo_static_forget(vibopt_static *w)
{
    for (size_t i = 0; i < w->ncases; i++)
        w->have_q[i] = 0;
}

void vo_static_set_max_iter(vibopt_static *w, size_t max_iter)
{
    vo_newton_set_max_iter(w->newton, max_iter);
}

void vo_static_load_vector(const vibopt_problem *p, const vo_load *L, double *F)
{
    size_t n = 6 * p->nbodies;
    memset(F, 0, n * sizeof(double));
    if (L->gravity)
        for (size_t b = 0; b < p->nbodies; b++)
            for (int i = 0; i < 3; i++)
                F[6 * b + (size_t)i] += p->bodies[b].mass * p->gravity[i];
    if (L->body != VO_NONE) {
        const double *at = L->has_at ? L->at : p->bodies[L->body].cog;
        vo_point_load(p, L->body, at, L->force, L->moment, F);
    }
}

/* Name the DOFs in the near-null space of K, each once: the eigenvectors of tiny eigenvalues
 * span it in an arbitrary basis, so each DOF's share of it (the diagonal of its projector,
 * sum over those vectors of the component squared) ranks the DOFs, and as many of them as
 * the null space has dimensions are named, largest share first. */
static vibopt_status singular_error(vibopt_static *w, const vibopt_problem *p, const double *K)
{
    size_t n = w->n, nnull = 0;
    double *A = w->Kf, *ev = w->ev; /* the failed factor's buffer is free again */
    memcpy(A, K, n * n * sizeof(double));
    char list[512] = "";
    size_t len = 0;
    if (LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'L', (lapack_int)n, A, (lapack_int)n, ev,
                           w->evwork, w->levwork) == 0) {
        double kmax = fmax(fabs(ev[n - 1]), 1e-300);
        while (nnull < n && ev[nnull] <= 1e-10 * kmax)
            nnull++;
        /* ev is free once the null count is known: it takes the shares */
        for (size_t k = 0; k < n; k++) {
            ev[k] = 0;
            for (size_t r = 0; r < nnull; r++)
                ev[k] += A[r * n + k] * A[r * n + k];
        }
        for (size_t r = 0; r < nnull; r++) {
            size_t big = 0;
            for (size_t k = 1; k < n; k++)
                if (ev[k] > ev[big])
                    big = k;
            ev[big] = -1; /* named */
            char lab[160];
            vo_dof_label(p, big, lab, sizeof lab);
            int m = snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", lab);
            if (m > 0 && len + (size_t)m < sizeof list)
                len += (size_t)m;
        }
    }
    if (w->rcond > 0)
        return VO_ERR(w, VIBOPT_ESINGULAR,
                      "stiffness matrix is nearly singular (reciprocal condition number %.2g "
                      "< %g): unrestrained DOFs (mode mostly in) %s; add or stiffen mounts",
                      w->rcond, VO_STATIC_RCOND_MIN, len ? list : "unknown");
    return VO_ERR(w, VIBOPT_ESINGULAR,
                  "stiffness matrix is singular: unrestrained DOFs (mode mostly in) %s; add or "
                  "stiffen mounts", len ? list : "unknown");
}

static void body_result(const vibopt_problem *p, size_t b, const double *q,
                        vibopt_static_body *r)
{
    const double *x = q + 6 * b, *al = q + 6 * b + 3;
    memcpy(r->translation, x, 3 * sizeof(double));
    memcpy(r->rotation, al, 3 * sizeof(double));
    /* tilt: rotation components perpendicular to gravity (z when gravity is zero) */
    double g[3] = {p->gravity[0], p->gravity[1], p->gravity[2]};
    double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (gn == 0) {
        g[0] = g[1] = 0;
        g[2] = gn = 1;
    }
    double ad = (al[0] * g[0] + al[1] * g[1] + al[2] * g[2]) / (gn * gn);
    double t2 = 0;
    for (int i = 0; i < 3; i++) {
        double c = al[i] - ad * g[i];
        t2 += c * c;
    }
    r->tilt = sqrt(t2);
    double a2 = al[0] * al[0] + al[1] * al[1] + al[2] * al[2];
    for (int i = 0; i < 3; i++)   /* none (NaN) unless found below */
        r->center_of_rotation[i] = NAN;
    r->has_center_of_rotation = 0;
    if (!(a2 > 0))
        return;
    /* a tiny rotation puts the point astronomically far away: beyond 1000 L (L the RMS
     * mount distance) the motion is reported as a pure translation (README, "Static") */
    double d[3] = {(al[1] * x[2] - al[2] * x[1]) / a2, (al[2] * x[0] - al[0] * x[2]) / a2,
                   (al[0] * x[1] - al[1] * x[0]) / a2};
    double L = vo_body_mount_rms(p, b), dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(dist <= VO_CENTER_OF_ROTATION_MAX * L))
        return;
    r->has_center_of_rotation = 1;
    for (int i = 0; i < 3; i++)
        r->center_of_rotation[i] = p->bodies[b].cog[i] + d[i];
}

/* Factor K into w->Kf and refuse a singular or meaningless one (README, "Static load
 * cases"): a factor that exists can still give astronomically large deflections. */
static vibopt_status factor_checked(vibopt_static *w, const vibopt_problem *p, const double *K)
{
    size_t n = w->n;
    memcpy(w->Kf, K, n * n * sizeof(double));
    w->rcond = 0;
    /* solve/chol.c: by hand for one or two bodies (LAPACK's overhead dominates there) */
    if (vo_chol_factor(n, w->Kf) != 0)
        return singular_error(w, p, K);
    /* a certified bound that clears the threshold with room for the estimate's rounding:
     * the estimate could only agree (rcond is read only by the error message) */
    w->rcond = vo_chol_rcond_bound(n, K, w->Kf, w->cwork);
    if (w->rcond >= 2 * VO_STATIC_RCOND_MIN)
        return VIBOPT_OK;
    if (vo_chol_rcond(n, K, w->Kf, &w->rcond, w->cwork, w->iwork) != 0 ||
        !(w->rcond >= VO_STATIC_RCOND_MIN))
        return singular_error(w, p, K);
    return VIBOPT_OK;
}

/* Bodies and mounts of a solved case: the laws' forces and slopes at the deflection. */
static void case_result(const vibopt_problem *p, const vibopt_system *s, vibopt_static_case *c)
{
    for (size_t b = 0; b < p->nbodies; b++)
        body_result(p, b, c->q, &c->bodies[b]);
    for (size_t m = 0; m < p->nmounts; m++) {
        vibopt_static_mount *r = &c->mounts[m];
        const vo_mount *mt = &p->mounts[m];
        vo_system_mount_local(s, p, m, c->q, r->deflection); /* s's maps: same geometry */
        r->has_travel = mt->has_travel;
        for (int k = 0; k < 3; k++) {
            int has;
            /* a linear law gives k d, so this is exactly -k * d there */
            r->force[k] = -vo_attach_force(mt, k, r->deflection[k], &r->tangent_stiffness[k],
                                           NULL);   /* with an attachment: the series pair's */
            double used = vo_travel_used(&mt->limits, k, r->deflection[k], &has);
            r->travel_used[k] = has ? used : NAN; /* no limit on the axis: not available */
        }
        double th[3] = {0, 0, 0};
        if (mt->rotational)
            vo_mount_rot_local(p, mt, c->q, th);
        for (int k = 0; k < 3; k++)
            r->moment[k] = -mt->kr[k] * th[k];
    }
}

/* A solved case's response must be representable: the load and every mount's force and
 * rate finite, every DOF within VO_STATIC_Q_MAX (m, rad) so that the squares the outputs
 * form (tilt, centre of rotation, norms) stay finite. Finite inputs whose products overflow
 * (issue 21 item 3) are refused naming the case and what overflowed. */
static vibopt_status check_representable(vibopt_static *w, const vibopt_problem *p, size_t i)
{
    const vibopt_static_case *c = &w->cases[i];
    const char *name = p->loads[i].name;
    char lab[160];
    for (size_t k = 0; k < w->n; k++)
        if (!isfinite(c->f[k]))
            return VO_ERR(w, VIBOPT_ENUMERIC, "load case '%s': the load vector is not finite "
                          "(its inputs' products overflow double precision)", name);
    for (size_t k = 0; k < w->n; k++)
        if (!(fabs(c->q[k]) <= VO_STATIC_Q_MAX)) {
            vo_dof_label(p, k, lab, sizeof lab);
            return VO_ERR(w, VIBOPT_ENUMERIC, "load case '%s': the response cannot be "
                          "represented: %s moves %.3g (m or rad), beyond %g", name, lab,
                          c->q[k], VO_STATIC_Q_MAX);
        }
    for (size_t m = 0; m < w->nmounts; m++)
        for (int a = 0; a < 3; a++)
            if (!isfinite(c->mounts[m].force[a]) || !isfinite(c->mounts[m].tangent_stiffness[a]))
                return VO_ERR(w, VIBOPT_ENUMERIC, "load case '%s': the response cannot be "
                              "represented: mount %s's force or rate along %c is not finite",
                              name, p->mounts[m].name, "uvw"[a]);
    return VIBOPT_OK;
}

static int any_nonlinear(const vibopt_problem *p)
{
    for (size_t m = 0; m < p->nmounts; m++)
        if (p->mounts[m].nonlinear)
            return 1;
    return 0;
}

/* Linear mounts: one factor of K, every case by back substitution. */
static vibopt_status run_linear(vibopt_static *w, const vibopt_problem *p, const vibopt_system *s)
{
    size_t n = w->n;
    vibopt_status st = factor_checked(w, p, s->K);
    if (st != VIBOPT_OK || w->ncases == 0)
        return st;
    for (size_t i = 0; i < w->ncases; i++) {
        vo_static_load_vector(p, &p->loads[i], w->cases[i].f);
        memcpy(w->rhs + i * n, w->cases[i].f, n * sizeof(double));
    }
    if (vo_chol_solve(n, w->ncases, w->Kf, w->rhs) != 0)
        return VO_ERR(w, VIBOPT_ENUMERIC, "static solve failed");
    for (size_t i = 0; i < w->ncases; i++) {
        vibopt_static_case *c = &w->cases[i];
        memcpy(c->q, w->rhs + i * n, n * sizeof(double));
        c->iterations = 0;
        case_result(p, s, c);
        if ((st = check_representable(w, p, i)) != VIBOPT_OK)
            return st;
    }
    return VIBOPT_OK;
}

/* Nonlinear mounts: K at zero deflection is checked as the linear path checks it (the free
 * DOFs of a singular one are named), then each case is Newton's equilibrium. */
static vibopt_status run_nonlinear(vibopt_static *w, const vibopt_problem *p,
                                   const vibopt_system *s)
{
    size_t n = w->n;
    memset(w->rhs, 0, n * sizeof(double));
    vo_internal_force(p, w->rhs, w->fint, w->K0, NULL, NULL);
    vibopt_status st = factor_checked(w, p, w->K0);
    if (st != VIBOPT_OK)
        return st;
    for (size_t i = 0; i < w->ncases; i++) {
        vibopt_static_case *c = &w->cases[i];
        vo_static_load_vector(p, &p->loads[i], c->f);
        if (!(w->warm && w->have_q[i]))
            memset(c->q, 0, n * sizeof(double));
        w->have_q[i] = 0;
        char msg[VO_ERRMSG_MAX / 2];
        st = vo_newton_solve(w->newton, p, c->f, c->q, &c->iterations, msg, sizeof msg);
        if (st != VIBOPT_OK)
            return VO_ERR(w, st, "load case '%s': %s", p->loads[i].name, msg);
        case_result(p, s, c);
        if ((st = check_representable(w, p, i)) != VIBOPT_OK)
            return st;
        w->have_q[i] = 1;
    }
    return VIBOPT_OK;
}

vibopt_status vibopt_static_run(vibopt_static *w, const vibopt_problem *p,
                                  const vibopt_system *s)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(w, VIBOPT_EARG);
    VO_ARG_MSG(w, p && s, "vibopt_static_run: no problem or system (NULL)");
    if (w->n != s->n || w->n != 6 * p->nbodies || w->ncases != p->nloads ||
        w->nmounts != p->nmounts)
        return VO_ERR(w, VIBOPT_EARG, "static workspace does not match the problem");
    return any_nonlinear(p) ? run_nonlinear(w, p, s) : run_linear(w, p, s);
}

const vibopt_static_case *vibopt_static_get(const vibopt_static *w, size_t i)
{
    VO_ARG(w, NULL);
    return i < w->ncases ? &w->cases[i] : NULL;
}

const char *vibopt_static_errmsg(const vibopt_static *w) { return w ? w->errmsg : VO_NO_HANDLE; }
