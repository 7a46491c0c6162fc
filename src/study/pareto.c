/* study/pareto.c: epsilon-constraint Pareto sweep between two objective terms (NLopt COBYLA
 * on the objective module: minimise term x subject to the file's constraints and
 * term y <= epsilon, epsilon stepped from y at the x-optimum down to y's own minimum). */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <nlopt.h>
#include "vibopt/objective.h"
#include "core/fileio.h"
#include "core/parallel.h"
#include "design/objective_impl.h"
#include "design/check_text.h"
#include "report/report_impl.h"
#include "study/study_impl.h"
#include "study/study_run_impl.h"

typedef struct sweep {
    vibopt_study *s;
    vibopt_objective *o;
    nlopt_opt opt;
    size_t n, ng;
    int minimise;             /* term minimised */
    int bounded;              /* 1: term y <= eps is a constraint */
    double eps, yscale;
    size_t evals, e0;          /* evaluations so far; at the start of this point */
    double best;               /* best term x of a feasible design at this point */
    double *last;             /* x of the last evaluation (n) */
    int have_last;
    int quiet;                /* 1: no progress reports (points side by side) */
} sweep;

/* Evaluate at x unless x was the last point (COBYLA asks f and g at the same x). */
static const vibopt_objective_result *at(sweep *w, const double *x)
{
    if (!w->have_last || memcmp(x, w->last, w->n * sizeof *x) != 0) {
        vibopt_objective_run(w->o, x);
        memcpy(w->last, x, w->n * sizeof *x);
        w->have_last = 1;
        w->evals++;
        const vibopt_objective_result *r = vibopt_objective_get(w->o);
        const vo_study_def *d = w->s->def;
        if (r->status == VIBOPT_OK && r->feasible && (!w->bounded || r->terms[d->y] <= w->eps) &&
            (isnan(w->best) || r->terms[d->x] < w->best))
            w->best = r->terms[d->x];
        if (w->evals % 50 == 0 && !w->quiet) {
            w->s->prog.evaluations = w->evals - w->e0;
            w->s->prog.best = w->best;
            vo_study_report(w->s);
        }
        if (vo_study_stopped(w->s))
            nlopt_force_stop(w->opt);
    }
    return vibopt_objective_get(w->o);
}

static double f_obj(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    sweep *w = data;
    const vibopt_objective_result *r = at(w, x);
    return r->status == VIBOPT_OK ? r->terms[w->minimise] : 1e6;
}

static void f_cons(unsigned m, double *g, unsigned n, const double *x, double *grad, void *data)
{
    (void)m;
    (void)n;
    (void)grad;
    sweep *w = data;
    const vibopt_objective_result *r = at(w, x);
    for (size_t i = 0; i < w->ng; i++)
        g[i] = r->g[i];
    if (w->bounded)
        g[w->ng] = (r->terms[w->s->def->y] - w->eps) / w->yscale;
}

/* One local optimisation from x (updated in place) of at most cap evaluations (0: none). */
static void solve(sweep *w, double *x, int minimise, int bounded, double eps, size_t cap)
{
    if (!cap)
        return;
    w->minimise = minimise;
    w->bounded = bounded;
    w->eps = eps;
    w->have_last = 0;
    vo_objective_forget(w->o); /* a point's run depends on its start alone (any worker) */
    nlopt_remove_inequality_constraints(w->opt);
    nlopt_set_min_objective(w->opt, f_obj, w);
    unsigned m = (unsigned)(w->ng + (size_t)bounded);
    if (m) {
        double *tol = calloc(m, sizeof *tol);
        if (tol)
            nlopt_add_inequality_mconstraint(w->opt, m, f_cons, w, tol);
        free(tol);
    }
    double f;
    nlopt_set_maxeval(w->opt, cap > INT_MAX ? INT_MAX : (int)cap);
    nlopt_optimize(w->opt, x, &f);
}

