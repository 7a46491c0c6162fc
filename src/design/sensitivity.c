/* design/sensitivity.c: derivatives and elasticities of a design's metrics (contract 12.1).
 * The metrics are those of the analysis the outputs report, read by the Monte Carlo's rules
 * (design/robust.c: the same names, the same largest deflection and travel use); each
 * parameter moves a copy of the design's mounts (a link's end its link too: contract 10.5),
 * and each derivative is a central difference of that analysis (a forward one for a rate of
 * zero), except the frequencies of simple modes of a linear model, whose frequencies and
 * decouplings come from the eigenvalue and eigenvector sensitivities (d(w^2)/dp =
 * phi^T dK/dp phi, dphi over the complete modal basis; dK/dp a difference of the assembled
 * K). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/sensitivity.h"
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/modal.h"
#include "vibopt/static.h"
#include "vibopt/tra.h"
#include "core/error.h"
#include "design/objective_impl.h"
#include "model/problem_impl.h"
#include "vibopt/assemble.h"
#include "solve/assemble_impl.h"
#include "solve/chol.h"
#include "core/blas.h"


/* What a parameter moves: a mount slot (no design) or a design variable. */
typedef struct sens_param {
    size_t mount;         /* no design: the mount */
    int slot;             /* no design: 0..2 rate u v w, 3..5 position x y z */
    const vo_variable *var; /* with a design: the variable (then mount/slot unused) */
    double value;         /* SI at the design */
    double step;          /* difference step */
    int forward;          /* 1: forward difference (a rate of zero) */
} sens_param;

struct vibopt_sensitivity {
    const vibopt_problem *p;
    vibopt_problem *view;     /* p with its own mounts and bodies, moved per parameter */
    vo_body *bodies;          /* the view's bodies (a link's follows its moved end) */
    vibopt_analysis *a;
    vibopt_system *sys;       /* the assembly differenced for dK/dp */
    sens_param *par;
    double *x;                /* design variables (nvars) */
    size_t nvars;
    size_t nmodes, nloads, ntra, *orders, norders;
    int travel;               /* a mount gives travel: travel use is a metric */
    unsigned sel;             /* the analyses' selection */
    double *mp, *mm;          /* metric vectors of the two sides */
    double *phi;              /* the design's mode shapes (nmodes x ndof) */
    double *omega2;           /* and eigenvalues */
    double *dK, *work;        /* dK/dp (ndof x ndof) and scratch (as large) */
    double *L, *q0, *dq;      /* linear statics: K's Cholesky factor, each load case's q, dq */
    double *gp, *gm;          /* the mounts' local deflections of q0 at p +- h (nloads x nm x 3) */
    int statics;              /* 1: the static entries come from dq = -K^-1 dK q */
    size_t ndof;
    vibopt_sensitivity_result res;
    int have;
    char errmsg[VO_ERRMSG_MAX];
};

static const char *const slot_key[6] = {"stiffness.u", "stiffness.v", "stiffness.w",
                                        "position.x",  "position.y",  "position.z"};
static const char *const slot_word[6] = {"u rate", "v rate", "w rate",
                                         "x position", "y position", "z position"};

static char *dup_printf(const char *fmt, const char *a, const char *b)
{
    int n = snprintf(NULL, 0, fmt, a, b);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s)
        snprintf(s, (size_t)n + 1, fmt, a, b);
    return s;
}

/* ---- parameters ------------------------------------------------------------------------ */

/* The mount field of variable parameter par (NULL for stiffness.scale). */
static double *var_slot(vo_mount *m, vo_param par)
{
    if (par <= VO_PARAM_POS_Z)
        return &m->pos[par - VO_PARAM_POS_X];
    if (par <= VO_PARAM_ORI_C)
        return &m->orient[par - VO_PARAM_ORI_A];
    if (par <= VO_PARAM_K_W)
        return &m->k[par - VO_PARAM_K_U];
    return NULL;
}

/* The view back at the design: p's mounts and bodies. */
static void restore(vibopt_sensitivity *s)
{
    memcpy(s->view->mounts, s->p->mounts, s->p->nmounts * sizeof *s->p->mounts);
    memcpy(s->bodies, s->p->bodies, s->p->nbodies * sizeof *s->p->bodies);
}

