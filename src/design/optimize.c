/* design/optimize.c: multistart NLopt runs over a problem's design variables. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "design/optimize_impl.h"
#include "design/check_text.h"
#include "core/qmc.h"
#include "core/blas.h"

#define DEFAULT_MAXEVAL 20000
#define MIN_RUN_EVALS 50
#define CONS_TOL 1e-9

/* --- algorithms ------------------------------------------------------------------------ */

/* Algorithms that take inequality constraints themselves (NLopt reference). */
static const nlopt_algorithm takes_ineq[] = {
    NLOPT_LN_COBYLA, NLOPT_LD_MMA, NLOPT_LD_CCSAQ, NLOPT_LD_SLSQP, NLOPT_GN_ISRES,
    NLOPT_GN_ORIG_DIRECT, NLOPT_GN_ORIG_DIRECT_L, NLOPT_GN_AGS, NLOPT_LN_AUGLAG,
    NLOPT_LD_AUGLAG, NLOPT_LN_AUGLAG_EQ, NLOPT_LD_AUGLAG_EQ, NLOPT_AUGLAG, NLOPT_AUGLAG_EQ};

/* Algorithms that need a subsidiary optimiser set by the caller. */
static const nlopt_algorithm needs_local[] = {NLOPT_AUGLAG, NLOPT_AUGLAG_EQ, NLOPT_G_MLSL,
                                              NLOPT_G_MLSL_LDS};

static int in_list(nlopt_algorithm a, const nlopt_algorithm *l, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (l[i] == a)
            return 1;
    return 0;
}

static int same_name(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (toupper((unsigned char)*a) != toupper((unsigned char)*b))
            return 0;
    return *a == *b;
}

/* NLopt name (case-insensitive, optional NLOPT_ prefix) -> algorithm; -1 when unknown. */
static int algorithm_lookup(const char *name)
{
    if (strncmp(name, "NLOPT_", 6) == 0 || strncmp(name, "nlopt_", 6) == 0)
        name += 6;
    for (int i = 0; i < NLOPT_NUM_ALGORITHMS; i++)
        if (same_name(name, nlopt_algorithm_to_string((nlopt_algorithm)i)))
            return i;
    return -1;
}

static vibopt_status unknown_algorithm(vibopt_optimizer *h, const char *name)
{
    char list[VO_ERRMSG_MAX / 2 + 256] = "";
    size_t len = 0;
    for (int i = 0; i < NLOPT_NUM_ALGORITHMS && len < sizeof list; i++) {
        int m = snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "",
                         nlopt_algorithm_to_string((nlopt_algorithm)i));
        if (m > 0)
            len += (size_t)m;
    }
    if (h->opt_from_code)
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_algorithm: unknown algorithm '%s'; "
                      "expected auto or an NLopt name: %s", name, list);
    const vo_loc *l = &h->p->design.opt.loc;
    return VO_ERR(h, VIBOPT_EINPUT,
                  "%s:%d:%d: design.optimizer.algorithm: unknown algorithm '%s'; expected auto or "
                  "an NLopt name: %s", h->p->file ? h->p->file : "", l->line, l->col, name, list);
}

/* auto: derivative-free and constraint-aware, since the terms are not smooth everywhere
 * (the decoupling argmax, maxima over mounts, band edges) and most gradients would be
 * finite differences: COBYLA with constraints, BOBYQA without (COBYLA for one variable,
 * which BOBYQA does not take). */
