/* vibopt/robust.h: the tolerance Monte Carlo of a design and the robust optimisation's
 * checks (README 'Robust design'). */
#ifndef VIBOPT_ROBUST_H
#define VIBOPT_ROBUST_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a metric measures (for its unit in the console and the report). */
typedef enum vibopt_robust_quantity {
    VIBOPT_RQ_FREQUENCY,  /* Hz */
    VIBOPT_RQ_FRACTION,   /* decoupling, travel used, fractions of travel */
    VIBOPT_RQ_LENGTH,     /* m */
    VIBOPT_RQ_ANGLE,      /* rad */
    VIBOPT_RQ_FORCE,      /* N */
    VIBOPT_RQ_OTHER       /* a plain number */
} vibopt_robust_quantity;

/* Statistics of one metric over the sample (SI). */
typedef struct vibopt_robust_metric {
    char name[128];       /* "mode1.frequency_hz", "static.weight.max_deflection", ... */
    int quantity;         /* vibopt_robust_quantity */
    double mean, sd;      /* sd with the n - 1 denominator */
    double min, max, p01, p99; /* p01/p99: 1st and 99th percentile (GSL, interpolated) */
    int has_limit;        /* 1: a constraint bounds it (limit, bound) */
    double limit;
    const char *bound;    /* "min" or "max" (static), NULL without a limit */
    double *values;       /* the n sample values in sample order (owned) */
} vibopt_robust_metric;

/* A constraint's yield: the share of sample points that meet it. */
typedef struct vibopt_robust_yield {
    char name[128];       /* "frequency min", "static_deflection max (weight)" */
    double yield;         /* on the sample */
    double fresh;         /* on the fresh sample (robust optimisation only, else -1) */
    double det;           /* the deterministic optimum on the sample (else -1) */
    double det_fresh;     /* the deterministic optimum on the fresh sample (else -1) */
    int yield_short;      /* 1: fresh is below robust.yield ("yield short": the design is
                           * infeasible, contract part three) */
} vibopt_robust_yield;

/* The tolerance Monte Carlo of a run's final design. */
typedef struct vibopt_robustness {
    size_t samples;       /* sample points */
    unsigned long seed;
    const char *distribution; /* "normal" or "uniform" (static) */
    const char *sequence; /* "sobol", "sobol+mt19937" or "none" (static) */
    size_t parameters;    /* toleranced parameters (the sequence's dimension) */
    size_t nmetrics;
    vibopt_robust_metric *metrics;
    size_t nyields;       /* one per constraint check of the design section */
    vibopt_robust_yield *yields;
    /* robust optimisation (robust: with design:, optimised) */
    int optimised;        /* 1: the fields below hold */
    char objective[48];   /* "mean", "worst", "mean + 2 sd" */
    double yield_target;  /* robust.yield */
    double z;             /* Phi^-1(yield_target) */
    double robust_objective;  /* the final design's robust objective on the sample */
    size_t fresh_samples; /* ten times samples, another part of the sequence (README) */
    int has_det;          /* 1: the deterministic optimum was found (det fields hold) */
    int det_feasible;     /* it met its (deterministic) constraints */
    double det_robust_objective; /* its robust objective on the same sample */
    size_t yield_short;   /* constraints whose fresh yield is below yield_target */
} vibopt_robustness;

/* vibopt_robustness_free: NULL allowed. */
VIBOPT_API void vibopt_robustness_free(vibopt_robustness *r);

#ifdef __cplusplus
}
#endif

#endif