/* Parameter j moves a link's end (a coordinate of one of its bushings): the link's body,
 * its other bushing's axis and its inertia move with it, so M does too. */
static int moves_link(const vibopt_sensitivity *s, size_t j)
{
    const sens_param *q = &s->par[j];
    return !q->var && q->slot >= 3 && s->p->mounts[q->mount].link_end;
}

/* Move the view's mounts to the design with parameter j at value v (the others as p). A
 * coordinate of a link's bushing is the link's end: the link is placed again from its two
 * ends (contract 10.5), as the file with that end moved would place it. */
static void apply(vibopt_sensitivity *s, size_t j, double v)
{
    vo_mount *mt = s->view->mounts;
    restore(s);
    const sens_param *q = &s->par[j];
    if (!q->var) {
        vo_mount *m = &mt[q->mount];
        double *f = q->slot < 3 ? &m->k[q->slot] : &m->pos[q->slot - 3];
        *f = v;
        if (moves_link(s, j)) {
            size_t from = m->link_end == 1 ? q->mount : q->mount - 1;
            vo_link_place(&s->bodies[m->body], &mt[from], &mt[from + 1]);
        }
        return;
    }
    for (size_t i = 0; i < q->var->nmounts; i++) {
        vo_mount *m = &mt[q->var->mounts[i]];
        double *f = var_slot(m, q->var->param);
        if (f)
            *f = q->var->signs[i] * v;
        else /* a factor on the rates: from the design's value to v */
            for (int a = 0; a < 3; a++)
                m->k[a] *= v / q->value;
    }
}

/* The difference step: 1e-6 of a rate, 1e-6 of max(|x|, 1 m) for a coordinate, 1e-6 of a
 * variable's range (1e-7 of max(|x|, 1e-3) without one); a rate of zero steps forward by
 * 1e-6 of the mount's largest rate (1 N/m when it has none). */
static void step_of(const vibopt_sensitivity *s, sens_param *q)
{
    q->forward = 0;
    if (q->var) {
        double range = q->var->max - q->var->min;
        q->step = range > 0 ? 1e-6 * range : 1e-7 * fmax(fabs(q->value), 1e-3);
        int rate = q->var->param >= VO_PARAM_K_U;
        q->forward = rate && q->value - q->step <= 0;
        return;
    }
    if (q->slot >= 3) {
        q->step = 1e-6 * fmax(fabs(q->value), 1.0);
        return;
    }
    const double *k = s->p->mounts[q->mount].k;
    double big = fmax(fmax(k[0], k[1]), k[2]);
    q->step = q->value > 0 ? 1e-6 * q->value : 1e-6 * (big > 0 ? big : 1.0);
    q->forward = !(q->value > 0);
}

static int make_params(vibopt_sensitivity *s)
{
    const vibopt_problem *p = s->p;
    size_t n = s->nvars ? s->nvars : 6 * p->nmounts;
    vibopt_sensitivity_result *r = &s->res;
    r->nparams = n;
    s->par = calloc(n ? n : 1, sizeof *s->par);
    r->params = calloc(n ? n : 1, sizeof *r->params);
    r->param_labels = calloc(n ? n : 1, sizeof *r->param_labels);
    r->param_value = calloc(n ? n : 1, sizeof *r->param_value);
    if (!s->par || !r->params || !r->param_labels || !r->param_value)
        return 0;
    for (size_t j = 0; j < n; j++) {
        sens_param *q = &s->par[j];
        if (s->nvars) {
            q->var = &p->design.vars[j];
            q->value = s->x[j];
            r->params[j] = dup_printf("%s%s", q->var->name, "");
            r->param_labels[j] = dup_printf("%s%s", q->var->name, "");
        } else {
            q->mount = j / 6;
            q->slot = (int)(j % 6);
            const vo_mount *m = &p->mounts[q->mount];
            q->value = q->slot < 3 ? m->k[q->slot] : m->pos[q->slot - 3];
            r->params[j] = dup_printf("mounts[%s].%s", m->name, slot_key[q->slot]);
            r->param_labels[j] = dup_printf("%s %s", m->name, slot_word[q->slot]);
        }
        if (!r->params[j] || !r->param_labels[j])
            return 0;
        r->param_value[j] = q->value;
        step_of(s, q);
    }
    return 1;
}