static vibopt_status plan_algorithm(vibopt_optimizer *h)
{
    const char *name = h->opt.algorithm;
    vo_alg_plan *pl = &h->plan;
    memset(pl, 0, sizeof *pl);
    int a;
    if (name[0] == '\0' || same_name(name, "auto"))
        a = h->ng ? NLOPT_LN_COBYLA : (h->nfree >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA);
    else if ((a = algorithm_lookup(name)) < 0)
        return unknown_algorithm(h, name);
    nlopt_algorithm alg = (nlopt_algorithm)a;
    nlopt_algorithm sub = h->nfree >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA;
    pl->main = alg;
    if (in_list(alg, needs_local, sizeof needs_local / sizeof *needs_local)) {
        pl->local = sub;
        pl->has_local = 1;
    }
    if (h->ng && !in_list(alg, takes_ineq, sizeof takes_ineq / sizeof *takes_ineq)) {
        /* constraints through an augmented Lagrangian around the chosen method */
        pl->sublocal = pl->local;
        pl->has_sublocal = pl->has_local;
        pl->main = NLOPT_AUGLAG;
        pl->local = alg;
        pl->has_local = 1;
    }
    char *out = h->res.algorithm;
    size_t cap = sizeof h->res.algorithm;
    snprintf(out, cap, "%s", nlopt_algorithm_to_string(pl->main));
    if (pl->has_local)
        snprintf(out + strlen(out), cap - strlen(out), "+%s", nlopt_algorithm_to_string(pl->local));
    if (pl->has_sublocal)
        snprintf(out + strlen(out), cap - strlen(out), "+%s",
                 nlopt_algorithm_to_string(pl->sublocal));
    snprintf(h->res.requested, sizeof h->res.requested, "%s", name[0] ? name : "auto");
    return VIBOPT_OK;
}

/* --- lifecycle ------------------------------------------------------------------------ */

static int alloc_stage(vibopt_opt_stage *s, size_t nchecks)
{
    s->nchecks = nchecks;
    s->checks = calloc(nchecks ? nchecks : 1, sizeof *s->checks);
    return s->checks != NULL;
}

static int alloc_handle(vibopt_optimizer *h)
{
    size_t nv = h->nv ? h->nv : 1, ng = h->ng ? h->ng : 1;
    size_t nc = vibopt_objective_get(h->obj)->nchecks;
    h->free_mask = calloc(nv, sizeof *h->free_mask);
    h->map = calloc(nv, sizeof *h->map);
    h->x = calloc(nv, sizeof(double));
    h->lb = calloc(nv, sizeof(double));
    h->ub = calloc(nv, sizeof(double));
    h->xr = calloc(nv, sizeof(double));
    h->df = calloc(nv, sizeof(double));
    h->dg = calloc(ng * nv, sizeof(double));
    h->cx = calloc(nv, sizeof(double));
    h->cdf = calloc(nv, sizeof(double));
    h->cdg = calloc(ng * nv, sizeof(double));
    h->cg = calloc(ng, sizeof(double));
    h->tol = calloc(ng, sizeof(double));
    h->best.x = calloc(nv, sizeof(double));
    h->xcont = calloc(nv, sizeof(double));
    h->res.vars = calloc(nv, sizeof *h->res.vars);
    h->res.history = calloc(VIBOPT_HISTORY_MAX, sizeof *h->res.history);
    h->res.parts = calloc(h->p->nmounts ? h->p->nmounts : 1, sizeof *h->res.parts);
    h->design_view = vo_problem_view(h->p);
    h->cont_view = vo_problem_view(h->p);
    if (!h->free_mask || !h->map || !h->x || !h->lb || !h->ub || !h->xr || !h->df || !h->dg ||
        !h->cx || !h->cdf || !h->cdg || !h->cg || !h->tol || !h->best.x || !h->xcont ||
        !h->res.vars || !h->res.history || !h->res.parts || !h->design_view || !h->cont_view)
        return 0;
    for (size_t i = 0; i < h->ng; i++)
        h->tol[i] = CONS_TOL;
    return alloc_stage(&h->res.initial, nc) && alloc_stage(&h->res.final, nc) &&
           alloc_stage(&h->res.continuous, nc);
}

