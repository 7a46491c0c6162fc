/* study/items.c: what every study item (variant or Pareto point) shares: its problem, progress
 * reports and the stop request. */
#include <math.h>
#include "core/parallel.h"
#include "study/study_run_impl.h"

int vo_study_parallel(const vibopt_study *s)
{
    vo_exec ex = {s->cfg.jobs, s->cfg.dist};
    return vo_exec_workers(&ex) > 1 || (s->cfg.dist && s->cfg.dist->size > 1);
}

int vo_study_stopped(const vibopt_study *s) { return s->cfg.stop && *s->cfg.stop; }

void vo_study_report(vibopt_study *s)
{
    if (s->cfg.progress)
        s->cfg.progress(s->cfg.progress_user, &s->prog);
}

void vo_study_begin_item(vibopt_study *s, size_t index, const char *name)
{
    s->prog.index = index;
    s->prog.count = s->def->nvariants + (s->def->has_pareto ? s->def->points : 0);
    s->prog.name = name;
    s->prog.evaluations = 0;
    s->prog.best = NAN;
    s->prog.finished = 0;
    s->prog.skipped = 0;
    vo_study_report(s);
}

vibopt_status vo_study_load(const vibopt_study *s, size_t i, vibopt_problem **q, char *err)
{
    const vo_variant *var = &s->def->variants[i];
    *q = vibopt_problem_create();
    if (!*q)
        return vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    vibopt_status st = vibopt_problem_load_string(*q, var->text, var->len, s->p->file);
    if (st != VIBOPT_OK)
        vo_set_error(err, st, "variant %s: %s", var->name, vibopt_errmsg(*q));
    return st;
}
