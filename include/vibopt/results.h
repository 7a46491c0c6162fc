/* results.h: results.json (spec section 5), written atomically. */
#ifndef VIBOPT_RESULTS_H
#define VIBOPT_RESULTS_H

#include <stdio.h>
#include "vibopt/analysis.h"
#include "vibopt/optimize.h"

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
} vibopt_run;

/* vibopt_results_write: write DIR/results.json through a temporary file and a rename.
 * errbuf (at least 1024 bytes) receives the message on VIBOPT_EIO. */
VIBOPT_API vibopt_status vibopt_results_write(const vibopt_run *run, const char *dir,
                                              char *errbuf, size_t errlen);

/* vibopt_output_dir: the results directory path: base itself when name is NULL, else
 * base/name (name must be a plain file-name component). Creates nothing. */
VIBOPT_API vibopt_status vibopt_output_dir(const char *base, const char *name, char *dir,
                                           size_t dirlen, char *errbuf, size_t errlen);

/* vibopt_output_begin: a fresh staging directory beside final_dir, into which a run
 * writes all its files. Refused when final_dir is a link, or exists, is not empty and
 * holds no results.json (so --out never replaces a directory vibopt did not write). */
VIBOPT_API vibopt_status vibopt_output_begin(const char *final_dir, char *stage, size_t len,
                                             char *errbuf, size_t errlen);

/* vibopt_output_end: swap the staged directory into place atomically (a run killed at
 * any moment leaves the previous complete results or the new ones), delete the old. */
VIBOPT_API vibopt_status vibopt_output_end(const char *stage, const char *final_dir,
                                           char *errbuf, size_t errlen);

/* vibopt_output_abort: remove a staging directory after a failure. */
VIBOPT_API void vibopt_output_abort(const char *stage);

/* vibopt_results_fprint: the same JSON to an open stream (for --json). */
VIBOPT_API void vibopt_results_fprint(const vibopt_run *run, FILE *out);

#ifdef __cplusplus
}
#endif

#endif