vibopt_optimizer *vibopt_optimize_create(const vibopt_problem *p, const vibopt_optimize_cfg *cfg)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(p, NULL);
    vibopt_optimizer *h = calloc(1, sizeof *h);
    if (!h)
        return NULL;
    h->p = p;
    h->opt = p->design.opt;
    if (cfg)
        h->cfg = *cfg;
    h->ex.jobs = h->cfg.jobs > 1 ? h->cfg.jobs : 1;
    h->ex.dist = h->cfg.dist;
    h->obj = vibopt_objective_create(p);
    if (!h->obj)
        goto fail;
    h->nv = vibopt_objective_nvars(h->obj);
    h->ng = vibopt_objective_ng(h->obj);
    if (!alloc_handle(h))
        goto fail;
    return h;
fail:
    vibopt_optimize_free(h);
    return NULL;
}

void vibopt_optimize_free(vibopt_optimizer *h)
{
    if (!h)
        return;
    vibopt_objective_free(h->obj);
    free(h->free_mask);
    free(h->map);
    free(h->x);
    free(h->lb);
    free(h->ub);
    free(h->xr);
    free(h->df);
    free(h->start_u);
    free(h->dg);
    free(h->cx);
    free(h->cdf);
    free(h->cdg);
    free(h->cg);
    free(h->tol);
    free(h->best.x);
    free(h->xcont);
    free(h->res.vars);
    free(h->res.history);
    free(h->res.parts);
    free(h->res.initial.checks);
    free(h->res.final.checks);
    free(h->res.continuous.checks);
    vibopt_problem_free(h->design_view);
    vibopt_problem_free(h->cont_view);
    free(h);
}

vibopt_status vibopt_optimize_check(vibopt_optimizer *h)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(h, VIBOPT_EARG);
    vo_opt_set_free(h, NULL);
    return plan_algorithm(h);
}

void vibopt_optimize_request_stop(vibopt_optimizer *h)
{
    if (!h)
        return;
    h->stop = 1;
    for (int w = 0; w < h->nworkers; w++) /* the runs under way in worker handles */
        if (h->workers[w])
            h->workers[w]->stop = 1;
}

const vibopt_optimize_result *vibopt_optimize_get(const vibopt_optimizer *h)
{
    return h ? &h->res : NULL;
}

const vibopt_problem *vibopt_optimize_design(const vibopt_optimizer *h)
{
    VO_ARG(h, NULL);
    return h->res.evaluations ? h->design_view : NULL;
}

const vibopt_problem *vibopt_optimize_continuous_design(const vibopt_optimizer *h)
{
    VO_ARG(h, NULL);
    return h->res.evaluations ? h->cont_view : NULL;
}

const char *vibopt_optimize_errmsg(const vibopt_optimizer *h)
{
    return h ? h->errmsg : VO_NO_HANDLE;
}

/* --- settings from code ------------------------------------------------------------------ */

vibopt_status vibopt_optimize_set_algorithm(vibopt_optimizer *h, const char *name)
{
    VO_ARG(h, VIBOPT_EARG);
    if (!name)
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_algorithm: no name");
    if (strlen(name) >= sizeof h->opt.algorithm)
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_algorithm: name too long: '%.80s'",
                      name);
    if (!same_name(name, "auto") && algorithm_lookup(name) < 0) {
        h->opt_from_code = 1;
        return unknown_algorithm(h, name);
    }
    snprintf(h->opt.algorithm, sizeof h->opt.algorithm, "%s", name);
    h->opt_from_code = 1;
    return VIBOPT_OK;
}

vibopt_status vibopt_optimize_set_max_evaluations(vibopt_optimizer *h, size_t n)
{
    VO_ARG(h, VIBOPT_EARG);
    if (n == 0)
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_max_evaluations: expected >= 1");
    h->opt.max_evaluations = n;
    return VIBOPT_OK;
}

vibopt_status vibopt_optimize_set_starts(vibopt_optimizer *h, size_t starts)
{
    VO_ARG(h, VIBOPT_EARG);
    if (starts > 1000000)
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_starts: expected at most 1000000, "
                      "got %zu", starts);
    h->opt.starts = starts;
    return VIBOPT_OK;
}

