/* design/local.c: one local NLopt run over the free design variables, and the best design seen. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "design/optimize_impl.h"

double vo_opt_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* --- evaluation and the NLopt callbacks -------------------------------------------------- */

size_t vo_opt_evals(const vibopt_optimizer *h) { return h->obj->nevals - h->evals0; }

void vo_opt_best_reset(vibopt_optimizer *h)
{
    h->best.have = 0;
    h->best.feasible = 0;
    h->best.f = HUGE_VAL;
    h->best.viol = HUGE_VAL;
}

static void history_push(vibopt_optimizer *h)
{
    vibopt_optimize_result *r = &h->res;
    if (r->nhistory >= VIBOPT_HISTORY_MAX)
        return;
    vibopt_opt_point *pt = &r->history[r->nhistory++];
    pt->evaluation = vo_opt_evals(h);
    pt->objective = h->best.f;
    pt->feasible = h->best.feasible;
    pt->max_violation = h->best.viol;
}

void vo_opt_consider(vibopt_optimizer *h, const double *x)
{
    const vibopt_objective_result *r = vibopt_objective_get(h->obj);
    vo_best *b = &h->best;
    if (r->status != VIBOPT_OK || !isfinite(r->objective))
        return;
    int better = !b->have || (r->feasible && (!b->feasible || r->objective < b->f)) ||
                 (!r->feasible && !b->feasible && r->max_violation < b->viol);
    if (!better)
        return;
    b->have = 1;
    b->feasible = r->feasible;
    b->f = r->objective;
    b->viol = r->max_violation;
    memcpy(b->x, x, h->nv * sizeof(double));
    h->best_run = h->run_index;
    history_push(h);
}

int vo_opt_reason_is_runs(const vibopt_optimizer *h)
{
    return h->best.have && (h->best_run == h->run_index || (h->best_run == 0 && h->run_index == 1));
}

/* Reduced x -> full vector h->x, clamped into the bounds. */
static void expand(vibopt_optimizer *h, const double *xr)
{
    for (size_t i = 0; i < h->nfree; i++) {
        const vo_variable *v = &h->p->design.vars[h->map[i]];
        h->x[h->map[i]] = fmin(fmax(xr[i], v->min), v->max);
    }
}

static void progress(vibopt_optimizer *h)
{
    size_t ev = vo_opt_evals(h);
    if (!h->cfg.progress || ev < h->next_progress)
        return;
    size_t every = h->cfg.progress_every ? h->cfg.progress_every : 500;
    while (h->next_progress <= ev)
        h->next_progress += every;
    h->cfg.progress(h->cfg.progress_user, ev, h->best.f);
}

/* Evaluate at reduced xr (with gradients when asked) unless cached. */
static void evaluate(vibopt_optimizer *h, const double *xr, int grad)
{
    size_t nf = h->nfree, ng = h->ng;
    if (h->cvalid && (!grad || h->cgrad) && memcmp(xr, h->cx, nf * sizeof(double)) == 0)
        return;
    /* a finite-difference gradient costs up to 2 + 2 nf evaluations (objective.c) */
    size_t cost = grad ? 2 + 2 * nf : 1;
    if (vo_opt_evals(h) + cost > h->budget) { /* the budget is spent: end the run, evaluate nothing */
        h->budget_hit = 1;
        if (h->cur)
            nlopt_force_stop(h->cur);
        h->cf = HUGE_VAL;
        h->cvalid = 0;
        return;
    }
    expand(h, xr);
    if (grad) {
        /* a gradient whose difference steps failed part-way carries no information: zero
         * it rather than hand NLopt a half-filled one; at a design that itself evaluates
         * (its difference steps failed) the run ends there, said as such, instead of
         * NLopt taking the zero for a stationary point (a failed design is a penalty's
         * plateau, where the zero is its slope) */
        if (vibopt_objective_gradient(h->obj, h->x, h->free_mask, h->df, h->dg) != VIBOPT_OK) {
            memset(h->df, 0, h->nv * sizeof *h->df);
            memset(h->dg, 0, ng * h->nv * sizeof *h->dg);
            if (vibopt_objective_get(h->obj)->status == VIBOPT_OK && h->cur) {
                h->grad_failed = 1;
                nlopt_force_stop(h->cur);
            }
        }
        for (size_t i = 0; i < nf; i++) {
            h->cdf[i] = h->df[h->map[i]];
            for (size_t k = 0; k < ng; k++)
                h->cdg[k * nf + i] = h->dg[k * h->nv + h->map[i]];
        }
    } else {
        vibopt_objective_run(h->obj, h->x);
    }
    const vibopt_objective_result *r = vibopt_objective_get(h->obj);
    h->cf = isfinite(r->objective) ? r->objective : HUGE_VAL;
    memcpy(h->cg, r->g, ng * sizeof(double));
    memcpy(h->cx, xr, nf * sizeof(double));
    h->cvalid = 1;
    h->cgrad = grad;
    vo_opt_consider(h, h->x);
    progress(h);
}

static void check_stop(vibopt_optimizer *h)
{
    if (h->stop && h->cur)
        nlopt_force_stop(h->cur);
}

static double nl_objective(unsigned n, const double *x, double *grad, void *data)
{
    vibopt_optimizer *h = data;
    check_stop(h);
    evaluate(h, x, grad != NULL);
    if (grad)
        memcpy(grad, h->cdf, n * sizeof(double));
    return h->cf;
}

