/* vibopt/summary.h: the human-readable summary of a run (the handbook's tables), to a stream. */
#ifndef VIBOPT_SUMMARY_H
#define VIBOPT_SUMMARY_H

#include <stdio.h>
#include "vibopt/results.h"

#ifdef __cplusplus
extern "C" {
#endif

/* vibopt_summary_fprint: frequencies with mode shapes, KED table, centre of stiffness,
 * static deflection and mount deflections of run's final design, to out (borrowed). */
VIBOPT_API void vibopt_summary_fprint(const vibopt_run *run, FILE *out);

/* vibopt_optimize_summary: human-readable summary on out: algorithm, evaluations, time,
 * each variable initial -> final with its bounds, each term and constraint before and
 * after with pass/fail, the TRA. p and r borrowed (p: the problem as given). */
VIBOPT_API void vibopt_optimize_summary(FILE *out, const vibopt_problem *p,
                                        const vibopt_optimize_result *r);

#ifdef __cplusplus
}
#endif

#endif