static vibopt_status sweep_init(sweep *w, vibopt_study *s, const vibopt_problem *q)
{
    memset(w, 0, sizeof *w);
    w->s = s;
    w->o = vibopt_objective_create(q);
    if (!w->o)
        return VIBOPT_ENOMEM;
    w->n = vibopt_objective_nvars(w->o);
    w->ng = vibopt_objective_ng(w->o);
    w->opt = nlopt_create(NLOPT_LN_COBYLA, (unsigned)w->n);
    w->last = calloc(w->n ? w->n : 1, sizeof *w->last);
    if (!w->opt || !w->last || !w->n)
        return w->n ? VIBOPT_ENOMEM : VIBOPT_EINPUT;
    double *lb = calloc(2 * w->n, sizeof *lb);
    if (!lb)
        return VIBOPT_ENOMEM;
    for (size_t i = 0; i < w->n; i++) {
        lb[i] = q->design.vars[i].min;
        lb[w->n + i] = q->design.vars[i].max;
    }
    nlopt_set_lower_bounds(w->opt, lb);
    nlopt_set_upper_bounds(w->opt, lb + w->n);
    free(lb);
    nlopt_set_maxeval(w->opt, (int)s->def->max_evaluations);
    nlopt_set_xtol_rel(w->opt, 1e-6);
    return VIBOPT_OK;
}

static void sweep_free(sweep *w)
{
    nlopt_destroy(w->opt);
    vibopt_objective_free(w->o);
    free(w->last);
}

/* Rank of the design at x for epsilon eps: feasible ones first, then by term x. */
static double score(sweep *w, const double *x, double eps)
{
    w->have_last = 0;
    const vibopt_objective_result *r = at(w, x);
    double y = r->terms[w->s->def->y], v = r->terms[w->s->def->x];
    int ok = r->status == VIBOPT_OK && r->feasible && y <= eps + 1e-6 * fmax(1, fabs(eps));
    return ok ? v : 1e12 + r->max_violation + fmax(0, y - eps);
}

/* Minimise x under y <= eps from the previous point; when that ends infeasible, try again
 * from the y-anchor (which satisfies y <= eps) and keep the better. Every evaluation, the
 * searches' and the scores', within budget (contract part three: budgets are hard caps):
 * the second search gets what the first left. */
static void solve_point(sweep *w, double *x, const double *xa, double *tmp, double eps,
                        size_t budget)
{
    const vo_study_def *d = w->s->def;
    size_t e0 = w->evals;
    solve(w, x, d->x, 1, eps, budget > 1 ? budget - 1 : 0); /* 1 left for its score */
    double sx = score(w, x, eps);
    size_t used = w->evals - e0;
    if (sx < 1e12 || vo_study_stopped(w->s) || used + 2 > budget)
        return;
    memcpy(tmp, xa, w->n * sizeof *tmp);
    solve(w, tmp, d->x, 1, eps, budget - used - 1);
    if (score(w, tmp, eps) < sx)
        memcpy(x, tmp, w->n * sizeof *x);
}

/* A local optimiser can miss: any design found at another epsilon that satisfies this
 * point's bound and is better in x replaces the point's own (the front is then monotone). */
static void dominance_pass(vibopt_study_result *r, size_t n)
{
    for (size_t i = 0; i < r->npoints; i++)
        for (size_t j = 0; j < r->npoints; j++) {
            vibopt_study_point *a = &r->points[i], *b = &r->points[j];
            double tol = 1e-6 * fmax(1, fabs(a->epsilon));
            if (j == i || !b->feasible || b->y > a->epsilon + tol ||
                (a->feasible && b->x >= a->x))
                continue;
            a->x = b->x;
            a->y = b->y;
            a->objective = b->objective;
            a->feasible = 1;
            a->why_infeasible = 0;
            memcpy(a->vars, b->vars, n * sizeof *a->vars);
        }
}