static void nl_constraints(unsigned m, double *res, unsigned n, const double *x, double *grad,
                           void *data)
{
    vibopt_optimizer *h = data;
    check_stop(h);
    evaluate(h, x, grad != NULL);
    memcpy(res, h->cg, m * sizeof(double));
    if (grad)
        memcpy(grad, h->cdg, (size_t)m * n * sizeof(double));
}

/* --- one local run -------------------------------------------------------------------- */

static nlopt_opt make_sub(vibopt_optimizer *h, nlopt_algorithm a, unsigned n)
{
    const vo_optimizer *o = &h->opt;
    nlopt_opt s = nlopt_create(a, n);
    if (!s)
        return NULL;
    nlopt_set_xtol_rel(s, o->xtol_rel > 0 ? o->xtol_rel : VO_OPT_XTOL);
    nlopt_set_ftol_rel(s, o->ftol_rel > 0 ? o->ftol_rel : VO_OPT_FTOL);
    size_t used = vo_opt_evals(h), left = h->budget > used ? h->budget - used : 0;
    size_t cap = h->run_maxeval < left ? h->run_maxeval : left;
    nlopt_set_maxeval(s, (int)(cap > 0 ? cap : 1));
    return s;
}

/* The configured top-level optimiser for n free variables. */
static nlopt_opt build(vibopt_optimizer *h, unsigned n)
{
    const vo_alg_plan *pl = &h->plan;
    nlopt_opt opt = make_sub(h, pl->main, n);
    if (!opt)
        return NULL;
    if (pl->has_local) {
        nlopt_opt loc = make_sub(h, pl->local, n);
        nlopt_opt sub = pl->has_sublocal ? make_sub(h, pl->sublocal, n) : NULL;
        if (loc && sub)
            nlopt_set_local_optimizer(loc, sub);
        if (loc)
            nlopt_set_local_optimizer(opt, loc);
        nlopt_destroy(sub);
        nlopt_destroy(loc);
    }
    nlopt_set_lower_bounds(opt, h->lb);
    nlopt_set_upper_bounds(opt, h->ub);
    nlopt_set_min_objective(opt, nl_objective, h);
    if (h->ng)
        nlopt_add_inequality_mconstraint(opt, (unsigned)h->ng, nl_constraints, h, h->tol);
    double left = h->max_time > 0 ? h->max_time - (vo_opt_now() - h->t_start) : 0;
    if (h->max_time > 0)
        nlopt_set_maxtime(opt, left > 1e-3 ? left : 1e-3);
    return opt;
}

vibopt_status vo_opt_local_run(vibopt_optimizer *h, const double *x0)
{
    memcpy(h->x, x0, h->nv * sizeof(double));
    h->res.runs++;
    vo_objective_forget(h->obj); /* a run's evaluations depend on its start alone */
    if (h->nfree == 0) {
        vibopt_objective_run(h->obj, h->x);
        vo_opt_consider(h, h->x);
        return VIBOPT_OK;
    }
    for (size_t i = 0; i < h->nfree; i++) {
        const vo_variable *v = &h->p->design.vars[h->map[i]];
        h->xr[i] = fmin(fmax(x0[h->map[i]], v->min), v->max);
    }
    nlopt_opt opt = build(h, (unsigned)h->nfree);
    if (!opt)
        return VO_ERR(h, VIBOPT_ENOMEM, "out of memory creating the NLopt optimiser");
    nlopt_srand(h->opt.seed);
    h->cvalid = 0;
    h->cur = opt;
    h->run_index++;
    double f = 0;
    nlopt_result rc = nlopt_optimize(opt, h->xr, &f);
    h->cur = NULL;
    if (rc == NLOPT_FORCED_STOP && h->grad_failed && !h->stop)
        rc = VO_OPT_GRADIENT_FAILED; /* our own stop where no gradient is to be had */
    else if (rc == NLOPT_FORCED_STOP && h->budget_hit && !h->stop)
        rc = NLOPT_MAXEVAL_REACHED; /* our own stop at the budget, not an interruption */
    h->budget_hit = 0;
    h->grad_failed = 0;
    if (vo_opt_reason_is_runs(h))
        h->best_reason = rc;
    vibopt_status st = VIBOPT_OK;
    if (rc == NLOPT_INVALID_ARGS) /* e.g. an algorithm this NLopt build lacks (STOGO, AGS) */
        st = VO_ERR(h, VIBOPT_EINPUT, "%s:%d:%d: design.optimizer.algorithm: NLopt cannot run %s "
                    "on this problem (%s)", h->p->file ? h->p->file : "", h->p->design.opt.loc.line,
                    h->p->design.opt.loc.col, h->res.algorithm,
                    nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "invalid arguments");
    nlopt_destroy(opt);
    return st;
}

/* --- free variables -------------------------------------------------------------------- */

void vo_opt_set_free(vibopt_optimizer *h, const int *fixed_extra)
{
    h->nfree = 0;
    for (size_t i = 0; i < h->nv; i++) {
        const vo_variable *v = &h->p->design.vars[i];
        h->free_mask[i] = v->max > v->min && !(fixed_extra && fixed_extra[i]);
        if (!h->free_mask[i])
            continue;
        h->lb[h->nfree] = v->min;
        h->ub[h->nfree] = v->max;
        h->map[h->nfree++] = i;
    }
}

