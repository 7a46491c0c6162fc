/* vibopt/sensitivity.h: derivatives and elasticities of a design's metrics with respect to
 * its parameters (contract 12.1). */
#ifndef VIBOPT_SENSITIVITY_H
#define VIBOPT_SENSITIVITY_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The table: one row per metric, one column per parameter, SI. */
typedef struct vibopt_sensitivity_result {
    size_t nparams, nmetrics;
    char **params;        /* the design variables' names, or without a design
                           * "mounts[NAME].stiffness.u|v|w" and "mounts[NAME].position.x|y|z" */
    char **param_labels;  /* in words: "rear-left w rate", "rear-left z position", the
                           * variable's name */
    double *param_value;  /* SI value of each parameter at the design */
    char **metrics;       /* "mode1.frequency_hz", "static.LOAD.max_deflection", ... */
    double *metric_value; /* SI value of each metric at the design */
    double *derivative;   /* nmetrics x nparams, row-major: d metric / d param, SI */
    double *elasticity;   /* (p / m) dm/dp; NaN stands for "none": m = 0 (null in
                           * results.json, empty in sensitivity.csv) */
    unsigned char *analytic; /* per entry: 1 from the eigenvalue sensitivity, 0 central
                           * difference */
} vibopt_sensitivity_result;

/* Threads: a handle is used by one thread at a time; distinct handles, also over the same
 * problem, may run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_sensitivity vibopt_sensitivity;

/* vibopt_sensitivity_create: the table for design p (borrowed; must outlive the handle).
 * x: the design variables' values of p (length = the number of design variables, SI, copied;
 * NULL: the design as written); unused without design variables. NULL when out of memory. */
VIBOPT_API vibopt_sensitivity *vibopt_sensitivity_create(const vibopt_problem *p,
                                                         const double *x);
VIBOPT_API void vibopt_sensitivity_free(vibopt_sensitivity *s);

/* vibopt_sensitivity_run: analyse the design and every parameter's perturbations. The
 * analysis' status on failure (message in vibopt_sensitivity_errmsg). */
VIBOPT_API vibopt_status vibopt_sensitivity_run(vibopt_sensitivity *s);

/* The table of the last successful run (owned by s), NULL before one. */
VIBOPT_API const vibopt_sensitivity_result *vibopt_sensitivity_get(const vibopt_sensitivity *s);

/* Message of the last failure (owned by s; "" when none). */
VIBOPT_API const char *vibopt_sensitivity_errmsg(const vibopt_sensitivity *s);

#ifdef __cplusplus
}
#endif

#endif