/* ---- metrics --------------------------------------------------------------------------- */

static int any_travel(const vibopt_problem *q)
{
    for (size_t m = 0; m < q->nmounts; m++)
        if (q->mounts[m].has_travel)
            return 1;
    return 0;
}

static size_t metric_count(const vibopt_sensitivity *s)
{
    return 2 * s->nmodes + s->nloads * (s->travel ? 2u : 1u) + s->ntra + s->norders;
}

/* The metrics' names, in the table's order (the Monte Carlo's names, contract 8). */
static int name_metrics(vibopt_sensitivity *s)
{
    const vibopt_problem *p = s->p;
    size_t k = 0;
    char **nm = s->res.metrics;
    char buf[48];
    for (size_t r = 0; r < s->nmodes; r++) {
        snprintf(buf, sizeof buf, "mode%zu", r + 1);
        nm[k++] = dup_printf("%s.%s", buf, "frequency_hz");
        nm[k++] = dup_printf("%s.%s", buf, "decoupling");
    }
    for (size_t l = 0; l < s->nloads; l++) {
        nm[k++] = dup_printf("static.%s.%s", p->loads[l].name, "max_deflection");
        if (s->travel)
            nm[k++] = dup_printf("static.%s.%s", p->loads[l].name, "max_travel_used");
    }
    if (s->ntra)
        nm[k++] = dup_printf("tra.%s%s", "roll_mode_angle", "");
    for (size_t o = 0; o < s->norders; o++)
        nm[k++] = dup_printf("order.%s.%s", p->harmonics[s->orders[o]].name, "max_mount_force");
    for (size_t i = 0; i < k; i++)
        if (!nm[i])
            return 0;
    return 1;
}

/* Largest mount force amplitude of a sweep over mounts and local axes (N). */
static double sweep_force(const vibopt_harmonic_result *h)
{
    double f = 0;
    for (size_t m = 0; m < h->nmounts; m++)
        for (int a = 0; a < 3; a++)
            f = fmax(f, h->mounts[m].peak_force[a]);
    return f;
}

/* The metrics of analysis a of the view into out. */
static vibopt_status evaluate_with(vibopt_sensitivity *s, vibopt_analysis *a, double *out)
{
    vibopt_status st = vibopt_analysis_run(a, s->view);
    if (st != VIBOPT_OK)
        return VO_ERR(s, st, "%s", vibopt_analysis_errmsg(a));
    const vibopt_modes *m = vibopt_analysis_modes(a);
    size_t k = 0;
    if (m->n != s->nmodes)
        return VO_ERR(s, VIBOPT_ENUMERIC, "the number of modes changed with a parameter");
    for (size_t r = 0; r < s->nmodes; r++) {
        out[k++] = m->freq_hz[r];
        out[k++] = m->decoupling[r];
    }
    for (size_t l = 0; l < s->nloads; l++) {
        const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), l);
        double def = 0, trav = 0;
        for (size_t j = 0; j < s->p->nmounts; j++) {
            def = fmax(def, vo_mount_deflection(c, j));
            for (int ax = 0; ax < 3; ax++)
                trav = fmax(trav, fabs(c->mounts[j].travel_used[ax]));
        }
        out[k++] = def;
        if (s->travel)
            out[k++] = trav;
    }
    if (s->ntra) {
        const vibopt_tra *t = vibopt_analysis_tra(a);
        if (!t)
            return VO_ERR(s, VIBOPT_ENUMERIC, "the torque roll axis could not be computed");
        out[k++] = t->roll_mode_angle;
    }
    for (size_t o = 0; o < s->norders; o++)
        out[k++] = sweep_force(vibopt_harmonic_get(vibopt_analysis_harmonic(a), s->orders[o]));
    for (size_t i = 0; i < k; i++)
        if (!isfinite(out[i]))
            return VO_ERR(s, VIBOPT_ENUMERIC, "metric %s is not finite", s->res.metrics[i]);
    return VIBOPT_OK;
}

/* The metrics of the analysis of the view's mounts into out. */
static vibopt_status evaluate(vibopt_sensitivity *s, double *out)
{
    return evaluate_with(s, s->a, out);
}