vibopt_status vibopt_optimize_set_jobs(vibopt_optimizer *h, int jobs)
{
    VO_ARG(h, VIBOPT_EARG);
    if (jobs < 1)
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_jobs: expected >= 1, got %d", jobs);
    h->ex.jobs = jobs;
    return VIBOPT_OK;
}

void vibopt_optimize_set_seed(vibopt_optimizer *h, unsigned long seed)
{
    VO_ARG_VOID(h);
    h->opt.seed = seed;
}

vibopt_status vibopt_optimize_set_max_time(vibopt_optimizer *h, double seconds)
{
    VO_ARG(h, VIBOPT_EARG);
    char why[VO_UNITS_ERR_MAX];
    if (!(seconds >= 0) || !isfinite(seconds))
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_max_time: expected a finite time "
                      ">= 0 s, got %g", seconds);
    if (!vo_units_plausible(VO_Q_TIME, "max_time", seconds, why, sizeof why))
        return VO_ERR(h, VIBOPT_EARG, "vibopt_optimize_set_max_time: %s", why);
    h->opt.max_time = seconds;
    return VIBOPT_OK;
}

/* --- multistart ------------------------------------------------------------------------ */

/* Start k (1-based) of the multistart: the k-th point of the start sequence scaled into the
 * bounds; fixed variables keep x0. */
static void start_point(const vibopt_optimizer *h, size_t k, const double *x0, double *x)
{
    const double *u = h->start_u + (k - 1) * h->nfree;
    memcpy(x, x0, h->nv * sizeof(double));
    for (size_t d = 0; d < h->nfree; d++)
        x[h->map[d]] = h->lb[d] + u[d] * (h->ub[d] - h->lb[d]);
}

/* The start sequence (core/qmc.h: Sobol over the free variables, rotated by the seed), all
 * starts at once so that threads and ranks can take any of them. */
static vibopt_status plan_starts(vibopt_optimizer *h)
{
    size_t ns = h->opt.starts, nf = h->nfree;
    free(h->start_u);
    h->start_u = NULL;
    if (!ns || !nf)
        return VIBOPT_OK;
    vo_qmc *q = vo_qmc_create(nf, h->opt.seed, 0);
    h->start_u = malloc(ns * nf * sizeof *h->start_u);
    if (!q || !h->start_u) {
        vo_qmc_free(q);
        return VO_ERR(h, VIBOPT_ENOMEM, "out of memory planning the start points");
    }
    for (size_t k = 0; k < ns; k++)
        vo_qmc_next(q, h->start_u + k * nf);
    vo_qmc_free(q);
    return VIBOPT_OK;
}

void vo_opt_stage_fill(vibopt_opt_stage *s, const vibopt_objective_result *r)
{
    s->objective = r->objective;
    memcpy(s->terms, r->terms, sizeof s->terms);
    s->feasible = r->feasible;
    s->max_violation = r->max_violation;
    memcpy(s->checks, r->checks, s->nchecks * sizeof *s->checks);
    s->tra = r->tra;
}

/* Upper bound of the catalogue's part combinations (catalogue.c tries 2^groups, groups at
 * most the mounts, a single combination beyond 8 groups). */
static size_t catalogue_combos(const vibopt_optimizer *h)
{
    if (!h->p->design.nparts)
        return 0;
    return h->p->nmounts <= 8 ? (size_t)1 << h->p->nmounts : 256;
}

/* max_evaluations is a hard cap on every evaluation of the optimisation: the continuous
 * search leaves a reserve for the catalogue stage (at least one evaluation per part
 * combination, at most half the budget), and each run gets an equal share of the rest. The
 * shares add up to no more than the rest, so a derivative-free run's cap never depends on
 * what the runs before it used: the multistart's runs can go side by side and each is the
 * serial loop's run (design/multistart.c). */
