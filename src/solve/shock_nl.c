/* solve/shock_nl.c: shocks on nonlinear mounts, integrated in time with SUNDIALS CVODE. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include "solve/shock_impl.h"
#include "solve/internal.h"

/* Method (contract 6.3). The state y = [q; v] (q relative to the operating point) obeys
 *   q' = v,  v' = M^-1 (g a(t) - C v - (f_int(q_op + q) - f_int(q_op)) - G^T Kd G q),
 * Kd the dynamic increments (Re g(f1) - 1) k_t of the axes with dynamic rates (contract part
 * three; vo_shock_dynamic_rates: C then holds their viscous Im g(f1) k_t / (2 pi f1)),
 * g the load pattern of the linear shock (-M r for a base input, +M r for a force) and a(t)
 * the same pulse segments. CVODE integrates it with BDF and a dense direct solver whose
 * Jacobian is analytic: [[0, I], [-M^-1 (Kt(q_op + q) + G^T Kd G), -M^-1 C]], Kt the mounts' tangent
 * stiffness (solve/internal.c). Each pulse segment is integrated up to its end as a stop
 * time; where a(t) jumps (the end of a rectangular pulse) the integrator restarts there.
 * Peaks: after every internal step each output's rate (body DOF velocity or mount
 * deflection rate, from the state's v) is compared with the previous step's; a sign
 * change on a crest or trough near the running extreme is refined by the Illinois method
 * on the rate taken from CVODE's dense output (CVodeGetDky), to 1e-12 of the time, and
 * the output there is noted. The CSV rows are the dense output at the output step.
 * A series pair with damping (contract 10.6) adds its node's coordinate x to the state,
 * y = [q; v; x], with x' from the node's balance and the pair's force in place of the
 * static pair's (solve/shock_node.c); the Jacobian gains the node's rows and columns. */

#define NL_RTOL 1e-8           /* relative tolerance (the contract: 1e-8 or tighter) */
/* with a series pair's node in the state (contract 10.6): 1e-8 left 2e-6 on the peaks of a
 * damped linear pair against RK4 and the exact modal path, where the drive events' 1e-10
 * leaves below 1e-7 (tests/test_attach.c) */
#define NL_RTOL_NODE 1e-10
#define NL_ATOL 1e-8           /* absolute tolerance, in units of the response scale */
#define NL_MAX_STEPS 2000000   /* internal steps one shock may take */
#define NL_REFINE 60           /* Illinois iterations at most */
#define CREST_NEAR 0.8         /* refine a crest at >= 0.8 of the running extreme */

struct vo_shock_nl {
    SUNContext ctx;
    void *mem;                 /* CVODE */
    N_Vector y, yi, atol;      /* state, an interpolated state, absolute tolerances */
    SUNMatrix A;
    SUNLinearSolver LS;
    size_t n, N, nout, nshocks;
    unsigned long plan_id;     /* plan whose M^-1 is held (0: none) */
    double *Minv, *MinvC;      /* n x n column-major */
    double *fop, *fint, *qt, *r, *Kt;  /* n, n, n, n, n x n scratch */
    double *u;                 /* n scratch (a node's G^T) */
    double *out[2], *vel[2];   /* nout: outputs and their rates, previous and current step */
    double *outbuf;            /* the block out and vel point into (they swap each step) */
    vibopt_shock *w;           /* the shock being run */
    const vibopt_problem *lp;  /* whose laws it obeys */
    const vo_seg *seg;         /* its current segment */
    const vo_shock_forcing *fc;  /* a drive event's forcing (NULL: the shock's pulse) */
    const char *what;          /* "shock" or "event", for messages */
    double **rows;             /* nshocks: [t, y (N)] per output time */
    size_t *nrows, *cap;       /* nshocks */
    int *done;                 /* nshocks: 1 when rows hold the shock's response */
    char msg[256];             /* CVODE's last message */
    char why[128];             /* what the system itself found wrong ("" when nothing) */
};

/* ---- the system ------------------------------------------------------------------------ */

/* The series pairs' nodes (solve/shock_node.c): fint gets each node's force f in place of
 * the static pair's fs, and the ODE nodes' rates go into yd's entries after [q'; v']; q is
 * [q; v; x]. 0 when a force is not a finite number. */