/* The check violated the most (its scaled excess), 0 when none is. */
static size_t worst_check(const vibopt_objective_result *r)
{
    size_t k = 0;
    double worst = -INFINITY;
    for (size_t i = 0; i < r->nchecks; i++) {
        const vibopt_check *c = &r->checks[i];
        double scale = fabs(c->limit) > 0 ? fabs(c->limit) : 1;
        double v = (strcmp(c->bound, "min") == 0 ? c->limit - c->value : c->value - c->limit) /
                   scale;
        if (!c->satisfied && v > worst) {
            worst = v;
            k = i;
        }
    }
    return k;
}

/* A point's row: status, epsilon, x, y, objective, feasible, evaluations, why infeasible,
 * the check violated the most, the design. */
enum { P_ST, P_EPS, P_X, P_Y, P_OBJ, P_FEAS, P_EVALS, P_WHY, P_CHECK, P_VARS };

/* The points side by side: each starts from the x-anchor (and, when that ends infeasible,
 * from the y-anchor), so a point does not depend on the one before it. */
typedef struct points_ctx {
    vibopt_study *s;
    const vibopt_problem *q;
    sweep *w;                 /* per worker; [0] is the anchors' own sweep */
    int *ready;
    const double *xx, *xa;    /* the anchors: minimum of x alone, minimum of y alone */
    double ymin, ymax, yscale;
    size_t width;
    size_t x_evals;           /* the x-anchor's search: point 1's (it is point 1's design) */
} points_ctx;

static sweep *point_sweep(points_ctx *c, int wk)
{
    sweep *w = &c->w[wk];
    if (!c->ready[wk]) {
        if (sweep_init(w, c->s, c->q) != VIBOPT_OK)
            return NULL;
        w->yscale = c->yscale;
        c->ready[wk] = 1;
    }
    w->quiet = vo_study_parallel(c->s);
    return w;
}

static vibopt_status point_item(void *ctx, size_t i, int wk, double *row, char *msg)
{
    points_ctx *c = ctx;
    const vo_study_def *d = c->s->def;
    sweep *w = point_sweep(c, wk);
    if (!w)
        return vo_set_error(msg, VIBOPT_ENOMEM, "Pareto sweep: cannot set up the objective");
    double *x = row + P_VARS, *tmp = malloc((w->n ? w->n : 1) * sizeof *tmp);
    if (!tmp)
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    if (!w->quiet) {
        char name[32];
        snprintf(name, sizeof name, "pareto-%zu", i + 1);
        vo_study_begin_item(c->s, d->nvariants + i, name);
    }
    size_t e0 = w->e0 = w->evals;
    w->best = NAN;
    double eps = c->ymax - (c->ymax - c->ymin) * (double)i / (double)(d->points - 1);
    memcpy(x, c->xx, w->n * sizeof *x);
    if (i > 0) /* one evaluation kept back for the point's own, below */
        solve_point(w, x, c->xa, tmp, eps, d->max_evaluations - 1);
    free(tmp);
    if (vo_study_stopped(c->s))
        return vo_set_error(msg, VIBOPT_EINTERRUPTED, "interrupted");
    w->have_last = 0;
    const vibopt_objective_result *r = at(w, x);
    row[P_ST] = r->status;
    row[P_EPS] = eps;
    row[P_X] = r->terms[d->x];
    row[P_Y] = r->terms[d->y];
    row[P_OBJ] = r->objective;
    int above = !(row[P_Y] <= eps + 1e-6 * fmax(1, fabs(eps)));
    row[P_FEAS] = r->feasible && !above;
    row[P_EVALS] = (double)(w->evals - e0 + (i == 0 ? c->x_evals : 0));
    row[P_WHY] = r->status != VIBOPT_OK ? 1 : !r->feasible ? 2 : above ? 3 : 0;
    row[P_CHECK] = (double)worst_check(r);
    return VIBOPT_OK;
}

