/* design/optimize_impl.h: the optimiser handle, shared by design/optimize.c (multistart),
 * design/local.c (one NLopt run) and design/catalogue.c (snapping to parts) (internal). */
#ifndef VO_OPTIMIZE_IMPL_H
#define VO_OPTIMIZE_IMPL_H

#include <signal.h>
#include <nlopt.h>
#include "vibopt/optimize.h"
#include "design/objective_impl.h"
#include "core/parallel.h"

/* How an algorithm is run: main, optionally inside AUGLAG or with a subsidiary. */
typedef struct vo_alg_plan {
    nlopt_algorithm main;       /* the top-level algorithm given to nlopt_create */
    nlopt_algorithm local;      /* subsidiary (AUGLAG wrapper, MLSL, AUGLAG) */
    int has_local;              /* 1: local is used */
    nlopt_algorithm sublocal;   /* the subsidiary's own subsidiary (AUGLAG around MLSL) */
    int has_sublocal;           /* 1: sublocal is used */
} vo_alg_plan;

/* Best design seen: feasible beats infeasible, then lower objective / lower violation. */
typedef struct vo_best {
    int have;                   /* 0 until a design was considered */
    int feasible;               /* every constraint within its tolerance */
    double f;                   /* its objective */
    double viol;                /* its largest scaled constraint violation */
    double *x;                  /* full vector */
} vo_best;

struct vibopt_optimizer {
    const vibopt_problem *p;    /* the problem as loaded (borrowed) */
    vibopt_optimize_cfg cfg;    /* the caller's progress callback */
    vo_optimizer opt;           /* design.optimizer, then what the setters changed */
    int opt_from_code;          /* the algorithm was set by vibopt_optimize_set_algorithm */
    vibopt_objective *obj;      /* evaluates every design (owned) */
    volatile sig_atomic_t stop; /* set by vibopt_optimize_request_stop (async-signal-safe) */
    nlopt_opt cur;              /* the running top-level optimiser */
    vo_alg_plan plan;           /* design.optimizer.algorithm resolved to NLopt algorithms */
    size_t nv;                  /* design variables */
    size_t nfree;               /* of them optimised now (min < max, not fixed by a stage) */
    size_t ng;                  /* inequality constraints handed to NLopt */
    int *free_mask;             /* per variable: optimised now */
    size_t *map;                /* free index -> variable index */
    double *x;                  /* full vector: fixed values and the scratch point */
    double *lb, *ub, *xr;       /* reduced lower and upper bounds and start (nfree each) */
    double *df, *dg;            /* full gradient scratch (nv, ng x nv) */
    double *cx, *cdf, *cdg, *cg;/* cache: reduced x, gradient, constraint values */
    double cf;                  /* cache: the objective at cx (HUGE_VAL when not finite) */
    int cvalid;                 /* the cache holds an evaluation */
    int cgrad;                  /* and it includes the gradients */
    double *tol;                /* ng constraint tolerances */
    vo_best best;               /* best design of the whole vibopt_optimize_run */
    nlopt_result best_reason;   /* result of the run that produced best */
    size_t run_index, best_run; /* current run and the one that produced best */
    size_t evals0;              /* objective's eval count at the start of this run */
    size_t next_progress;       /* evaluation count at which the callback is called next */
    size_t run_maxeval;         /* evaluation budget of one local run */
    size_t budget;              /* evaluations the whole optimisation may use (README,
                                 * "Optimiser": max_evaluations is a hard cap) */
    int budget_hit;             /* 1: evaluate() stopped the current run at the budget */
    int grad_failed;            /* 1: evaluate() stopped the current run at a design whose
                                 * gradient could not be computed (VO_OPT_GRADIENT_FAILED) */
    double t_start;             /* vo_opt_now() when the run started */
    double max_time;            /* design.optimizer.max_time, s (0: no limit) */
    vibopt_optimize_result res; /* what vibopt_optimize_result returns */
    vibopt_problem *design_view;/* the problem with the final design's mounts */
    vibopt_problem *cont_view;  /* the same for the continuous optimum (catalogue stage) */
    double *xcont;              /* continuous optimum (full) */
    char errmsg[VO_ERRMSG_MAX]; /* the last failure's message (vibopt_optimize_errmsg) */
    vo_exec ex;                 /* threads and ranks for the multistart (cfg.jobs, dist) */
    vibopt_optimizer **workers; /* per worker of the parallel runs, nworkers of them
                                 * (also for stop requests) */
    int nworkers;
    double *start_u;            /* opt.starts x nfree points in [0, 1) of the start sequence
                                 * (core/qmc.h), made by the multistart */
};