static int node_forces(vo_shock_nl *nl, const double *q, double *yd)
{
    const vibopt_shock *w = nl->w;
    size_t n = nl->n;
    int finite = 1;
    for (size_t i = 0; i < w->nnode; i++) {
        const vo_node *nd = &w->node[i];
        vo_node_eval e;
        double d = vo_shock_axis(w, q, nd->m, nd->a), dv = vo_shock_axis(w, q + n, nd->m, nd->a);
        vo_shock_node_eval(w, nl->lp, nd, d, dv, nd->ode ? q[2 * n + nd->ix] : 0, &e);
        vo_shock_axis_add(w, nd->m, nd->a, e.f - e.fs, nl->fint);
        if (nd->ode)
            yd[2 * n + nd->ix] = e.g;
        finite &= isfinite(e.f) && isfinite(e.g);
    }
    return finite;
}

/* The Jacobian's node terms: Kt += G^T (df/dd - ts) G (the static pair's tangent that
 * vo_internal_force put there goes), and the ODE nodes' columns (dv'/dx = -M^-1 G^T df/dx)
 * and rows (dx'/dq = gd G, dx'/dv = gv G, dx'/dx = gx) of J; df/dd' is constant and in
 * M^-1 C (nl_mass). */
static void node_jacobian(vo_shock_nl *nl, const double *q, double *Jd)
{
    const vibopt_shock *w = nl->w;
    size_t n = nl->n, N = nl->N;
    for (size_t i = 0; i < w->nnode; i++) {
        const vo_node *nd = &w->node[i];
        vo_node_eval e;
        double d = vo_shock_axis(w, q, nd->m, nd->a), dv = vo_shock_axis(w, q + n, nd->m, nd->a);
        vo_shock_node_eval(w, nl->lp, nd, d, dv, nd->ode ? q[2 * n + nd->ix] : 0, &e);
        vo_shock_axis_outer(w, nd->m, nd->a, e.dfd - e.ts, nl->Kt);
        if (!nd->ode)
            continue;
        size_t col = 2 * n + nd->ix;
        memset(nl->u, 0, n * sizeof *nl->u);
        vo_shock_axis_add(w, nd->m, nd->a, 1, nl->u);   /* G^T e_a */
        for (size_t r = 0; r < n; r++) {
            double s = 0;
            for (size_t k = 0; k < n; k++)
                s += nl->Minv[k * n + r] * nl->u[k];
            Jd[col * N + n + r] = -s * e.dfx;
            Jd[r * N + col] = e.gd * nl->u[r];
            Jd[(n + r) * N + col] = e.gv * nl->u[r];
        }
        Jd[col * N + col] = e.gx;
    }
}

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
    vo_shock_nl *nl = ud;
    size_t n = nl->n;
    const double *q = N_VGetArrayPointer(y), *v = q + n, *g = nl->w->g;
    double *dq = N_VGetArrayPointer(yd), *dv = dq + n;
    for (size_t i = 0; i < n; i++)
        nl->qt[i] = nl->w->qop[i] + q[i];
    vo_internal_force(nl->lp, nl->qt, nl->fint, NULL, NULL, NULL);
    vo_shock_dynamic_force(nl->w, q, nl->fint, NULL);
    int finite = node_forces(nl, q, dq);
    double a = nl->fc && nl->fc->accel ? nl->fc->accel(nl->fc->ctx, t)
                                       : vo_shock_seg_accel(nl->seg, t);
    for (size_t i = 0; i < n; i++)
        nl->r[i] = g[i] * a - (nl->fint[i] - nl->fop[i]);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            nl->r[i] -= nl->w->C[j * n + i] * v[j];
    for (size_t i = 0; i < n; i++) {
        double s = 0;
        for (size_t j = 0; j < n; j++)
            s += nl->Minv[j * n + i] * nl->r[j];
        dv[i] = s;
        dq[i] = v[i];
        finite &= isfinite(s) != 0;
    }
    /* a law that gives no number stops the run (CVODE's error test cannot see a NaN) */
    if (!finite)
        snprintf(nl->why, sizeof nl->why, "a mount force is not a finite number at t = %.6g s; ",
                 t);
    return finite ? 0 : -1;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
               N_Vector t2, N_Vector t3)
{
    (void)t, (void)fy, (void)t1, (void)t2, (void)t3;
    vo_shock_nl *nl = ud;
    size_t n = nl->n, N = nl->N;
    const double *q = N_VGetArrayPointer(y);
    for (size_t i = 0; i < n; i++)
        nl->qt[i] = nl->w->qop[i] + q[i];
    vo_internal_force(nl->lp, nl->qt, nl->fint, nl->Kt, NULL, NULL);
    vo_shock_dynamic_force(nl->w, q, nl->fint, nl->Kt);
    SUNMatZero(J);
    double *Jd = SUNDenseMatrix_Data(J);   /* column-major, leading dimension N */
    node_jacobian(nl, q, Jd);
    for (size_t i = 0; i < n; i++)
        Jd[(n + i) * N + i] = 1;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            double s = 0;
            for (size_t k = 0; k < n; k++)
                s += nl->Minv[k * n + i] * nl->Kt[j * n + k];
            Jd[j * N + n + i] = -s;
            Jd[(n + j) * N + n + i] = -nl->MinvC[j * n + i];
        }
    return 0;
}