static void plan_budget(vibopt_optimizer *h)
{
    const vo_optimizer *o = &h->opt;
    size_t runs = o->starts + 1, budget = o->max_evaluations ? o->max_evaluations : DEFAULT_MAXEVAL;
    size_t combos = catalogue_combos(h), reserve = combos < budget / 2 ? combos : budget / 2;
    h->budget = budget - reserve;
    size_t share = h->budget / runs;
    h->run_maxeval = share > MIN_RUN_EVALS ? share : MIN_RUN_EVALS;
}

/* The catalogue's runs: what the search left, shared over the combinations. */
static void plan_catalogue_budget(vibopt_optimizer *h)
{
    const vo_optimizer *o = &h->opt;
    size_t budget = o->max_evaluations ? o->max_evaluations : DEFAULT_MAXEVAL;
    size_t used = vo_opt_evals(h), left = budget > used ? budget - used : 0;
    size_t combos = catalogue_combos(h);
    h->budget = budget;
    h->run_maxeval = combos && left / combos > 1 ? left / combos : 1;
}

/* The multistart's run k: the design as written, then the start sequence. */
static int start_setup(void *ctx, const vibopt_optimizer *h, vibopt_optimizer *target, int w,
                       size_t k, double *x)
{
    const double *x0 = ctx;
    (void)target;
    (void)w;
    if (k == 0)
        memcpy(x, x0, h->nv * sizeof(double));
    else
        start_point(h, k, x0, x);
    return 1;
}

static vibopt_status multistart(vibopt_optimizer *h, const double *x0)
{
    const vo_optimizer *o = &h->opt;
    plan_budget(h);
    h->obj->jobs = h->ex.jobs; /* the runs done on h: a robust sample over the threads */
    vibopt_status st = plan_starts(h);
    if (st != VIBOPT_OK)
        return st;
    /* threads or ranks: the same result as the loop below (design/multistart.c) */
    if (h->nfree && o->starts && h->workers) {
        vo_opt_runs runs = {o->starts + 1, start_setup, NULL, 1, 0, (void *)x0};
        return vo_opt_parallel_runs(h, &runs);
    }
    st = vo_opt_local_run(h, x0);
    double *xs = h->df; /* scratch: a run reads its start before its first evaluation */
    for (size_t k = 1; st == VIBOPT_OK && k <= o->starts && !h->stop && h->nfree; k++) {
        if (vo_opt_evals(h) >= h->budget)
            break;
        if (h->max_time > 0 && vo_opt_now() - h->t_start > h->max_time)
            break;
        start_point(h, k, x0, xs);
        st = vo_opt_local_run(h, xs);
    }
    return st;
}

static const char *reason_text(nlopt_result rc)
{
    if (rc == VO_OPT_GRADIENT_FAILED)
        return "stopped at a design whose gradient could not be computed (a difference step "
               "failed numerically)";
    switch (rc) {
    case NLOPT_SUCCESS: return "converged";
    case NLOPT_STOPVAL_REACHED: return "stop value reached";
    case NLOPT_FTOL_REACHED: return "objective tolerance (ftol) reached";
    case NLOPT_XTOL_REACHED: return "step tolerance (xtol) reached";
    case NLOPT_MAXEVAL_REACHED: return "maximum evaluations reached";
    case NLOPT_MAXTIME_REACHED: return "maximum time reached";
    case NLOPT_FORCED_STOP: return "interrupted";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    default: return "NLopt failure";
    }
}

/* --- results ----------------------------------------------------------------------------- */

/* Effective value of variable i in a design: the variable itself, except stiffness.scale
 * after the catalogue, which is the geometric-mean factor of the parts over the stiffness
 * as written. */
static double effective_value(const vibopt_optimizer *h, size_t i, const double *x,
                              const vibopt_problem *d)
{
    const vo_variable *v = &h->p->design.vars[i];
    if (v->param != VO_PARAM_K_SCALE)
        return x[i];
    double s = 0;
    size_t cnt = 0;
    for (size_t j = 0; j < v->nmounts; j++)
        for (int a = 0; a < 3; a++) {
            double k0 = h->p->mounts[v->mounts[j]].k[a], k1 = d->mounts[v->mounts[j]].k[a];
            if (k0 > 0 && k1 > 0) {
                s += log(k1 / k0);
                cnt++;
            }
        }
    return cnt ? exp(s / (double)cnt) : x[i];
}