/* The same with a link's end moved: the link's body (its mass matrix, which an analysis
 * factors once when it is created) as the view has it now, in an analysis of its own. */
static vibopt_status evaluate_moved(vibopt_sensitivity *s, double *out)
{
    vibopt_analysis *a = vibopt_analysis_create(s->view);
    if (!a)
        return VO_ERR(s, VIBOPT_ENOMEM, "out of memory");
    vibopt_analysis_select(a, s->sel);
    vibopt_status st = evaluate_with(s, a, out);
    vibopt_analysis_free(a);
    return st;
}

/* ---- analytic frequencies -------------------------------------------------------------- */

/* The eigenvalue sensitivity holds where K is the mounts' linear rates: no curves, no
 * dynamic rates (an attachment's included: contract 10.6), no operating point. */
static int linear_model(const vibopt_problem *p)
{
    if (p->operating_point != VO_NONE || vo_problem_has_dynamic(p))
        return 0;
    for (size_t m = 0; m < p->nmounts; m++)
        if (p->mounts[m].nonlinear)
            return 0;
    return 1;
}

static int mode_simple(const vibopt_modes *m, size_t r)
{
    double tol = 1e-6 * fmax(fabs(m->omega2[r]), 1e-9);
    return (r == 0 || m->omega2[r] - m->omega2[r - 1] > tol) &&
           (r + 1 == m->n || m->omega2[r + 1] - m->omega2[r] > tol);
}

/* The assembled K of the view into out (n x n). */
static vibopt_status assembled_k(vibopt_sensitivity *s, double *out)
{
    vibopt_status st = vibopt_system_run(s->sys, s->view);
    if (st == VIBOPT_OK)
        memcpy(out, s->sys->K, s->ndof * s->ndof * sizeof *out);
    return st;
}

/* dK/dp_j: the central (forward) difference of the assembled K (every rate, rotational ones
 * and links included, as the modal solve sees them): exact for rates (K is linear in them)
 * and coordinates (quadratic), O(h^2) for angles. */
static vibopt_status stiffness_derivative(vibopt_sensitivity *s, size_t j)
{
    const sens_param *q = &s->par[j];
    size_t nn = s->ndof * s->ndof;
    apply(s, j, q->value + q->step);
    vibopt_status st = assembled_k(s, s->dK);
    apply(s, j, q->forward ? q->value : q->value - q->step);
    if (st != VIBOPT_OK || (st = assembled_k(s, s->work)) != VIBOPT_OK)
        return VO_ERR(s, st, "%s: assembly failed", s->res.params[j]);
    double den = q->forward ? q->step : 2 * q->step;
    for (size_t i = 0; i < nn; i++)
        s->dK[i] = (s->dK[i] - s->work[i]) / den;
    return VIBOPT_OK;
}

/* y = A x, A n x n column-major. */
static void matvec(const double *A, const double *x, double *y, size_t n)
{
    for (size_t r = 0; r < n; r++) {
        double acc = 0;
        for (size_t c = 0; c < n; c++)
            acc += A[c * n + r] * x[c];
        y[r] = acc;
    }
}

static double dot(const double *a, const double *b, size_t n)
{
    double acc = 0;
    for (size_t i = 0; i < n; i++)
        acc += a[i] * b[i];
    return acc;
}

/* Entry e (parameter j) becomes the analytic value a unless it is grossly off the central
 * difference already there (more than 1e-3 relative, beyond 1e-6 of elasticity): then the
 * model holds something the eigen-sensitivity does not see, and the difference stays. */
static void take_analytic(vibopt_sensitivity *s, size_t e, size_t j, double a)
{
    vibopt_sensitivity_result *r = &s->res;
    double c = r->derivative[e], m = r->metric_value[e / r->nparams], p = r->param_value[j];
    double floor = 1e-6 * fabs(m / (p != 0 ? p : 1));
    if (!isfinite(a) || fabs(a - c) > 1e-3 * fmax(fabs(a), fabs(c)) + floor)
        return;
    r->derivative[e] = a;
    r->analytic[e] = 1;
}