/* CVODE reports errors and warnings here instead of printing them (the library prints
 * nothing); the last one is kept for the message of a failed shock. */
static void on_error(int code, const char *module, const char *function, char *msg, void *ud)
{
    vo_shock_nl *nl = ud;
    snprintf(nl->msg, sizeof nl->msg, "%s %s: %s (code %d)", module, function, msg, code);
}

/* ---- lifetime -------------------------------------------------------------------------- */

void vo_shock_nl_free(vo_shock_nl *nl)
{
    if (!nl)
        return;
    CVodeFree(&nl->mem);
    if (nl->LS)
        SUNLinSolFree(nl->LS);
    if (nl->A)
        SUNMatDestroy(nl->A);
    if (nl->y)
        N_VDestroy(nl->y);
    if (nl->yi)
        N_VDestroy(nl->yi);
    if (nl->atol)
        N_VDestroy(nl->atol);
    if (nl->ctx)
        SUNContext_Free(&nl->ctx);
    for (size_t i = 0; nl->rows && i < nl->nshocks; i++)
        free(nl->rows[i]);
    free(nl->rows);
    free(nl->nrows);
    free(nl->cap);
    free(nl->done);
    free(nl->Minv);
    free(nl->outbuf);
    free(nl);
}

static int nl_cvode(vo_shock_nl *nl)
{
    sunindextype N = (sunindextype)nl->N;
    if (SUNContext_Create(NULL, &nl->ctx) != 0)
        return 0;
    nl->y = N_VNew_Serial(N, nl->ctx);
    nl->yi = N_VNew_Serial(N, nl->ctx);
    nl->atol = N_VNew_Serial(N, nl->ctx);
    nl->A = SUNDenseMatrix(N, N, nl->ctx);
    if (!nl->y || !nl->yi || !nl->atol || !nl->A)
        return 0;
    nl->LS = SUNLinSol_Dense(nl->y, nl->A, nl->ctx);
    nl->mem = CVodeCreate(CV_BDF, nl->ctx);
    if (!nl->LS || !nl->mem)
        return 0;
    N_VConst(0, nl->y);
    N_VConst(1, nl->atol);
    return CVodeSetErrHandlerFn(nl->mem, on_error, nl) == CV_SUCCESS &&
           CVodeSetUserData(nl->mem, nl) == CV_SUCCESS &&
           CVodeInit(nl->mem, rhs, 0, nl->y) == CV_SUCCESS &&
           CVodeSVtolerances(nl->mem, NL_RTOL, nl->atol) == CV_SUCCESS &&
           CVodeSetLinearSolver(nl->mem, nl->LS, nl->A) == CV_SUCCESS &&
           CVodeSetJacFn(nl->mem, jac) == CV_SUCCESS &&
           CVodeSetMaxNumSteps(nl->mem, NL_MAX_STEPS) == CV_SUCCESS;
}