/* The progress record of a finished point (points side by side). */
static void point_done(void *ctx, size_t i, const double *row)
{
    points_ctx *c = ctx;
    vibopt_study *s = c->s;
    if (vo_study_parallel(s)) {
        char name[32];
        snprintf(name, sizeof name, "pareto-%zu", i + 1);
        vo_study_begin_item(s, s->def->nvariants + i, name);
    }
    s->prog.evaluations = (size_t)row[P_EVALS];
    s->prog.best = row[P_X];
    s->prog.finished = 1;
    vo_study_report(s);
}

/* The points up to the first that failed, from their rows, in order. */
static vibopt_status keep_points(vibopt_study *s, const double *rows, size_t width, size_t n,
                                 size_t nvars, vibopt_status st)
{
    for (size_t i = 0; i < n; i++) {
        const double *row = rows + i * width;
        if (st != VIBOPT_OK && row[P_EVALS] < 0)
            break; /* the failed point: the serial sweep ends there too */
        vibopt_study_point *pt = &s->res.points[s->res.npoints];
        pt->index = s->res.npoints + 1;
        pt->status = (vibopt_status)(int)row[P_ST];
        pt->epsilon = row[P_EPS];
        pt->x = row[P_X];
        pt->y = row[P_Y];
        pt->objective = row[P_OBJ];
        pt->feasible = row[P_FEAS] != 0;
        pt->evaluations = (size_t)row[P_EVALS];
        pt->why_infeasible = (int)row[P_WHY];
        /* the check's index only where a constraint made it infeasible */
        pt->violated = pt->why_infeasible == 2 ? (size_t)row[P_CHECK] : VIBOPT_NOT_FOUND;
        pt->vars = malloc((nvars ? nvars : 1) * sizeof *pt->vars);
        if (!pt->vars)
            return VIBOPT_ENOMEM;
        memcpy(pt->vars, row + P_VARS, nvars * sizeof *pt->vars);
        s->res.npoints++;
    }
    return st;
}

static vibopt_status run_points(points_ctx *c, int nw)
{
    size_t n = c->s->def->points;
    double *rows = malloc(n * c->width * sizeof *rows);
    c->ready = calloc((size_t)nw, sizeof *c->ready);
    sweep *ws = calloc((size_t)nw, sizeof *ws);
    if (!rows || !c->ready || !ws) {
        free(rows);
        free(c->ready);
        free(ws);
        return VIBOPT_ENOMEM;
    }
    ws[0] = *c->w;            /* the anchors' sweep is worker 0's */
    c->ready[0] = 1;
    sweep *anchors = c->w;
    c->w = ws;
    for (size_t i = 0; i < n; i++)
        rows[i * c->width + P_EVALS] = -1; /* not run */
    vo_exec ex = {c->s->cfg.jobs, c->s->cfg.dist};
    char msg[VO_ERRMSG_MAX] = "";
    vibopt_status st = vo_map_notify(&ex, n, c->width, point_item, point_done, c, rows, msg);
    if (st != VIBOPT_OK && st != VIBOPT_EINTERRUPTED)
        vo_set_error(c->s->errmsg, st, "%s", msg);
    st = keep_points(c->s, rows, c->width, n, anchors->n, st);
    *anchors = ws[0];
    for (int k = 1; k < nw; k++)
        if (c->ready[k])
            sweep_free(&ws[k]);
    free(ws);
    free(c->ready);
    free(rows);
    return st;
}

