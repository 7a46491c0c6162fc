/* study/pareto.c: epsilon-constraint Pareto sweep between two objective terms (NLopt COBYLA
 * on the objective module: minimise term x subject to the file's constraints and
 * term y <= epsilon, epsilon stepped from y at the x-optimum down to y's own minimum). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <nlopt.h>
#include "vibopt/objective.h"
#include "core/fileio.h"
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
        if (w->evals % 50 == 0) {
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

/* One local optimisation from x (updated in place). */
static void solve(sweep *w, double *x, int minimise, int bounded, double eps)
{
    w->minimise = minimise;
    w->bounded = bounded;
    w->eps = eps;
    w->have_last = 0;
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

static vibopt_status store_point(sweep *w, vibopt_study_point *pt, const double *x, double eps,
                                 size_t evals)
{
    w->have_last = 0;
    const vibopt_objective_result *r = at(w, x);
    pt->index = (size_t)(pt - w->s->res.points) + 1;
    pt->status = r->status;
    pt->epsilon = eps;
    pt->x = r->terms[w->s->def->x];
    pt->y = r->terms[w->s->def->y];
    pt->objective = r->objective;
    pt->feasible = r->feasible && pt->y <= eps + 1e-6 * fmax(1, fabs(eps));
    pt->evaluations = evals;
    pt->vars = malloc(w->n * sizeof *pt->vars);
    if (!pt->vars)
        return VIBOPT_ENOMEM;
    memcpy(pt->vars, x, w->n * sizeof *x);
    return VIBOPT_OK;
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
 * from the y-anchor (which satisfies y <= eps) and keep the better. */
static void solve_point(sweep *w, double *x, const double *xa, double *tmp, double eps)
{
    const vo_study_def *d = w->s->def;
    solve(w, x, d->x, 1, eps);
    double sx = score(w, x, eps);
    if (sx < 1e12 || vo_study_stopped(w->s))
        return;
    memcpy(tmp, xa, w->n * sizeof *tmp);
    solve(w, tmp, d->x, 1, eps);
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
            memcpy(a->vars, b->vars, n * sizeof *a->vars);
        }
}

/* The anchors, then each epsilon from y(x-optimum) down to min y, warm-started. */
static vibopt_status run_sweep(sweep *w, vibopt_study *s)
{
    const vo_study_def *d = s->def;
    double *x = malloc(3 * w->n * sizeof *x), *xa = x + w->n, *tmp = xa + w->n;
    if (!x)
        return VIBOPT_ENOMEM;
    memcpy(x, vibopt_objective_initial(w->o), w->n * sizeof *x);
    memcpy(xa, x, w->n * sizeof *x);
    vibopt_status st = VIBOPT_OK;
    vo_study_begin_item(s, d->nvariants, "pareto anchors");
    w->best = NAN;
    solve(w, xa, d->y, 0, 0);               /* min y alone */
    double ymin = at(w, xa)->terms[d->y];
    solve(w, x, d->x, 0, 0);                /* min x alone */
    double ymax = at(w, x)->terms[d->y];
    if (ymax < ymin)
        ymax = ymin;
    w->yscale = fmax(ymax - ymin, 1e-9 * fmax(1, fabs(ymax)));
    for (size_t i = 0; st == VIBOPT_OK && i < d->points; i++) {
        char name[32];
        snprintf(name, sizeof name, "pareto-%zu", i + 1);
        vo_study_begin_item(s, d->nvariants + i, name);
        w->e0 = w->evals;
        w->best = NAN;
        double eps = ymax - (ymax - ymin) * (double)i / (double)(d->points - 1);
        if (i > 0)
            solve_point(w, x, xa, tmp, eps);
        if (vo_study_stopped(s)) {
            st = VIBOPT_EINTERRUPTED;
            break;
        }
        st = store_point(w, &s->res.points[s->res.npoints], x, eps, w->evals - w->e0);
        if (st == VIBOPT_OK)
            s->res.npoints++;
        s->prog.evaluations = w->evals - w->e0;
        if (s->res.npoints) /* a failed first point leaves none to show */
            s->prog.best = s->res.points[s->res.npoints - 1].x;
        s->prog.finished = 1;
        vo_study_report(s);
    }
    dominance_pass(&s->res, w->n);
    free(x);
    return st;
}

/* The verdict column of pareto.csv, in words. */
static void verdict_text(const vibopt_study_result *r, const vo_pareto_verdict *v, char *buf,
                         size_t size)
{
    const vibopt_study_point *by = &r->points[v->by];
    switch (v->why) {
    case VO_PARETO_KEPT:
        snprintf(buf, size, "%s", r->pareto_status == VIBOPT_PARETO_FRONT ? "on the front"
                                  : r->pareto_status == VIBOPT_PARETO_FLAT
                                      ? "on the front (one goal flat: practically no conflict)"
                                      : "kept; no front: one design is best for both goals");
        break;
    case VO_PARETO_INFEASIBLE: snprintf(buf, size, "dropped: infeasible"); break;
    case VO_PARETO_DUPLICATE:
        snprintf(buf, size, "dropped: the same design as point %zu", by->index);
        break;
    default: snprintf(buf, size, "dropped: dominated by point %zu", by->index); break;
    }
}

/* Every swept point with its verdict (r->points still holds the whole sweep). */
static vibopt_status write_csv(const vibopt_study *s, const vibopt_problem *q,
                               const vo_pareto_verdict *v, char *err)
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
        char why[96];
        verdict_text(r, &v[i], why, sizeof why);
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
static vibopt_status finish_front(vibopt_study *s, const vibopt_problem *q, char *err)
{
    vibopt_study_result *r = &s->res;
    vo_pareto_verdict *v = calloc(r->npoints ? r->npoints : 1, sizeof *v);
    if (!v)
        return vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    r->pareto_status = vo_pareto_front(r->points, r->npoints, r->nvars, v, &r->pareto_counts);
    vibopt_status st = write_csv(s, q, v, err);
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
        st = run_sweep(&w, s);
        vibopt_status cs = finish_front(s, q, err);
        if (st == VIBOPT_OK)
            st = cs;
    }
    sweep_free(&w);
    vibopt_problem_free(q);
    if (st != VIBOPT_OK && st != VIBOPT_EINTERRUPTED)
        vo_set_error(s->errmsg, st, "%s", err);
    return st;
}