static vo_shock_nl *nl_create(const vibopt_shock *w)
{
    vo_shock_nl *nl = calloc(1, sizeof *nl);
    if (!nl)
        return NULL;
    nl->n = w->n;
    nl->N = w->N + w->nxode;
    nl->nout = w->nout;
    nl->nshocks = w->nshocks;
    size_t n = w->n, ns = w->nshocks ? w->nshocks : 1;
    nl->Minv = malloc((3 * n * n + 5 * n) * sizeof(double));
    nl->outbuf = nl->out[0] = malloc(4 * w->nout * sizeof(double));
    nl->rows = calloc(ns, sizeof *nl->rows);
    nl->nrows = calloc(ns, sizeof *nl->nrows);
    nl->cap = calloc(ns, sizeof *nl->cap);
    nl->done = calloc(ns, sizeof *nl->done);
    if (!nl->Minv || !nl->out[0] || !nl->rows || !nl->nrows || !nl->cap || !nl->done ||
        !nl_cvode(nl)) {
        vo_shock_nl_free(nl);
        return NULL;
    }
    nl->MinvC = nl->Minv + n * n;
    nl->Kt = nl->MinvC + n * n;
    nl->fop = nl->Kt + n * n;
    nl->fint = nl->fop + n;
    nl->qt = nl->fint + n;
    nl->r = nl->qt + n;
    nl->u = nl->r + n;
    nl->out[1] = nl->out[0] + w->nout;
    nl->vel[0] = nl->out[1] + w->nout;
    nl->vel[1] = nl->vel[0] + w->nout;
    return nl;
}

size_t vo_shock_nl_width(const vo_shock_nl *nl) { return nl->N; }

int vo_shock_nl_has(const vo_shock_nl *nl, size_t idx)
{
    return nl && idx < nl->nshocks && nl->done[idx];
}

void vo_shock_nl_forget(vo_shock_nl *nl, size_t idx)
{
    for (size_t i = 0; nl && i < nl->nshocks; i++)
        if (idx == VO_NONE || i == idx)
            nl->done[i] = 0;
}

/* ---- per design and per shock ---------------------------------------------------------- */

/* M^-1 (Cholesky) and M^-1 C of the planned system. */
static vibopt_status nl_mass(vo_shock_nl *nl, vibopt_shock *w, const char *name)
{
    size_t n = nl->n;
    memcpy(nl->Minv, w->M, n * n * sizeof(double));
    lapack_int ln = (lapack_int)n, info;
    info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', ln, nl->Minv, ln);
    if (info == 0)
        info = LAPACKE_dpotri(LAPACK_COL_MAJOR, 'L', ln, nl->Minv, ln);
    if (info != 0)
        return vo_set_error(w->errmsg, VIBOPT_ENUMERIC,
                            "%s %s: the mass matrix is not positive definite (LAPACK %d)",
                            nl->what, name, (int)info);
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++)
            nl->Minv[i * n + j] = nl->Minv[j * n + i];
    /* C with each ODE node's constant df/dd' = cm cb / (cm + cb) (the Jacobian's; the
     * right-hand side takes the node's force whole), Kt as scratch */
    memcpy(nl->Kt, w->C, n * n * sizeof(double));
    for (size_t i = 0; i < w->nnode; i++) {
        const vo_node *nd = &w->node[i];
        if (nd->ode)
            vo_shock_axis_outer(w, nd->m, nd->a, nd->cm * nd->cb / (nd->cm + nd->cb), nl->Kt);
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            double s = 0;
            for (size_t k = 0; k < n; k++)
                s += nl->Minv[k * n + i] * nl->Kt[j * n + k];
            nl->MinvC[j * n + i] = s;
        }
    nl->plan_id = w->plan_id;
    return VIBOPT_OK;
}

/* Absolute tolerances from the response scale x = P min(1 / w1^2, T / w1) (quasi-static
 * and impulse estimates of the largest relative displacement under a pulse of peak P and
 * length T, w1 the lowest mode): NL_ATOL x on translations, x / L (L the body's mount
 * radius) on rotations, times w1 on the velocities. */
static void nl_tolerances(vo_shock_nl *nl, const vibopt_shock *w, const vibopt_problem *p)
{
    double P = 0, T = 0, w1 = w->cm->omega_min > 0 ? w->cm->omega_min : 1;
    for (size_t i = 0; i < w->nseg; i++) {
        const vo_seg *s = &w->seg[i];
        if (s->zero)
            continue;
        P = fmax(P, s->sine ? fabs(s->P) : fmax(fabs(vo_shock_seg_accel(s, s->t0)),
                                                fabs(vo_shock_seg_accel(s, s->t1))));
        T = s->t1;
    }
    double x = P * fmin(1 / (w1 * w1), T / w1);
    if (nl->fc)
        x = nl->fc->scale;   /* the event knows its own response scale */
    if (!(x > 0))
        x = 1e-6;   /* no pulse: nothing moves, any scale will do */
    double *at = N_VGetArrayPointer(nl->atol);
    double rtol = nl->fc && nl->fc->rtol > 0 ? nl->fc->rtol : w->nxode ? NL_RTOL_NODE : NL_RTOL;
    double af = nl->fc && nl->fc->rtol > 0 ? nl->fc->rtol : w->nxode ? NL_RTOL_NODE : NL_ATOL;
    for (size_t b = 0; b < w->nb; b++) {
        double L = vo_body_mount_rms(p, b);
        for (size_t i = 0; i < 6; i++) {
            double tol = af * (i < 3 || !(L > 0) ? x : x / L);
            at[6 * b + i] = tol;
            at[nl->n + 6 * b + i] = tol * w1;
        }
    }
    for (size_t i = 2 * nl->n; i < nl->N; i++)
        at[i] = af * x;   /* a node's coordinate: a deflection */
    CVodeSVtolerances(nl->mem, rtol, nl->atol);   /* af: atol / x */
}