/* Mode md's frequency and decoupling derivatives in column j (a simple mode; M does not
 * move with a mount, phi mass-normalised over the complete basis of modes):
 * d(w_r^2) = phi_r^T dK phi_r, df_r = d(w_r^2) / (8 pi^2 f_r), dphi_r = sum over s != r of
 * phi_s (phi_s^T dK phi_r) / (w_r^2 - w_s^2), and the decoupling (the dominant DOF k's KED
 * phi_k (M phi)_k) moves by dphi_k (M phi)_k + phi_k (M dphi)_k. */
static void mode_derivatives(vibopt_sensitivity *s, const vibopt_modes *m, size_t md, size_t j)
{
    size_t n = s->ndof, k = m->dominant[md];
    vibopt_sensitivity_result *r = &s->res;
    const double *phi = s->phi + md * n, *M = s->sys->M;
    double *w = s->work, *dphi = w + n, *mp = dphi + n, *mdp = mp + n;
    matvec(s->dK, phi, w, n);
    double dw2 = dot(phi, w, n), f = r->metric_value[2 * md];
    for (size_t i = 0; i < n; i++)
        dphi[i] = 0;
    for (size_t o = 0; o < n; o++) {
        if (o == md)
            continue;
        const double *ps = s->phi + o * n;
        double c = dot(ps, w, n) / (s->omega2[md] - s->omega2[o]);
        for (size_t i = 0; i < n; i++)
            dphi[i] += c * ps[i];
    }
    matvec(M, phi, mp, n);
    matvec(M, dphi, mdp, n);
    size_t ef = 2 * md * r->nparams + j, ed = ef + r->nparams;
    take_analytic(s, ef, j, dw2 / (8 * VO_PI * VO_PI * f));
    take_analytic(s, ed, j, dphi[k] * mp[k] + phi[k] * mdp[k]);
}

/* The mounts' local deflections of every load case's q0 for the view's mounts into g. */
static void local_deflections(vibopt_sensitivity *s, double *g)
{
    size_t nm = s->view->nmounts;
    for (size_t l = 0; l < s->nloads; l++)
        for (size_t jm = 0; jm < nm; jm++)
            vo_mount_local(s->view, &s->view->mounts[jm], s->q0 + l * s->ndof,
                           g + 3 * (l * nm + jm));
}

/* Linear statics at the design (the analysis holds it): K's factor and each q, when the
 * static solve's mount deflections are the local maps of q (else statics stay differences). */
static void plan_statics(vibopt_sensitivity *s)
{
    size_t n = s->ndof, nm = s->view->nmounts;
    const vibopt_system *sys = vibopt_analysis_system(s->a);
    const vibopt_static *w = vibopt_analysis_static(s->a);
    s->statics = 0;
    if (!s->nloads || !sys || sys->n != n || !(vibopt_analysis_valid(s->a) & VIBOPT_ANALYSIS_STATIC))
        return;
    memcpy(s->L, sys->K, n * n * sizeof *s->L);
    if (vo_chol_factor(n, s->L) != 0)
        return;
    for (size_t l = 0; l < s->nloads; l++)
        memcpy(s->q0 + l * n, vibopt_static_get(w, l)->q, n * sizeof *s->q0);
    local_deflections(s, s->gp);
    for (size_t l = 0; l < s->nloads; l++)
        for (size_t jm = 0; jm < nm; jm++) {
            const double *d = vibopt_static_get(w, l)->mounts[jm].deflection;
            const double *g = s->gp + 3 * (l * nm + jm);
            for (int a = 0; a < 3; a++)
                if (!(fabs(g[a] - d[a]) <= 1e-9 * fabs(d[a]) + 1e-15))
                    return;
        }
    s->statics = 1;
}

/* Column j's static entries: dq = -K^-1 dK q per load case, each mount's local deflection
 * moving by G dq plus (for a parameter of its own) dG q (a difference of the local map at
 * fixed q: exact for coordinates, on which G is linear); the largest deflection |d| and
 * travel use |d_a / limit| differentiated at their active mount and axis. */
