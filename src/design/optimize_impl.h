/* optimize_impl.h: the optimiser handle, shared by optimize.c, optimize_cat.c and
 * optimize_report.c (internal). */
#ifndef VO_OPTIMIZE_IMPL_H
#define VO_OPTIMIZE_IMPL_H

#include <signal.h>
#include <nlopt.h>
#include "vibopt/optimize.h"
#include "design/objective_impl.h"

/* How an algorithm is run: main, optionally inside AUGLAG or with a subsidiary. */
typedef struct vo_alg_plan {
    nlopt_algorithm main;       /* the top-level algorithm given to nlopt_create */
    nlopt_algorithm local;      /* subsidiary (AUGLAG wrapper, MLSL, AUGLAG) */
    int has_local;
    nlopt_algorithm sublocal;   /* the subsidiary's own subsidiary (AUGLAG around MLSL) */
    int has_sublocal;
} vo_alg_plan;

/* Best design seen: feasible beats infeasible, then lower objective / lower violation. */
typedef struct vo_best {
    int have, feasible;
    double f, viol;
    double *x;                  /* full vector */
} vo_best;

struct vibopt_optimizer {
    const vibopt_problem *p;
    vibopt_optimize_cfg cfg;
    vo_optimizer opt;           /* design.optimizer, then what the setters changed */
    int opt_from_code;          /* the algorithm was set by vibopt_optimize_set_algorithm */
    vibopt_objective *obj;
    volatile sig_atomic_t stop;
    nlopt_opt cur;              /* the running top-level optimiser */
    vo_alg_plan plan;
    size_t nv, nfree, ng;
    int *free_mask;             /* per variable: optimised now */
    size_t *map;                /* free index -> variable index */
    double *x;                  /* full vector: fixed values and the scratch point */
    double *lb, *ub, *xr;       /* reduced bounds and start */
    double *df, *dg;            /* full gradient scratch (nv, ng x nv) */
    double *cx, *cdf, *cdg, *cg;/* cache: reduced x, gradient, constraint values */
    double cf;
    int cvalid, cgrad;
    double *tol;                /* ng constraint tolerances */
    vo_best best;
    nlopt_result best_reason;   /* result of the run that produced best */
    size_t run_index, best_run; /* current run and the one that produced best */
    size_t evals0;              /* objective's eval count at the start of this run */
    size_t next_progress;
    size_t run_maxeval;
    double t_start, max_time;
    vibopt_optimize_result res;
    vibopt_problem *design_view, *cont_view;
    double *xcont;              /* continuous optimum (full) */
    char errmsg[VO_ERRMSG_MAX];
};

/* Default NLopt stopping tolerances of a local run (design.optimizer.xtol_rel/ftol_rel). */
#define VO_OPT_XTOL 1e-5
#define VO_OPT_FTOL 1e-9

/* Evaluations so far in this vibopt_optimize_run. */
size_t vo_opt_evals(const vibopt_optimizer *h);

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