/* Output k (a body DOF, then 3 local deflections per mount) of a DOF-space vector x. */
static double output_of(const vibopt_shock *w, const double *x, size_t k)
{
    if (k < w->n)
        return x[k];
    return vo_shock_axis(w, x, (k - w->n) / 3, (int)((k - w->n) % 3));
}

static void note_value(vibopt_shock *w, size_t k, double v, double t)
{
    if (v > w->mx[k]) {
        w->mx[k] = v;
        w->tmx[k] = t;
    } else if (v < w->mn[k]) {
        w->mn[k] = v;
        w->tmn[k] = t;
    }
}

/* Rate of output k at t from the dense output; its value into *val. */
static double rate_at(vo_shock_nl *nl, size_t k, double t, double *val)
{
    CVodeGetDky(nl->mem, t, 0, nl->yi);
    const double *x = N_VGetArrayPointer(nl->yi);
    *val = output_of(nl->w, x, k);
    return output_of(nl->w, x + nl->n, k);
}

/* The zero of output k's rate in [a, b] (signs ga, gb differ) by the Illinois method;
 * notes the output's value there. */
static void refine(vo_shock_nl *nl, size_t k, double a, double b, double ga, double gb)
{
    double c = b, val = nl->out[1][k], tol = 1e-12 * fmax(fabs(b), b - a);
    int side = 0;
    for (int it = 0; it < NL_REFINE && b - a > tol; it++) {
        c = b - gb * (b - a) / (gb - ga);
        if (!(c > a && c < b))
            c = 0.5 * (a + b);
        double gc = rate_at(nl, k, c, &val);
        if (gc == 0)
            break;
        if ((gc > 0) == (ga > 0)) {
            a = c;
            ga = gc;
            if (side == -1)
                gb *= 0.5;
            side = -1;
        } else {
            b = c;
            gb = gc;
            if (side == 1)
                ga *= 0.5;
            side = 1;
        }
    }
    note_value(nl->w, k, val, c);
}

/* Outputs and rates at the step's end t1, then every crest or trough in [t0, t1] near its
 * running extreme (a body DOF keeps only its peak |y|, so both sides count against it). */
static void step_peaks(vo_shock_nl *nl, double t0, double t1)
{
    vibopt_shock *w = nl->w;
    const double *x = N_VGetArrayPointer(nl->y);
    for (size_t k = 0; k < w->nout; k++) {
        double y0 = nl->out[0][k], y1 = output_of(w, x, k);
        double v0 = nl->vel[0][k], v1 = output_of(w, x + nl->n, k);
        nl->out[1][k] = y1;
        nl->vel[1][k] = v1;
        note_value(w, k, y1, t1);
        int crest = v0 > 0 && v1 <= 0, trough = v0 < 0 && v1 >= 0;
        if (!crest && !trough)
            continue;
        double top = w->mx[k], bot = w->mn[k], ye = crest ? fmax(y0, y1) : fmin(y0, y1);
        if (k < w->n)
            top = -(bot = bot < -top ? bot : -top);
        if ((crest && ye > 0 && ye >= CREST_NEAR * top) ||
            (trough && ye < 0 && ye <= CREST_NEAR * bot))
            refine(nl, k, t0, t1, v0, v1);
    }
    double *o = nl->out[0], *v = nl->vel[0];   /* the current step becomes the previous */
    nl->out[0] = nl->out[1];
    nl->vel[0] = nl->vel[1];
    nl->out[1] = o;
    nl->vel[1] = v;
}