static vibopt_status analytic_statics(vibopt_sensitivity *s, size_t j)
{
    const sens_param *q = &s->par[j];
    size_t n = s->ndof, nm = s->view->nmounts;
    vibopt_sensitivity_result *r = &s->res;
    const vibopt_static *w = vibopt_analysis_static(s->a);
    apply(s, j, q->value + q->step);
    local_deflections(s, s->gp);
    apply(s, j, q->forward ? q->value : q->value - q->step);
    local_deflections(s, s->gm);
    apply(s, j, q->value);
    double den = q->forward ? q->step : 2 * q->step;
    size_t row = 2 * s->nmodes;
    for (size_t l = 0; l < s->nloads; l++, row += s->travel ? 2u : 1u) {
        matvec(s->dK, s->q0 + l * n, s->dq, n);
        for (size_t i = 0; i < n; i++)
            s->dq[i] = -s->dq[i];
        if (vo_chol_solve(n, 1, s->L, s->dq) != 0)
            return VO_ERR(s, VIBOPT_ENUMERIC, "%s: the static solve failed", r->params[j]);
        const vibopt_static_case *c = vibopt_static_get(w, l);
        double best = -1, dbest = 0, tbest = -1, dtbest = 0;
        for (size_t jm = 0; jm < nm; jm++) {
            const double *d = c->mounts[jm].deflection, *tu = c->mounts[jm].travel_used;
            double dd[3], len = vo_mount_deflection(c, jm);
            vo_mount_local(s->view, &s->view->mounts[jm], s->dq, dd);
            const double *gp = s->gp + 3 * (l * nm + jm), *gm = s->gm + 3 * (l * nm + jm);
            for (int a = 0; a < 3; a++)
                dd[a] += (gp[a] - gm[a]) / den;
            if (len > best) {
                best = len;
                dbest = len > 0 ? (d[0] * dd[0] + d[1] * dd[1] + d[2] * dd[2]) / len : 0;
            }
            for (int a = 0; a < 3; a++)
                if (fabs(tu[a]) > tbest) {
                    tbest = fabs(tu[a]);
                    dtbest = d[a] != 0 ? (tu[a] > 0 ? 1 : -1) * tu[a] / d[a] * dd[a] : 0;
                }
        }
        take_analytic(s, row * r->nparams + j, j, dbest);
        if (s->travel)
            take_analytic(s, (row + 1) * r->nparams + j, j, dtbest);
    }
    return VIBOPT_OK;
}

/* The analytic entries of column j: every simple mode of positive frequency (not for a
 * link's end, which moves M and the loads' points too: its differences stay). */
static vibopt_status analytic_modes(vibopt_sensitivity *s, const vibopt_modes *m, size_t j)
{
    if (moves_link(s, j))
        return VIBOPT_OK;
    vibopt_status st = stiffness_derivative(s, j);
    if (st != VIBOPT_OK)
        return st;
    /* back to the design (its M, for the KED) */
    apply(s, j, s->par[j].value);
    if ((st = vibopt_system_run(s->sys, s->view)) != VIBOPT_OK)
        return VO_ERR(s, st, "assembly failed");
    for (size_t md = 0; md < s->nmodes; md++)
        if (mode_simple(m, md) && s->res.metric_value[2 * md] > 0)
            mode_derivatives(s, m, md, j);
    return s->statics ? analytic_statics(s, j) : VIBOPT_OK;
}

/* ---- the run --------------------------------------------------------------------------- */

static void free_result(vibopt_sensitivity_result *r)
{
    for (size_t j = 0; r->params && j < r->nparams; j++) {
        free(r->params[j]);
        free(r->param_labels[j]);
    }
    for (size_t i = 0; r->metrics && i < r->nmetrics; i++)
        free(r->metrics[i]);
    free(r->params);
    free(r->param_labels);
    free(r->param_value);
    free(r->metrics);
    free(r->metric_value);
    free(r->derivative);
    free(r->elasticity);
    free(r->analytic);
    memset(r, 0, sizeof *r);
}

