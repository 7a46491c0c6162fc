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
    double limit;         /* NaN without a limit */
    const char *bound;    /* "min" or "max" (static), NULL without a limit */
    double *values;       /* the n sample values in sample order (owned) */
} vibopt_robust_metric;

/* A constraint's yield: the share of sample points that meet it. */
typedef struct vibopt_robust_yield {
    char name[128];       /* "frequency min", "static_deflection max (weight)" */
    double yield;         /* on the sample */
    double fresh;         /* on the fresh sample (robust optimisation only, else NaN) */
    double det;           /* the deterministic optimum on the sample (else NaN) */
    double det_fresh;     /* the deterministic optimum on the fresh sample (else NaN) */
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
    int optimised;        /* 1: the fresh-sample fields below hold (fresh_samples, the
                           * yields' fresh, yield_short) */
    /* with robust: (optimised or not): the design's robust objective on the sample; without
     * robust: objective is "" and the three numbers NaN */
    char objective[48];   /* "mean", "worst", "mean + 2 sd" */
    double yield_target;  /* robust.yield */
    double z;             /* Phi^-1(yield_target) */
    double robust_objective;  /* the design's robust objective on the sample */
    size_t fresh_samples; /* ten times samples, another part of the sequence (README); 0
                           * when not optimised */
    int has_det;          /* 1: the deterministic optimum was found (det fields hold) */
    int det_feasible;     /* it met its (deterministic) constraints */
    double det_robust_objective; /* its robust objective on the same sample (NaN without) */
    size_t yield_short;   /* constraints whose fresh yield is below yield_target */
} vibopt_robustness;

/* vibopt_robustness_free: NULL allowed. */
VIBOPT_API void vibopt_robustness_free(vibopt_robustness *r);

/* The tolerance Monte Carlo from code, results in memory: the robustness section of
 * results.json for one design (the same bits for the same file, design, samples and seed).
 * A handle is used by one thread at a time; distinct handles, also over the same problem, may
 * run in parallel (the problem is only read). */
typedef struct vibopt_montecarlo vibopt_montecarlo;

/* vibopt_montecarlo_create: the tolerance Monte Carlo of p (borrowed, must outlive the handle)
 * at the design variables x (p's design.variables in order, SI, copied, as
 * vibopt_objective_run takes them; NULL or no design variables: the design as written). NULL
 * when out of memory (or p is NULL). */
VIBOPT_API vibopt_montecarlo *vibopt_montecarlo_create(const vibopt_problem *p, const double *x);

/* vibopt_montecarlo_set: the sample's size (2 to 100000) and seed (1 to 4294967295); 0 for
 * either keeps the file's robust: value (its default: 64 samples, seed 1). VIBOPT_EARG
 * otherwise (message on mc). */
VIBOPT_API vibopt_status vibopt_montecarlo_set(vibopt_montecarlo *mc, size_t samples,
                                               unsigned long seed);

/* vibopt_montecarlo_run: every sample point analysed on jobs threads (<= 1: this one); the
 * same bits whatever jobs. VIBOPT_EARG when p has no tolerances: block, or when an edit of
 * p since the create changed its design variables (create the handle again); a failing
 * sample point fails the run (its status, the message names the point). */
VIBOPT_API vibopt_status vibopt_montecarlo_run(vibopt_montecarlo *mc, int jobs);

/* The last successful run's result (owned by mc, valid until the next run or the free),
 * NULL before one. */
VIBOPT_API const vibopt_robustness *vibopt_montecarlo_get(const vibopt_montecarlo *mc);

/* The last failure's message (owned by mc; "" when none). */
VIBOPT_API const char *vibopt_montecarlo_errmsg(const vibopt_montecarlo *mc);

/* vibopt_montecarlo_free: NULL allowed. */
VIBOPT_API void vibopt_montecarlo_free(vibopt_montecarlo *mc);

#ifdef __cplusplus
}
#endif

#endif