/* A stage's local runs side by side (design/multistart.c): run k (k < n) goes in a worker
 * handle of its own (h->workers, one per vo_exec_workers(&h->ex), made by
 * vibopt_optimize_run when there are threads or ranks) or on another rank, and
 * the rows are combined in run order into h exactly as the serial loop "for each k:
 * setup(h, h, k); local run; after(h, k)" would leave it (the best design, its history, the
 * evaluation count and budget). setup makes target (h itself, w = -1, or a worker just reset
 * from h, w its index) ready for run k and writes its start (full vector) into x; 0 when k
 * is no run (a repeated part combination: skipped on both sides). It reads h, never writes
 * it unless target is h. after (may be NULL) sees h once run k is combined. */
typedef struct vo_opt_runs {
    size_t n;
    int (*setup)(void *ctx, const vibopt_optimizer *h, vibopt_optimizer *target, int w,
                 size_t k, double *x);
    void (*after)(void *ctx, vibopt_optimizer *h, size_t k);
    int budget_ends;            /* the loop ends once h's budget is spent (the multistart) */
    size_t progress_base;       /* evaluations the progress reports start from */
    void *ctx;
} vo_opt_runs;

vibopt_status vo_opt_parallel_runs(vibopt_optimizer *h, const vo_opt_runs *runs);

/* NLopt stopping tolerances of a local run when design.optimizer gives xtol_rel or ftol_rel
 * as 0 (the reader's own defaults are 1e-6 and 1e-9; see README, 'Optimiser'). */
#define VO_OPT_XTOL 1e-5
#define VO_OPT_FTOL 1e-9

/* A local run's result (beside NLopt's own codes, carried like them in best_reason and
 * the multistart's rows) when it ended at a design that evaluates but whose
 * finite-difference gradient does not (a difference step is a numerical failure): the
 * gradient-based algorithm cannot go on from there, and a zero gradient handed to it would
 * read as a stationary point ("converged", "roundoff limited"). */
#define VO_OPT_GRADIENT_FAILED ((nlopt_result)-100)

/* Evaluations so far in this vibopt_optimize_run. */
size_t vo_opt_evals(const vibopt_optimizer *h);

/* 1 when the run just ended (h->run_index) gives the stop reason: it found the best
 * design, or it is the multistart's first run (from the design as written) and no run has
 * improved on that design yet (best_run 0), so that a run which ends without improving on
 * it says why, instead of the default "converged". */
int vo_opt_reason_is_runs(const vibopt_optimizer *h);

/* Consider the objective's last evaluation at full vector x for the best design. */
void vo_opt_consider(vibopt_optimizer *h, const double *x);

/* Set the free variables (free_mask, map, bounds) from the problem's ranges and mask. */
void vo_opt_set_free(vibopt_optimizer *h, const int *fixed_extra);

/* One local run of the planned algorithm from full vector x0; the best design seen is in
 * h->best. Returns VIBOPT_EINPUT when NLopt rejects the algorithm for this problem. */
vibopt_status vo_opt_local_run(vibopt_optimizer *h, const double *x0);

/* Reset h->best. */
void vo_opt_best_reset(vibopt_optimizer *h);

/* Catalogue stage (design/catalogue.c): snap the stiffness of every mount group to the parts
 * nearest to the continuous optimum h->xcont, re-optimise the other variables, keep the
 * best combination in h->best with the objective's base mounts set to its parts, and set
 * h->res.has_catalogue (0 when interrupted before any combination). */
vibopt_status vo_opt_catalogue(vibopt_optimizer *h);

/* Fill a stage from the objective's last evaluation. */
void vo_opt_stage_fill(vibopt_opt_stage *s, const vibopt_objective_result *r);

/* Monotonic wall-clock seconds. */
double vo_opt_now(void);

#endif