vibopt_sensitivity *vibopt_sensitivity_create(const vibopt_problem *p, const double *x)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    if (!p)
        return NULL;
    vibopt_sensitivity *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->p = p;
    s->nvars = p->design.present ? p->design.nvars : 0;
    s->x = malloc((s->nvars ? s->nvars : 1) * sizeof *s->x);
    s->view = vo_problem_view(p);
    s->bodies = malloc((p->nbodies ? p->nbodies : 1) * sizeof *s->bodies);
    if (s->view && s->bodies) {
        memcpy(s->bodies, p->bodies, p->nbodies * sizeof *s->bodies);
        s->view->bodies = s->bodies;
    }
    s->a = s->view && s->bodies ? vibopt_analysis_create(s->view) : NULL;
    s->sys = s->view && s->bodies ? vibopt_system_create(s->view) : NULL;
    if (!s->x || !s->a || !s->sys) {
        vibopt_sensitivity_free(s);
        return NULL;
    }
    for (size_t i = 0; i < s->nvars; i++)
        s->x[i] = x ? x[i] : p->design.vars[i].initial;
    return s;
}

void vibopt_sensitivity_free(vibopt_sensitivity *s)
{
    if (!s)
        return;
    free_result(&s->res);
    vibopt_analysis_free(s->a);
    vibopt_system_free(s->sys);
    vibopt_problem_free(s->view);
    free(s->bodies);
    free(s->par);
    free(s->x);
    free(s->orders);
    free(s->mp);
    free(s->mm);
    free(s->phi);
    free(s->omega2);
    free(s->dK);
    free(s->work);
    free(s->L);
    free(s->q0);
    free(s->dq);
    free(s->gp);
    free(s->gm);
    free(s);
}

/* The table's shape from the analysis of the design itself. */
static vibopt_status plan(vibopt_sensitivity *s)
{
    const vibopt_problem *p = s->p;
    unsigned sel = VIBOPT_ANALYSIS_MODES | VIBOPT_ANALYSIS_STATIC;
    s->orders = malloc((p->nharmonics ? p->nharmonics : 1) * sizeof *s->orders);
    if (!s->orders || !make_params(s))
        return VO_ERR(s, VIBOPT_ENOMEM, "out of memory");
    for (size_t h = 0; h < p->nharmonics; h++)
        if (p->harmonics[h].is_order)
            s->orders[s->norders++] = h;
    if (s->norders)
        sel |= VIBOPT_ANALYSIS_HARMONIC;
    vibopt_analysis_select(s->a, sel);
    s->sel = sel;
    restore(s);
    vibopt_status st = vibopt_analysis_run(s->a, s->view);
    if (st != VIBOPT_OK)
        return VO_ERR(s, st, "%s", vibopt_analysis_errmsg(s->a));
    const vibopt_modes *m = vibopt_analysis_modes(s->a);
    s->nmodes = m->n;
    s->ndof = m->n;
    s->nloads = p->nloads;
    s->travel = any_travel(p);
    s->ntra = vibopt_analysis_tra(s->a) != NULL;
    vibopt_sensitivity_result *r = &s->res;
    size_t nm = metric_count(s), np = r->nparams, ne = nm * np;
    r->nmetrics = nm;
    r->metrics = calloc(nm ? nm : 1, sizeof *r->metrics);
    r->metric_value = calloc(nm ? nm : 1, sizeof *r->metric_value);
    r->derivative = calloc(ne ? ne : 1, sizeof *r->derivative);
    r->elasticity = calloc(ne ? ne : 1, sizeof *r->elasticity);
    r->analytic = calloc(ne ? ne : 1, 1);
    s->mp = malloc((nm ? nm : 1) * sizeof *s->mp);
    s->mm = malloc((nm ? nm : 1) * sizeof *s->mm);
    size_t nn = s->ndof * s->ndof > 4 * s->ndof ? s->ndof * s->ndof : 4 * s->ndof;
    s->phi = malloc((nn ? nn : 1) * sizeof *s->phi);
    s->omega2 = malloc((s->nmodes ? s->nmodes : 1) * sizeof *s->omega2);
    s->dK = malloc((nn ? nn : 1) * sizeof *s->dK);
    s->work = malloc((nn ? nn : 1) * sizeof *s->work);
    size_t nq = s->nloads * s->ndof, ng = 3 * s->nloads * p->nmounts;
    s->L = malloc((nn ? nn : 1) * sizeof *s->L);
    s->q0 = malloc((nq ? nq : 1) * sizeof *s->q0);
    s->dq = malloc((s->ndof ? s->ndof : 1) * sizeof *s->dq);
    s->gp = malloc((ng ? ng : 1) * sizeof *s->gp);
    s->gm = malloc((ng ? ng : 1) * sizeof *s->gm);
    if (!r->metrics || !r->metric_value || !r->derivative || !r->elasticity || !r->analytic ||
        !s->mp || !s->mm || !s->phi || !s->omega2 || !s->dK || !s->work || !s->L || !s->q0 ||
        !s->dq || !s->gp || !s->gm || !name_metrics(s))
        return VO_ERR(s, VIBOPT_ENOMEM, "out of memory");
    memcpy(s->phi, m->phi, s->nmodes * s->ndof * sizeof *s->phi);
    memcpy(s->omega2, m->omega2, s->nmodes * sizeof *s->omega2);
    return VIBOPT_OK;
}

