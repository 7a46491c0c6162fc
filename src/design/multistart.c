/* design/multistart.c: a stage's local runs (the multistart's starts, the catalogue's part
 * combinations) spread over threads and MPI ranks, with the result of the serial loop bit
 * for bit.
 *
 * Each run goes in a worker handle of its own (its own objective and NLopt state) as if
 * it were the first run: the same caps, the whole budget left. The rows are then combined
 * in run order into the master handle: a run's improvements of its own best are replayed
 * against the global best (the order "better" is strict and transitive, so exactly those
 * that improved the global best in the serial loop do so here), its evaluations added to
 * the count. A run whose serial twin would have seen a smaller budget (the runs before it
 * used what it needs), a failed run and a run whose history does not fit its row are run
 * again on the master handle with the serial loop's own state: the outcome never depends
 * on the number of threads or ranks, only the time does. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "design/optimize_impl.h"

/* A start's row: the head, the run's best x (nv), then its improvements (4 doubles each:
 * the evaluation within the run, objective, largest violation, feasible). */
enum { R_RAN, R_ST, R_EVALS, R_RC, R_HAVE, R_FEAS, R_F, R_VIOL, R_NHIST, R_OVER, R_STOP, R_HEAD };
#define PT 4

typedef struct ms_ctx {
    vibopt_optimizer *h;
    const vo_opt_runs *runs;
    size_t hcap;              /* improvements a row holds */
    size_t width;
    size_t done_evals;        /* of the runs finished so far (progress while they run) */
    double done_best;
} ms_ctx;

/* Make worker o ready for one run as the first of h's vibopt_optimize_run: h's settings,
 * free variables and base mounts, a fresh best and count. */
static void worker_reset(vibopt_optimizer *o, const vibopt_optimizer *h)
{
    o->opt = h->opt;
    o->plan = h->plan;
    vo_opt_set_free(o, NULL);
    memcpy(o->obj->base, h->obj->base, h->p->nmounts * sizeof *o->obj->base);
    o->stop = h->stop;
    o->evals0 = o->obj->nevals;
    o->budget = h->budget;
    o->run_maxeval = h->run_maxeval;
    o->t_start = h->t_start;
    o->max_time = h->max_time;
    o->run_index = o->best_run = 0;
    o->best_reason = NLOPT_SUCCESS;
    o->res.nhistory = 0;
    o->res.runs = 0;
    vo_opt_best_reset(o);
}

static void fill_row(const ms_ctx *c, const vibopt_optimizer *o, vibopt_status st, double *row)
{
    const vibopt_optimize_result *r = &o->res;
    size_t nh = r->nhistory;
    row[R_RAN] = 1;
    row[R_ST] = (double)st;
    row[R_EVALS] = (double)vo_opt_evals(o);
    row[R_RC] = (double)o->best_reason;
    row[R_HAVE] = o->best.have;
    row[R_FEAS] = o->best.feasible;
    row[R_F] = o->best.f;
    row[R_VIOL] = o->best.viol;
    row[R_OVER] = nh > c->hcap || nh >= VIBOPT_HISTORY_MAX; /* may have lost points */
    row[R_NHIST] = (double)(nh < c->hcap ? nh : c->hcap);
    row[R_STOP] = o->stop != 0;
    memcpy(row + R_HEAD, o->best.x, o->nv * sizeof(double));
    double *pt = row + R_HEAD + o->nv;
    for (size_t j = 0; j < nh && j < c->hcap; j++) {
        pt[PT * j] = (double)r->history[j].evaluation;
        pt[PT * j + 1] = r->history[j].objective;
        pt[PT * j + 2] = r->history[j].max_violation;
        pt[PT * j + 3] = r->history[j].feasible;
    }
}

static vibopt_status start_item(void *ctx, size_t k, int w, double *row, char *msg)
{
    ms_ctx *c = ctx;
    vibopt_optimizer *h = c->h;
    memset(row, 0, c->width * sizeof *row);
    (void)msg;
    if (h->stop || (h->max_time > 0 && vo_opt_now() - h->t_start > h->max_time))
        return VIBOPT_OK; /* not run: the combination ends before it */
    vibopt_optimizer *o = h->workers[w];
    worker_reset(o, h);
    double *xs = o->df; /* the worker's scratch, read before its first evaluation */
    if (!c->runs->setup(c->runs->ctx, h, o, w, k, xs))
        return VIBOPT_OK; /* not a run of the stage (combine skips it too) */
    vibopt_status st = vo_opt_local_run(o, xs);
    fill_row(c, o, st, row);
    return VIBOPT_OK;
}

/* While the runs are under way: the caller's progress callback as each run ends (from the
 * thread that ran it, one at a time), with the evaluations of the runs ended so far and
 * their best objective; it is also where a study sees its stop request. */
static void start_done(void *ctx, size_t k, const double *row)
{
    ms_ctx *c = ctx;
    const vibopt_optimizer *h = c->h;
    (void)k;
    if (row[R_RAN] == 0)
        return;
    c->done_evals += (size_t)row[R_EVALS];
    if (row[R_HAVE] != 0 && row[R_F] < c->done_best)
        c->done_best = row[R_F];
    if (h->cfg.progress)
        h->cfg.progress(h->cfg.progress_user, c->done_evals, c->done_best);
}