/* Row storage for shock idx: one row per output step up to t_end, and t_end itself. */
static vibopt_status nl_rows(vo_shock_nl *nl, vibopt_shock *w, size_t idx, const char *name)
{
    const vibopt_shock_result *r = &w->res[idx];
    size_t need = (size_t)floor(r->t_end / r->dt_output + 1e-9) + 2;
    if (need > nl->cap[idx]) {
        double *rows = realloc(nl->rows[idx], need * (nl->N + 1) * sizeof(double));
        if (!rows)
            return vo_set_error(w->errmsg, VIBOPT_ENOMEM,
                                "%s %s: out of memory for the time history", nl->what, name);
        nl->rows[idx] = rows;
        nl->cap[idx] = need;
    }
    nl->nrows[idx] = 0;
    return VIBOPT_OK;
}

static void put_row(vo_shock_nl *nl, size_t idx, double t, const double *x)
{
    double *row = nl->rows[idx] + nl->nrows[idx]++ * (nl->N + 1);
    row[0] = t;
    memcpy(row + 1, x, nl->N * sizeof(double));
}

/* Rows at the output times in (t0, t1] (the CSV's times: every dt_output from 0, then t_end
 * unless the last one sits on it); *next is the next row's index. */
static void step_rows(vo_shock_nl *nl, size_t idx, double t0, double t1, size_t *next)
{
    const vibopt_shock_result *r = &nl->w->res[idx];
    size_t nreg = (size_t)floor(r->t_end / r->dt_output + 1e-9) + 1;
    int extra = !(fabs(r->t_end - (double)(nreg - 1) * r->dt_output) < 1e-9 * r->t_end);
    while (*next < nreg + (size_t)extra) {
        double t = *next < nreg ? fmin((double)*next * r->dt_output, r->t_end) : r->t_end;
        if (t > t1)
            return;
        if (t == t1) {
            put_row(nl, idx, t, N_VGetArrayPointer(nl->y));
        } else {
            CVodeGetDky(nl->mem, fmax(t, t0), 0, nl->yi);
            put_row(nl, idx, t, N_VGetArrayPointer(nl->yi));
        }
        ++*next;
    }
}

static vibopt_status cvode_failed(vo_shock_nl *nl, vibopt_shock *w, const char *name,
                                  double t, int flag)
{
    return vo_set_error(w->errmsg, VIBOPT_ENUMERIC,
                        "%s %s: the time integration failed at t = %.6g s (CVODE %d): %s%s",
                        nl->what, name, t, flag, nl->why, nl->msg[0] ? nl->msg : "no message");
}

/* Integrate segment si from *t to its end; restarts CVODE at its start when a(t) jumps. */
static vibopt_status nl_segment(vo_shock_nl *nl, size_t idx, size_t si, double *t,
                                size_t *next, size_t *steps, const char *name)
{
    vibopt_shock *w = nl->w;
    const vo_seg *s = &w->seg[si];
    double a_prev = si ? vo_shock_seg_accel(&w->seg[si - 1], w->seg[si - 1].t1) : 0;
    double a_here = vo_shock_seg_accel(s, s->t0);
    nl->seg = s;
    if (si == 0 || a_prev != a_here || (nl->fc && nl->fc->restart)) {
        int flag = CVodeReInit(nl->mem, *t, nl->y);
        if (flag != CV_SUCCESS)
            return cvode_failed(nl, w, name, *t, flag);
    }
    CVodeSetStopTime(nl->mem, s->t1);
    while (*t < s->t1) {
        double t0 = *t;
        int flag = CVode(nl->mem, s->t1, nl->y, t, CV_ONE_STEP);
        if (flag < 0)
            return cvode_failed(nl, w, name, *t, flag);
        if (++*steps > NL_MAX_STEPS)
            return vo_set_error(w->errmsg, VIBOPT_ENUMERIC,
                                "%s %s: the time integration needs more than %d steps up to "
                                "t = %.6g s; check t_end and the stiffnesses",
                                nl->what, name, NL_MAX_STEPS, *t);
        step_rows(nl, idx, t0, *t, next);
        step_peaks(nl, t0, *t);
        if (nl->fc && nl->fc->step)
            nl->fc->step(nl->fc->step_ctx, t0, *t);
        if (flag == CV_TSTOP_RETURN)
            break;
    }
    *t = s->t1;
    return VIBOPT_OK;
}

