/* study/study_run_impl.h: the study handle, shared by the study's files (internal). */
#ifndef VO_STUDY_RUN_IMPL_H
#define VO_STUDY_RUN_IMPL_H

#include "vibopt/run.h"
#include "study/study_impl.h"

struct vibopt_study {
    const vibopt_problem *p;
    const vo_study_def *def;
    vibopt_study_cfg cfg;
    vibopt_study_result res;
    vibopt_study_progress prog;
    char errmsg[VO_ERRMSG_MAX];
};

/* study/items.c: 1 when items run side by side (threads or ranks): s->prog is then
 * written only by the finished-item reports, one at a time. */
int vo_study_parallel(const vibopt_study *s);
/* 1 when the caller asked the study to stop. */
int vo_study_stopped(const vibopt_study *s);
/* Send the progress record to the caller's callback (if any). */
void vo_study_report(vibopt_study *s);
/* Start item index (a variant or a Pareto point) and report it. */
void vo_study_begin_item(vibopt_study *s, size_t index, const char *name);
/* Load variant i's problem (the caller frees *q, also on failure). */
vibopt_status vo_study_load(const vibopt_study *s, size_t i, vibopt_problem **q, char *err);
/* The epsilon-constraint sweep of s->def (study/pareto.c); writes DIR/pareto.csv. */
vibopt_status vo_study_pareto(vibopt_study *s);

#endif
