/* results.h: results.json (spec section 5), written atomically. */
#ifndef VIBOPT_RESULTS_H
#define VIBOPT_RESULTS_H

#include <stdio.h>
#include "vibopt/analysis.h"

/* What one run produced. initial and opt are NULL when the design was not optimised. */
typedef struct vibopt_run {
    const vibopt_problem *problem;      /* the design as given */
    const vibopt_problem *final_design; /* optimised design, or == problem */
    const vibopt_analysis *final;       /* analysis of final_design */
    const vibopt_analysis *initial;     /* analysis of problem when optimised, else NULL */
    const void *opt;                    /* optimiser result (optimize.h), NULL if none */
    int feasible;
} vibopt_run;

/* vibopt_results_write: write DIR/results.json through a temporary file and a rename.
 * errbuf (at least 1024 bytes) receives the message on VIBOPT_EIO. */
VIBOPT_API vibopt_status vibopt_results_write(const vibopt_run *run, const char *dir,
                                              char *errbuf, size_t errlen);

/* vibopt_results_fprint: the same JSON to an open stream (for --json). */
VIBOPT_API void vibopt_results_fprint(const vibopt_run *run, FILE *out);

#endif