vibopt_status vo_shock_nl_run(vibopt_shock *w, const vibopt_problem *p, size_t idx)
{
    return vo_shock_nl_integrate(w, p, idx, p->shocks[idx].name, NULL);
}

vibopt_status vo_shock_nl_integrate(vibopt_shock *w, const vibopt_problem *p, size_t idx,
                                    const char *name, const vo_shock_forcing *fc)
{
    const char *what = fc ? "event" : "shock";
    if (!w->nl && !(w->nl = nl_create(w)))
        return VO_ERR(w, VIBOPT_ENOMEM, "%s %s: out of memory for the time integration",
                      what, name);
    vo_shock_nl *nl = w->nl;
    vibopt_status st;
    nl->fc = fc;
    nl->what = what;
    nl->done[idx] = 0;
    nl->msg[0] = nl->why[0] = '\0';
    nl->w = w;
    nl->lp = vo_shock_law_problem(w, p);
    if (nl->plan_id != w->plan_id && (st = nl_mass(nl, w, name)) != VIBOPT_OK)
        return st;
    if ((st = nl_rows(nl, w, idx, name)) != VIBOPT_OK)
        return st;
    vo_internal_force(nl->lp, w->qop, nl->fop, NULL, NULL, NULL);
    nl_tolerances(nl, w, p);
    N_VConst(0, nl->y);
    for (size_t k = 0; k < w->nout; k++) {
        w->mx[k] = w->tmx[k] = w->mn[k] = w->tmn[k] = 0;
        nl->out[0][k] = nl->vel[0][k] = 0;
    }
    double t = 0;
    size_t next = 0, steps = 0;
    step_rows(nl, idx, -1, 0, &next);
    for (size_t si = 0; si < w->nseg; si++)
        if ((st = nl_segment(nl, idx, si, &t, &next, &steps, name)) != VIBOPT_OK)
            return st;
    w->res[idx].steps = steps;
    nl->done[idx] = 1;
    return VIBOPT_OK;
}

void vo_shock_nl_dense(const vibopt_shock *w, double t, int k, double *y)
{
    vo_shock_nl *nl = w->nl;
    CVodeGetDky(nl->mem, t, k, nl->yi);
    memcpy(y, N_VGetArrayPointer(nl->yi), nl->N * sizeof *y);
}

const double *vo_shock_nl_state(const vibopt_shock *w)
{
    return N_VGetArrayPointer(w->nl->y);
}

/* ---- the stored response --------------------------------------------------------------- */

const double *vo_shock_nl_rows(const vibopt_shock *w, size_t idx, size_t *nrows)
{
    *nrows = vo_shock_nl_has(w->nl, idx) ? w->nl->nrows[idx] : 0;
    return *nrows ? w->nl->rows[idx] : NULL;
}

void vo_shock_nl_response(const vibopt_shock *w, size_t idx, double t, double *q)
{
    const vo_shock_nl *nl = w->nl;
    size_t n = nl->n, stride = nl->N + 1, nr = nl->nrows[idx];
    const double *rows = nl->rows[idx];
    double dt = w->res[idx].dt_output;
    size_t i = t > 0 ? (size_t)floor(t / dt) : 0;
    if (i + 1 >= nr)
        i = nr >= 2 ? nr - 2 : 0;
    while (i > 0 && t < rows[i * stride])
        i--;
    while (i + 2 < nr && t > rows[(i + 1) * stride])
        i++;
    const double *r0 = rows + i * stride, *r1 = r0 + (nr >= 2 ? stride : 0);
    double h = r1[0] - r0[0];
    /* at a stored output time the row itself (the CSV's times): no interpolation */
    if (nr < 2 || !(h > 0) || fabs(t - r0[0]) <= 1e-9 * dt || fabs(t - r1[0]) <= 1e-9 * dt) {
        const double *r = (nr >= 2 && fabs(t - r1[0]) < fabs(t - r0[0])) ? r1 : r0;
        memcpy(q, r + 1, n * sizeof *q);
        return;
    }
    double s = fmin(fmax((t - r0[0]) / h, 0), 1), s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
           h11 = s3 - s2;
    for (size_t k = 0; k < n; k++)
        q[k] = h00 * r0[1 + k] + h10 * h * r0[1 + n + k] + h01 * r1[1 + k] +
               h11 * h * r1[1 + n + k];
}