/* The anchors, then each epsilon from y(x-optimum) down to min y. */
static vibopt_status run_sweep(sweep *w, vibopt_study *s, const vibopt_problem *q)
{
    const vo_study_def *d = s->def;
    double *x = malloc(2 * w->n * sizeof *x), *xa = x + w->n;
    if (!x)
        return VIBOPT_ENOMEM;
    memcpy(x, vibopt_objective_initial(w->o), w->n * sizeof *x);
    memcpy(xa, x, w->n * sizeof *x);
    vo_study_begin_item(s, d->nvariants, "pareto anchors");
    w->best = NAN;
    size_t B = d->max_evaluations;
    solve(w, xa, d->y, 0, 0, B - 1);        /* min y alone, then its own evaluation */
    double ymin = at(w, xa)->terms[d->y];
    size_t e0 = w->evals;
    solve(w, x, d->x, 0, 0, B - 2);         /* min x alone: point 1, whose own evaluation */
    double ymax = at(w, x)->terms[d->y];    /* comes after */
    if (ymax < ymin)
        ymax = ymin;
    w->yscale = fmax(ymax - ymin, 1e-9 * fmax(1, fabs(ymax)));
    vo_exec ex = {s->cfg.jobs, s->cfg.dist};
    points_ctx c = {s, q, w, NULL, x, xa, ymin, ymax, w->yscale, P_VARS + w->n, w->evals - e0};
    vibopt_status st = run_points(&c, vo_exec_workers(&ex));
    dominance_pass(&s->res, w->n);
    free(x);
    return st;
}

/* Why a point is infeasible, in words: the analysis failed, a constraint (the one violated
 * the most, checks: the objective's checks, any evaluation's) or y above epsilon. */
static void infeasible_text(const vibopt_study_result *r, const vibopt_study_point *pt,
                            const vibopt_objective_result *checks, char *buf, size_t size)
{
    char lab[160] = "a constraint";
    if (checks && pt->violated < checks->nchecks) {
        const vibopt_check *c = &checks->checks[pt->violated];
        char l[128];
        vo_check_label(c, l, sizeof l);
        snprintf(lab, sizeof lab, "%s %s", l, c->bound);
    }
    switch (pt->why_infeasible) {
    case 1: snprintf(buf, size, "dropped: failed (%s)", vibopt_strerror(pt->status)); break;
    case 2: snprintf(buf, size, "dropped: infeasible: %s violated", lab); break;
    case 3:
        snprintf(buf, size, "dropped: infeasible: %s %.4g above epsilon %.4g",
                 vibopt_term_name(r->pareto_y), pt->y, pt->epsilon);
        break;
    default: snprintf(buf, size, "dropped: a goal could not be computed"); break;
    }
}

/* The verdict column of pareto.csv, in words (pt: the point judged). */
static void verdict_text(const vibopt_study_result *r, const vibopt_study_point *pt,
                         const vo_pareto_verdict *v, const vibopt_objective_result *checks,
                         char *buf, size_t size)
{
    const vibopt_study_point *by = &r->points[v->by];
    switch (v->why) {
    case VO_PARETO_KEPT:
        snprintf(buf, size, "%s", r->pareto_status == VIBOPT_PARETO_FRONT ? "on the front"
                                  : r->pareto_status == VIBOPT_PARETO_FLAT
                                      ? "on the front (one goal flat: practically no conflict)"
                                      : "kept; no front: one design is best for both goals");
        break;
    case VO_PARETO_INFEASIBLE: infeasible_text(r, pt, checks, buf, size); break;
    case VO_PARETO_DUPLICATE:
        snprintf(buf, size, "dropped: the same design as point %zu", by->index);
        break;
    default: snprintf(buf, size, "dropped: dominated by point %zu", by->index); break;
    }
}

/* Every swept point with its verdict (r->points still holds the whole sweep). */
static vibopt_status write_csv(const vibopt_study *s, const vibopt_problem *q,
                               const vo_pareto_verdict *v, const vibopt_objective_result *checks,
                               char *err)
{
    vo_outfile o;
    const vibopt_study_result *r = &s->res;
    vibopt_status st = vo_outfile_open(&o, s->cfg.dir, "pareto.csv", err);
    if (st != VIBOPT_OK)
        return st;
    fprintf(o.f, "point,epsilon,%s,%s,objective,feasible,evaluations,front",
            vibopt_term_name(r->pareto_x), vibopt_term_name(r->pareto_y));
    for (size_t j = 0; j < q->design.nvars; j++)
        fprintf(o.f, ",%s", q->design.vars[j].name);
    fputc('\n', o.f);
    for (size_t i = 0; i < r->npoints; i++) {
        const vibopt_study_point *pt = &r->points[i];
        char why[256];
        verdict_text(r, pt, &v[i], checks, why, sizeof why);
        fprintf(o.f, "%zu,%.10g,%.10g,%.10g,%.10g,%d,%zu,%s", pt->index, pt->epsilon, pt->x,
                pt->y, pt->objective, pt->feasible, pt->evaluations, why);
        for (size_t j = 0; j < q->design.nvars; j++)
            fprintf(o.f, ",%.10g", pt->vars[j]);
        fputc('\n', o.f);
    }
    return vo_outfile_commit(&o, err);
}

