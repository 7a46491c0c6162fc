/* vibopt/objective.h: a design vector -> every objective term and constraint value (README
 * 'Objective terms' and 'Constraints'). */
#ifndef VIBOPT_OBJECTIVE_H
#define VIBOPT_OBJECTIVE_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/terms.h"
#include "vibopt/tra.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A design counts as feasible when every scaled constraint value g is <= this. */
#define VIBOPT_FEASIBILITY_TOL 1e-6

/* One reported constraint: its key, which side it bounds, the design's value and the
 * limit in the same unit (Hz, fraction, m, rad, fraction of travel). A frequency
 * constraint with both min and max is reported as two checks. */
typedef struct vibopt_check {
    int cons;             /* vibopt_cons */
    const char *name;     /* static: vibopt_constraint_name(cons) */
    const char *bound;    /* static: "min" or "max" */
    const char *subject;  /* the load case or shock checked (owned by the problem), NULL
                           * when the check covers several or none */
    double value, limit;  /* SI: Hz, fraction, m, rad, fraction of travel; bands: Hz */
    int satisfied;
} vibopt_check;

/* Everything one evaluation produced; owned by the objective, valid until its next call. */
typedef struct vibopt_objective_result {
    vibopt_status status;      /* of the analyses; on failure the values are penalties */
    double objective;          /* weighted sum of the enabled terms */
    double terms[VIBOPT_NTERMS]; /* unweighted; every term the problem allows is computed */
    int enabled[VIBOPT_NTERMS];  /* 1 when the term is in design.objective */
    size_t ng;                 /* scaled constraint values for the optimiser: g <= 0 */
    const double *g;
    double max_violation;      /* max(0, max g) */
    int feasible;              /* max g <= VIBOPT_FEASIBILITY_TOL */
    size_t nchecks;
    const vibopt_check *checks;
    vibopt_tra tra;            /* of engine.body (crank axis x without an engine block) */
    double shock_ratio;        /* max peak / travel over mounts, axes, shocks (NaN if none) */
    double transmissibility_hz;/* frequency of the peak transmissibility (NaN if none) */
} vibopt_objective_result;

/* Threads: a handle is used by one thread at a time; distinct handles, also over the same
 * problem, may run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_objective vibopt_objective;

/* vibopt_objective_create: plan every workspace (system, modes, static, shock, harmonic)
 * for p's design section once; p is borrowed and must outlive the objective. NULL when
 * out of memory, for a problem without bodies (never loaded), when the system cannot be assembled or the mass matrix is not positive
 * definite. */
VIBOPT_API vibopt_objective *vibopt_objective_create(const vibopt_problem *p);

/* vibopt_objective_free: NULL allowed. */
VIBOPT_API void vibopt_objective_free(vibopt_objective *o);

/* Number of design variables (p's design.variables, in file order). */
VIBOPT_API size_t vibopt_objective_nvars(const vibopt_objective *o);

/* Number of scaled constraint values g (fixed for the objective's life). */
VIBOPT_API size_t vibopt_objective_ng(const vibopt_objective *o);

/* The design as written (length nvars; owned by o). */
VIBOPT_API const double *vibopt_objective_initial(const vibopt_objective *o);

/* vibopt_objective_run: apply x (length nvars, SI; NULL = the design as written) and
 * evaluate every term and constraint. Allocates nothing. Returns VIBOPT_EARG when a value
 * of x is not finite, else the analyses' status;
 * vibopt_objective_get() then holds the values (penalties when not OK). */
VIBOPT_API vibopt_status vibopt_objective_run(vibopt_objective *o, const double *x);

/* vibopt_objective_gradient: d objective / dx into df (length nvars) and d g / dx into dg
 * (ng x nvars, row-major: dg[i * nvars + j]), for the variables with free[j] != 0 (NULL:
 * all; others get 0). Frequency-constraint rows use the eigenvalue sensitivity
 * phi^T dK phi where the eigenvalue is simple, every other entry central differences.
 * x is required (VIBOPT_EARG when NULL or not finite).
 * Either output may be NULL. Leaves o evaluated at x. Allocates nothing. */
VIBOPT_API vibopt_status vibopt_objective_gradient(vibopt_objective *o, const double *x,
                                                   const int *free, double *df, double *dg);

/* The values of the last evaluation (owned by o). */
VIBOPT_API const vibopt_objective_result *vibopt_objective_get(const vibopt_objective *o);

/* The design of the last evaluation: p with the mounts moved (owned by o). */
VIBOPT_API const vibopt_problem *vibopt_objective_design(const vibopt_objective *o);

/* Message of the last failure (owned by o; "" when none). */
VIBOPT_API const char *vibopt_objective_errmsg(const vibopt_objective *o);

/* vibopt_objective_set_jobs: threads for a robust objective's tolerance sample (jobs <= 1:
 * the calling thread alone, the default); the values are the same for every count. */
VIBOPT_API void vibopt_objective_set_jobs(vibopt_objective *o, int jobs);

#ifdef __cplusplus
}
#endif

#endif