/* The order of vo_opt_consider. */
static int better(const vo_best *b, int feas, double f, double viol)
{
    return !b->have || (feas && (!b->feasible || f < b->f)) ||
           (!feas && !b->feasible && viol < b->viol);
}

/* Combine a run's row into h as vo_opt_local_run would have left it. */
static void replay(vibopt_optimizer *h, const double *row)
{
    size_t base = vo_opt_evals(h), nh = (size_t)row[R_NHIST];
    const double *pt = row + R_HEAD + h->nv;
    int improved = 0;
    h->res.runs++;
    h->run_index++;
    for (size_t j = 0; j < nh; j++) {
        int feas = pt[PT * j + 3] != 0;
        double f = pt[PT * j + 1], viol = pt[PT * j + 2];
        if (!better(&h->best, feas, f, viol))
            continue;
        h->best.have = 1;
        h->best.feasible = feas;
        h->best.f = f;
        h->best.viol = viol;
        h->best_run = h->run_index;
        improved = 1;
        vibopt_optimize_result *r = &h->res;
        if (r->nhistory < VIBOPT_HISTORY_MAX) {
            vibopt_opt_point *p = &r->history[r->nhistory++];
            p->evaluation = base + (size_t)pt[PT * j];
            p->objective = f;
            p->feasible = feas;
            p->max_violation = viol;
        }
    }
    if (improved)
        memcpy(h->best.x, row + R_HEAD, h->nv * sizeof(double));
    /* vo_opt_evals(h) = obj->nevals - evals0: the worker's evaluations count as h's own
     * (unsigned arithmetic: the difference stays exact) */
    h->evals0 -= (size_t)row[R_EVALS];
    if (vo_opt_reason_is_runs(h))
        h->best_reason = (nlopt_result)(int)row[R_RC];
}

/* The row is what the serial loop's run would have produced: the same evaluation caps
 * (min(run_maxeval, left) and the hard stop at the budget never differed). */
static int exact(const vibopt_optimizer *h, const double *row)
{
    size_t used = vo_opt_evals(h), left = h->budget > used ? h->budget - used : 0;
    size_t cap = h->run_maxeval < h->budget ? h->run_maxeval : h->budget;
    return row[R_ST] == VIBOPT_OK && row[R_OVER] == 0 && cap <= left &&
           (size_t)row[R_EVALS] <= left;
}

static void progress(vibopt_optimizer *h)
{
    size_t ev = vo_opt_evals(h), every = h->cfg.progress_every ? h->cfg.progress_every : 500;
    if (!h->cfg.progress || ev < h->next_progress)
        return;
    while (h->next_progress <= ev)
        h->next_progress += every;
    h->cfg.progress(h->cfg.progress_user, ev, h->best.f);
}

/* The serial loop over the rows. */
static vibopt_status combine(vibopt_optimizer *h, const ms_ctx *c, const double *rows)
{
    const vo_opt_runs *runs = c->runs;
    double *xs = h->df;
    for (size_t k = 0; k < runs->n; k++) {
        const double *row = rows + k * c->width;
        if (runs->budget_ends && k > 0 && vo_opt_evals(h) >= h->budget)
            break;
        if (!runs->setup(runs->ctx, h, h, -1, k, xs))
            continue;
        if (row[R_RAN] == 0) /* stopped or out of time before it began */
            break;
        if (exact(h, row)) {
            replay(h, row);
        } else {
            vibopt_status st = vo_opt_local_run(h, xs);
            if (st != VIBOPT_OK)
                return st;
        }
        if (runs->after)
            runs->after(runs->ctx, h, k);
        progress(h);
        if (row[R_STOP] != 0)
            break;
    }
    return VIBOPT_OK;
}

static vibopt_status map_and_combine(vibopt_optimizer *h, const vo_opt_runs *runs)
{
    ms_ctx c = {h, runs, 0, 0, runs->progress_base, HUGE_VAL};
    /* a derivative-free run improves at most once per evaluation: run_maxeval points */
    c.hcap = h->run_maxeval < VIBOPT_HISTORY_MAX ? h->run_maxeval : VIBOPT_HISTORY_MAX;
    c.width = R_HEAD + h->nv + PT * c.hcap;
    double *rows = malloc(runs->n * c.width * sizeof *rows);
    if (!rows)
        return VO_ERR(h, VIBOPT_ENOMEM, "out of memory for the parallel runs");
    vibopt_status st = vo_map_notify(&h->ex, runs->n, c.width, start_item, start_done, &c,
                                     rows, h->errmsg);
    if (st == VIBOPT_OK)
        st = combine(h, &c, rows);
    free(rows);
    return st;
}

vibopt_status vo_opt_parallel_runs(vibopt_optimizer *h, const vo_opt_runs *runs)
{
    if (!h->workers || h->nworkers < vo_exec_workers(&h->ex))
        return VO_ERR(h, VIBOPT_ENOMEM, "no worker handles for the parallel runs");
    return map_and_combine(h, runs);
}

