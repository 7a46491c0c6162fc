/* vibopt/doe.h: the design of experiments over the design variables' box (contract 12.2):
 * every point's metrics (contract 8 names), constraint values, feasibility and objective, the
 * best feasible point and the main effects. */
#ifndef VIBOPT_DOE_H
#define VIBOPT_DOE_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/robust.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bins of a main effect for lhs and sobol (equal widths over the variable's box); a
 * factorial's bins are its levels. */
#define VIBOPT_DOE_BINS 5

/* What a design of experiments produced (all SI; owned by the handle). */
typedef struct vibopt_doe_result {
    const char *method;          /* "lhs", "sobol" or "factorial" */
    unsigned long seed;
    size_t levels;               /* factorial levels (0 otherwise) */
    size_t npoints, nvars, nmetrics;
    const char *const *var_names;/* nvars: the design variables (borrowed from the problem) */
    const int *var_quantity;     /* nvars: the vibopt_robust_quantity-like unit kind, see
                                  * doe.c (VO_Q_* of model/units.h) */
    const double *lo, *hi;       /* nvars: the box */
    const double *x;             /* npoints x nvars, point-major */
    const vibopt_robust_metric *metrics; /* nmetrics: name, quantity, limit (values NULL) */
    const double *values;        /* npoints x nmetrics */
    const int *feasible;         /* npoints: every constraint met (the optimiser's rule) */
    const double *objective;     /* npoints: the weighted objective of design.objective */
    int has_objective;           /* 1: design.objective enables a term */
    size_t best;                 /* lowest objective among the feasible points (lowest index
                                  * on a tie); VIBOPT_NOT_FOUND when no point is feasible or
                                  * there is no objective */
    size_t nfeasible;
    size_t nbins;                /* per variable */
    const double *bin_x;         /* nvars x nbins: the bins' centres (factorial: levels) */
    const size_t *bin_count;     /* nvars x nbins: points in each bin */
    const double *effect;        /* (nvars x nmetrics) x nbins: mean metric per bin,
                                  * effect[(v * nmetrics + m) * nbins + b]; NaN (no mean)
                                  * where bin_count is 0 */
} vibopt_doe_result;

/* A handle is used by one thread at a time; distinct handles, also over the same problem,
 * may run in parallel (the problem is only read). */
typedef struct vibopt_doe vibopt_doe;

/* vibopt_doe_create: the DOE over the box of p's design variables (p borrowed, must outlive
 * the handle), as p's doe: block says, or without one doe:'s defaults (lhs, 100 points, seed
 * 1; vibopt_doe_set changes them); NULL when out of memory or p has no design variables. */
VIBOPT_API vibopt_doe *vibopt_doe_create(const vibopt_problem *p);

/* vibopt_doe_set: the method from code, as doe: would set it: method "lhs", "sobol" or
 * "factorial"; points: the sample's points for lhs and sobol (1 to 1000000), the levels per
 * variable for a factorial (2 to 1000, at most 1000000 grid points); seed 0 to 4294967295
 * (lhs and sobol; unused by a factorial). VIBOPT_EARG with the message on d otherwise (the
 * settings unchanged). Applies from the next vibopt_doe_run. */
VIBOPT_API vibopt_status vibopt_doe_set(vibopt_doe *d, const char *method, size_t points,
                                        unsigned long seed);

/* vibopt_doe_run: evaluate every point on jobs threads (<= 1: this one); the same bits
 * whatever jobs (the run pipeline also spreads the points over MPI ranks, with the same
 * bits). A point whose analysis fails fails the run (message names the point). */
VIBOPT_API vibopt_status vibopt_doe_run(vibopt_doe *d, int jobs);

/* The result of the last successful run, NULL before one. */
VIBOPT_API const vibopt_doe_result *vibopt_doe_get(const vibopt_doe *d);

/* The last failure's message ("" when none). */
VIBOPT_API const char *vibopt_doe_errmsg(const vibopt_doe *d);

/* vibopt_doe_free: NULL allowed. */
VIBOPT_API void vibopt_doe_free(vibopt_doe *d);

#ifdef __cplusplus
}
#endif

#endif
