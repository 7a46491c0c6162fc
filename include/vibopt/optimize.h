/* vibopt/optimize.h: design optimisation of a problem's design section with NLopt (README
 * 'Design variables' to 'Optimiser'). */
#ifndef VIBOPT_OPTIMIZE_H
#define VIBOPT_OPTIMIZE_H

#include <stddef.h>
#include <stdio.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/objective.h"
#include "vibopt/parallel.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Progress callback: called every cfg.progress_every evaluations with the evaluations so far
 * and the best objective found (of a feasible design when there is one). Must not call
 * back into the optimiser, except vibopt_optimize_request_stop. With cfg.jobs > 1 (or
 * ranks) it is also called as each multistart run ends, from the thread that ran it (one
 * call at a time), with the evaluations and best objective of the runs ended so far. */
typedef void (*vibopt_progress_fn)(void *user, size_t evaluations, double best_objective);

typedef struct vibopt_optimize_cfg {
    vibopt_progress_fn progress;  /* NULL: no progress reports */
    void *progress_user;
    size_t progress_every;        /* 0: 500 */
    int jobs;                     /* threads for the multistart runs (0 or 1: this thread
                                   * alone); the result is the same for every value */
    const vibopt_distributor *dist;   /* NULL, or the MPI ranks to spread the runs over
                                   * (borrowed; vibopt/parallel.h) */
} vibopt_optimize_cfg;

/* A design variable before and after. */
typedef struct vibopt_opt_variable {
    const char *name;             /* owned by the problem */
    double initial, final, min, max;   /* SI (m, rad, N/m) or the stiffness factor */
    double continuous;            /* value at the continuous optimum (before the catalogue) */
    int at_bound;                 /* final within 1e-6 of the range of min or max */
    int fixed;                    /* min == max: not optimised */
} vibopt_opt_variable;

/* One point of the convergence history: best objective after so many evaluations. */
typedef struct vibopt_opt_point {
    size_t evaluation;
    double objective;
    int feasible;
    double max_violation;         /* of that best design (0 when feasible) */
} vibopt_opt_point;

/* One evaluated design (initial, continuous optimum or catalogue optimum). */
typedef struct vibopt_opt_stage {
    double objective;
    double terms[VIBOPT_NTERMS];
    int feasible;
    double max_violation;         /* max scaled constraint value, 0 when feasible */
    size_t nchecks;
    vibopt_check *checks;         /* owned by the result */
    vibopt_tra tra;
} vibopt_opt_stage;

/* The result; plain data owned by the handle. */
typedef struct vibopt_optimize_result {
    int valid;                    /* 1 once a vibopt_optimize_run finished its design
                                   * (feasible or not, interrupted or not); 0 before */
    char algorithm[96];           /* as run, e.g. "LN_COBYLA" or "AUGLAG+LN_BOBYQA" */
    char requested[64];           /* as written in the file ("auto", ...) */
    size_t evaluations;           /* design evaluations, finite-difference ones included */
    double time_s;                /* wall-clock time of vibopt_optimize_run */
    const char *stop_reason;      /* static text: why the best run stopped */
    int interrupted;              /* vibopt_optimize_request_stop was honoured */
    int feasible;                 /* of the final design */
    unsigned long seed;
    size_t starts;                /* well-spread starts (the initial design is run too) */
    size_t runs;                  /* local runs made, catalogue re-optimisations included */
    int enabled[VIBOPT_NTERMS];   /* terms in design.objective */
    double weights[VIBOPT_NTERMS];
    vibopt_opt_stage initial, final;
    int has_catalogue;            /* design.catalogue given: final is the catalogue design */
    size_t catalogue_tried;       /* part combinations run by the catalogue stage */
    size_t catalogue_failed;      /* of those, the ones no design of which could be evaluated
                                   * (dropped; all of them failing is an error) */
    vibopt_opt_stage continuous;  /* the continuous optimum (== final without catalogue) */
    size_t nvars;
    vibopt_opt_variable *vars;
    size_t nhistory;              /* at most VIBOPT_HISTORY_MAX */
    vibopt_opt_point *history;
    size_t nmounts;
    const char **parts;           /* per mount: catalogue part chosen (NULL: none) */
} vibopt_optimize_result;

#define VIBOPT_HISTORY_MAX 10000

/* The optimiser handle: the problem, the objective's workspaces and the result.
 * vibopt_optimize_request_stop may be called from any thread or a signal handler. Threads: a
 * handle is used by one thread at a time; distinct handles, also over the same problem, may
 * run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_optimizer vibopt_optimizer;

/* vibopt_optimize_create: a handle for p's design section (p borrowed, must outlive the
 * handle; cfg copied, NULL = defaults). NULL when out of memory. */