/* Column j: the central (forward) difference of every metric. */
static vibopt_status column(vibopt_sensitivity *s, size_t j)
{
    sens_param *q = &s->par[j];
    vibopt_sensitivity_result *r = &s->res;
    vibopt_status (*eval)(vibopt_sensitivity *, double *) = moves_link(s, j) ? evaluate_moved
                                                                             : evaluate;
    apply(s, j, q->value + q->step);
    vibopt_status st = eval(s, s->mp);
    if (st == VIBOPT_OK && !q->forward) {
        apply(s, j, q->value - q->step);
        st = eval(s, s->mm);
    } else if (st == VIBOPT_OK) {
        memcpy(s->mm, r->metric_value, r->nmetrics * sizeof *s->mm);
    }
    if (st != VIBOPT_OK)
        return VO_ERR(s, st, "%s moved by %g: %.900s", r->params[j], q->step, s->errmsg);
    double den = q->forward ? q->step : 2 * q->step;
    for (size_t i = 0; i < r->nmetrics; i++)
        r->derivative[i * r->nparams + j] = (s->mp[i] - s->mm[i]) / den;
    return VIBOPT_OK;
}

vibopt_status vibopt_sensitivity_run(vibopt_sensitivity *s)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(s, VIBOPT_EARG);
    s->have = 0;
    s->errmsg[0] = '\0';
    free_result(&s->res);
    free(s->par);
    free(s->orders);
    free(s->mp);
    free(s->mm);
    free(s->phi);
    free(s->omega2);
    free(s->dK);
    free(s->work);
    free(s->L);
    free(s->q0);
    free(s->dq);
    free(s->gp);
    free(s->gm);
    s->par = NULL, s->orders = NULL, s->mp = s->mm = s->phi = s->omega2 = s->dK = s->work = NULL;
    s->L = s->q0 = s->dq = s->gp = s->gm = NULL;
    s->statics = 0;
    s->norders = 0;
    vibopt_status st = plan(s);
    vibopt_sensitivity_result *r = &s->res;
    if (st == VIBOPT_OK) {
        restore(s);
        st = evaluate(s, r->metric_value);
    }
    for (size_t j = 0; st == VIBOPT_OK && j < r->nparams; j++)
        st = column(s, j);
    if (st != VIBOPT_OK)
        return st;
    if (linear_model(s->p) && s->sys->n == s->ndof) {
        /* the design's modes again (the columns left the last perturbation's) */
        restore(s);
        if ((st = evaluate(s, s->mp)) != VIBOPT_OK)
            return st;
        plan_statics(s);
        for (size_t j = 0; st == VIBOPT_OK && j < r->nparams; j++)
            st = analytic_modes(s, vibopt_analysis_modes(s->a), j);
        if (st != VIBOPT_OK)
            return st;
    }
    for (size_t i = 0; i < r->nmetrics; i++)
        for (size_t j = 0; j < r->nparams; j++) {
            size_t e = i * r->nparams + j;
            double m = r->metric_value[i];
            r->elasticity[e] = m != 0 ? r->param_value[j] / m * r->derivative[e] : NAN;
        }
    restore(s);
    s->have = 1;
    return VIBOPT_OK;
}

const vibopt_sensitivity_result *vibopt_sensitivity_get(const vibopt_sensitivity *s)
{
    return s && s->have ? &s->res : NULL;
}

const char *vibopt_sensitivity_errmsg(const vibopt_sensitivity *s)
{
    return s ? s->errmsg : VO_NO_HANDLE;
}