static int by_x(const void *a, const void *b)
{
    const vibopt_study_point *p = a, *q = b;
    return p->x < q->x ? -1 : p->x > q->x ? 1 : (p->index > q->index) - (p->index < q->index);
}

/* Keep the front in r->points, by increasing x (so by decreasing y). */
static void keep_front(vibopt_study_result *r, const vo_pareto_verdict *v)
{
    size_t k = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        if (v[i].why != VO_PARETO_KEPT) {
            free(r->points[i].vars);
            continue;
        }
        r->points[k++] = r->points[i];
    }
    r->npoints = k;
    qsort(r->points, k, sizeof *r->points, by_x);
}

/* Filter the sweep to its front, write pareto.csv (every swept point and its verdict). */
static vibopt_status finish_front(vibopt_study *s, const vibopt_problem *q,
                                  const vibopt_objective_result *checks, char *err)
{
    vibopt_study_result *r = &s->res;
    vo_pareto_verdict *v = calloc(r->npoints ? r->npoints : 1, sizeof *v);
    if (!v)
        return vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    r->pareto_status = vo_pareto_front(r->points, r->npoints, r->nvars, v, &r->pareto_counts);
    vo_exec ex = {1, s->cfg.dist};
    vibopt_status st = vo_exec_writer(&ex) ? write_csv(s, q, v, checks, err) : VIBOPT_OK; /* rank 0 */
    keep_front(r, v);
    free(v);
    return st;
}

vibopt_status vo_study_pareto(vibopt_study *s)
{
    char err[VO_ERRMSG_MAX] = "";
    vibopt_problem *q = NULL;
    sweep w;
    memset(&w, 0, sizeof w);
    vibopt_study_result *r = &s->res;
    r->has_pareto = 1;
    r->pareto_x = s->def->x;
    r->pareto_y = s->def->y;
    r->pareto_variant = s->def->variants[s->def->variant].name;
    vibopt_status st = vo_study_load(s, s->def->variant, &q, err);
    if (st == VIBOPT_OK && !q->design.present)
        st = vo_set_error(err, VIBOPT_EINPUT, "variant %s has no design: section",
                          r->pareto_variant);
    r->points = st == VIBOPT_OK ? calloc(s->def->points, sizeof *r->points) : NULL;
    r->var_names = st == VIBOPT_OK ? calloc(q->design.nvars + 1, sizeof *r->var_names) : NULL;
    if (st == VIBOPT_OK && (!r->points || !r->var_names))
        st = vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    if (st == VIBOPT_OK && (st = sweep_init(&w, s, q)) != VIBOPT_OK)
        vo_set_error(err, st, "Pareto sweep: cannot set up the objective");
    if (st == VIBOPT_OK) {
        r->nvars = w.n;
        for (size_t j = 0; j < w.n; j++)
            r->var_names[j] = s->p->design.nvars == w.n ? s->p->design.vars[j].name : "?";
        st = run_sweep(&w, s, q);
        vibopt_status cs = finish_front(s, q, vibopt_objective_get(w.o), err);
        if (st == VIBOPT_OK)
            st = cs;
    }
    sweep_free(&w);
    vibopt_problem_free(q);
    if (st != VIBOPT_OK && st != VIBOPT_EINTERRUPTED)
        vo_set_error(s->errmsg, st, "%s", err);
    return st;
}