static void fill_variables(vibopt_optimizer *h, const double *x0, const double *xf)
{
    for (size_t i = 0; i < h->nv; i++) {
        const vo_variable *v = &h->p->design.vars[i];
        vibopt_opt_variable *r = &h->res.vars[i];
        r->name = v->name;
        r->initial = x0[i];
        r->continuous = h->xcont[i];
        r->final = effective_value(h, i, xf, h->design_view);
        r->min = v->min;
        r->max = v->max;
        r->fixed = !(v->max > v->min);
        double tol = 1e-6 * (v->max - v->min);
        r->at_bound = !r->fixed && (xf[i] <= v->min + tol || xf[i] >= v->max - tol);
    }
}

/* Copy the objective's current design into view; stiffness driven by a variable is no
 * longer the part written in the file, so its part name is dropped unless catalogue. */
static void copy_design(vibopt_optimizer *h, vibopt_problem *view, int keep_parts)
{
    memcpy(view->mounts, vibopt_objective_design(h->obj)->mounts,
           h->p->nmounts * sizeof *view->mounts);
    for (size_t i = 0; !keep_parts && i < h->nv; i++) {
        const vo_variable *v = &h->p->design.vars[i];
        if (v->param >= VO_PARAM_K_U)
            for (size_t j = 0; j < v->nmounts; j++)
                view->mounts[v->mounts[j]].part = NULL;
    }
}

static vibopt_status infeasible_error(vibopt_optimizer *h)
{
    char list[VO_ERRMSG_MAX - 128] = "";
    size_t len = 0;
    const vibopt_opt_stage *s = &h->res.final;
    for (size_t k = 0; k < s->nchecks && len < sizeof list; k++) {
        const vibopt_check *c = &s->checks[k];
        if (c->satisfied)
            continue;
        char txt[256];
        vo_check_text(h->p, c, txt, sizeof txt); /* the file's units, as the console */
        int m = snprintf(list + len, sizeof list - len, "%s%s", len ? "; " : "", txt);
        if (m > 0)
            len += (size_t)m;
    }
    return VO_ERR(h, VIBOPT_EINFEASIBLE, "optimisation ended infeasible: %s",
                  len ? list : "constraint violated");
}

static void finish(vibopt_optimizer *h, const double *x0, const double *xf)
{
    vibopt_optimize_result *r = &h->res;
    vo_objective_forget(h->obj); /* the same numbers whichever handle ran the searches */
    vibopt_objective_run(h->obj, xf);
    h->evals0++; /* xf was evaluated by the search: not a new evaluation */
    vo_opt_stage_fill(&r->final, vibopt_objective_get(h->obj));
    copy_design(h, h->design_view, r->has_catalogue);
    for (size_t m = 0; m < h->p->nmounts; m++)
        r->parts[m] = h->design_view->mounts[m].part;
    fill_variables(h, x0, xf);
    r->feasible = r->final.feasible;
    r->interrupted = h->stop != 0;
    r->stop_reason = r->interrupted ? "interrupted" : reason_text(h->best_reason);
    r->evaluations = vo_opt_evals(h);
    r->time_s = vo_opt_now() - h->t_start;
    r->valid = 1;
}

static void reset_result(vibopt_optimizer *h)
{
    vibopt_optimize_result *r = &h->res;
    const vo_design *d = &h->p->design;
    h->stop = 0;
    r->valid = 0;
    h->evals0 = h->obj->nevals;
    h->next_progress = h->cfg.progress_every ? h->cfg.progress_every : 500;
    h->run_index = h->best_run = 0;
    h->best_reason = NLOPT_SUCCESS;
    h->max_time = h->opt.max_time;
    r->nhistory = 0;
    r->runs = 0;
    r->evaluations = 0;
    r->has_catalogue = 0;
    r->seed = h->opt.seed;
    r->starts = h->opt.starts;
    r->nvars = h->nv;
    r->nmounts = h->p->nmounts;
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        r->enabled[t] = d->terms[t].enabled;
        r->weights[t] = d->terms[t].weight;
    }
    memcpy(h->obj->base, h->p->mounts, h->p->nmounts * sizeof *h->obj->base);
}

