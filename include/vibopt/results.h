/* vibopt/results.h: what one run produced, and results.json (README 'results.json') to a stream. */
#ifndef VIBOPT_RESULTS_H
#define VIBOPT_RESULTS_H

#include <stdio.h>
#include "vibopt/analysis.h"
#include "vibopt/optimize.h"
#include "vibopt/robust.h"
#include "vibopt/sensitivity.h"
#include "vibopt/doe.h"
#include "vibopt/correlate.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What one run produced. initial and opt are NULL when the design was not optimised. */
typedef struct vibopt_run {
    const vibopt_problem *problem;      /* the design as given */
    const vibopt_problem *final_design; /* optimised design, or == problem */
    const vibopt_analysis *final;       /* analysis of final_design */
    const vibopt_analysis *initial;     /* analysis of problem when optimised, else NULL */
    const vibopt_optimize_result *opt;  /* optimiser result, NULL if none */
    int feasible;
    const vibopt_robustness *robustness; /* tolerance Monte Carlo of final_design, NULL
                                          * without tolerances: (README 'Robust design') */
    int jobs;                           /* threads the writers may use for what they still
                                         * evaluate (the report's robust objective of a
                                         * design not optimised); 0 or 1: one */
    const vibopt_sensitivity_result *sensitivity; /* of final_design (contract 12.1), NULL
                                                   * without sensitivity: / --sensitivity */
    const vibopt_doe_result *doe;       /* design of experiments (contract 12.2), NULL
                                         * without doe: */
    const vibopt_correlation *correlation; /* the final design's modes against measured:
                                         * (contract 12.3), NULL without it */
} vibopt_run;

/* vibopt_results_fprint: results.json of run (README, "results.json"; all values SI) to out
 * (borrowed), e.g. stdout for --json; the results directory gets the same text. */
VIBOPT_API void vibopt_results_fprint(const vibopt_run *run, FILE *out);

#ifdef __cplusplus
}
#endif

#endif