VIBOPT_API vibopt_optimizer *vibopt_optimize_create(const vibopt_problem *p,
                                                    const vibopt_optimize_cfg *cfg);

/* vibopt_optimize_free: NULL allowed. */
VIBOPT_API void vibopt_optimize_free(vibopt_optimizer *h);

/* vibopt_optimize_run: multistart optimisation (the design as written plus `starts`
 * scrambled-Halton points, each run by the chosen NLopt algorithm from nlopt_srand(seed)),
 * then, with a catalogue, snapping the stiffnesses to parts and re-optimising the rest.
 * Returns VIBOPT_OK (feasible), VIBOPT_EINFEASIBLE (the result is written, the violated
 * constraints are named in vibopt_optimize_errmsg), VIBOPT_EINPUT (unknown algorithm,
 * "FILE:LINE:COLUMN: design.optimizer.algorithm: ..."), or an analysis failure of the
 * initial design. After an interruption the status is that of the best design so far and
 * result->interrupted is 1. */
VIBOPT_API vibopt_status vibopt_optimize_run(vibopt_optimizer *h);

/* vibopt_optimize_check: validate the optimiser settings without running (for --check):
 * VIBOPT_EINPUT with "FILE:LINE:COLUMN: design.optimizer.algorithm: ..." when the
 * algorithm is unknown. */
VIBOPT_API vibopt_status vibopt_optimize_check(vibopt_optimizer *h);

/* vibopt_optimize_request_stop: ask a running optimisation to stop soon and keep its best
 * design. Async-signal-safe (sets a flag); may be called from a signal handler. */
VIBOPT_API void vibopt_optimize_request_stop(vibopt_optimizer *h);

/* The result of the last run (owned by h). */
VIBOPT_API const vibopt_optimize_result *vibopt_optimize_get(const vibopt_optimizer *h);

/* The optimised design as a problem (a view of p with the mounts moved, stiffnesses and
 * parts set), for analysing and reporting; the catalogue design when there is one. Owned
 * by h; NULL before a successful run. */
VIBOPT_API const vibopt_problem *vibopt_optimize_design(const vibopt_optimizer *h);

/* The continuous optimum as a problem (== vibopt_optimize_design without catalogue). */
VIBOPT_API const vibopt_problem *vibopt_optimize_continuous_design(const vibopt_optimizer *h);

/* Last error message (owned by h; "" when none). */
VIBOPT_API const char *vibopt_optimize_errmsg(const vibopt_optimizer *h);

/* --- settings from code ----------------------------------------------------------------
 * Each overrides the file's design.optimizer for the runs of h that follow (the problem is
 * not changed); the result records what was used. On VIBOPT_EARG the setting is unchanged
 * and vibopt_optimize_errmsg(h) says why. */

/* vibopt_optimize_set_algorithm: "auto" or an NLopt name ("LN_COBYLA", "NLOPT_LN_SBPLX";
 * case-insensitive). name is borrowed (copied). VIBOPT_EARG when unknown (the message
 * lists the known ones) or too long. */
VIBOPT_API vibopt_status vibopt_optimize_set_algorithm(vibopt_optimizer *h, const char *name);

/* vibopt_optimize_set_max_evaluations: the evaluation budget of the multistart, shared by
 * the starts (each local run gets at least 50); >= 1, else VIBOPT_EARG. The catalogue
 * stage and the final re-evaluations come on top. */
VIBOPT_API vibopt_status vibopt_optimize_set_max_evaluations(vibopt_optimizer *h, size_t n);

/* vibopt_optimize_set_starts: well-spread starts besides the design as written (at most
 * 1000000, else VIBOPT_EARG). */
VIBOPT_API vibopt_status vibopt_optimize_set_starts(vibopt_optimizer *h, size_t starts);

/* vibopt_optimize_set_seed: seed of the starts and of NLopt's stochastic algorithms. */
VIBOPT_API void vibopt_optimize_set_seed(vibopt_optimizer *h, unsigned long seed);

/* vibopt_optimize_set_jobs: threads for the multistart runs (>= 1, else VIBOPT_EARG); each
 * start is a local run with its own objective workspace, and the starts are combined in
 * start order as one thread would, evaluation budget included: the result does not
 * depend on the number. */
VIBOPT_API vibopt_status vibopt_optimize_set_jobs(vibopt_optimizer *h, int jobs);

/* vibopt_optimize_set_max_time: wall-clock limit in s (0 = none); finite and >= 0, else
 * VIBOPT_EARG. */
VIBOPT_API vibopt_status vibopt_optimize_set_max_time(vibopt_optimizer *h, double seconds);

#ifdef __cplusplus
}
#endif

#endif