/* A worker handle per thread (its own objective workspace) for the stages whose runs go
 * side by side (design/multistart.c), made once for the multistart and the catalogue. */
static vibopt_status make_workers(vibopt_optimizer *h)
{
    int nw = vo_exec_workers(&h->ex);
    if (!(h->workers = calloc((size_t)nw, sizeof *h->workers)))
        return VO_ERR(h, VIBOPT_ENOMEM, "out of memory for the workers of the parallel runs");
    h->nworkers = nw;
    for (int k = 0; k < nw; k++) {
        vibopt_optimize_cfg quiet = {0}; /* progress comes from h as the runs combine */
        if (!(h->workers[k] = vibopt_optimize_create(h->p, &quiet)))
            return VO_ERR(h, VIBOPT_ENOMEM, "out of memory for the workers of the parallel runs");
    }
    return VIBOPT_OK;
}

static void free_workers(vibopt_optimizer *h)
{
    vibopt_optimizer **w = h->workers;
    int nw = h->nworkers;
    h->nworkers = 0; /* no stop request reaches a freed worker */
    h->workers = NULL;
    for (int k = 0; w && k < nw; k++)
        vibopt_optimize_free(w[k]);
    free(w);
}

static vibopt_status run_stages(vibopt_optimizer *h);

/* 1 when h's runs can go side by side (more than one thread, or ranks). */
static int spread(const vibopt_optimizer *h)
{
    return vo_exec_workers(&h->ex) > 1 || (h->ex.dist && h->ex.dist->size > 1);
}

vibopt_status vibopt_optimize_run(vibopt_optimizer *h)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(h, VIBOPT_EARG);
    h->t_start = vo_opt_now();
    reset_result(h);
    vo_opt_set_free(h, NULL);
    vibopt_status st = plan_algorithm(h);
    if (st != VIBOPT_OK)
        return st;
    int side_by_side = (h->nfree && h->opt.starts) || h->p->design.nparts;
    if (side_by_side && spread(h) && (st = make_workers(h)) != VIBOPT_OK) {
        free_workers(h);
        return st;
    }
    st = run_stages(h);
    free_workers(h);
    return st;
}

/* The initial design, the multistart, the catalogue, the final design. */
static vibopt_status run_stages(vibopt_optimizer *h)
{
    vibopt_status st;
    const double *x0 = vibopt_objective_initial(h->obj);
    if ((st = vibopt_objective_run(h->obj, x0)) != VIBOPT_OK)
        return VO_ERR(h, st, "initial design: %s", vibopt_objective_errmsg(h->obj));
    vo_opt_stage_fill(&h->res.initial, vibopt_objective_get(h->obj));
    vo_opt_best_reset(h);
    vo_opt_consider(h, x0);
    if ((st = multistart(h, x0)) != VIBOPT_OK)
        return st;
    memcpy(h->xcont, h->best.x, h->nv * sizeof(double));
    vo_objective_forget(h->obj);
    vibopt_objective_run(h->obj, h->xcont);
    h->evals0++; /* a design already evaluated: not a new evaluation of the budget */
    vo_opt_stage_fill(&h->res.continuous, vibopt_objective_get(h->obj));
    copy_design(h, h->cont_view, 0);
    if (h->p->design.nparts && !h->stop) {
        plan_catalogue_budget(h);
        if ((st = vo_opt_catalogue(h)) != VIBOPT_OK)
            return st;
    }
    finish(h, x0, h->res.has_catalogue ? h->best.x : h->xcont);
    return h->res.feasible ? VIBOPT_OK : infeasible_error(h);
}
