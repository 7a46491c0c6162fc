/* summary.h: the human-readable summary of a run (the handbook's tables), to a stream. */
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

/* vibopt_problem_describe: one line "NAME: N bodies, M mounts, ..." for --check. */
VIBOPT_API void vibopt_problem_describe(const vibopt_problem *p, FILE *out);

#ifdef __cplusplus
}
#endif

#endif
