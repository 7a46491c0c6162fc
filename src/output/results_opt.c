/* output/results_opt.c: the "optimization" object of results.json (SI, no wall-clock time). */
#include "output/results_impl.h"
#include "model/problem_impl.h"

static void json_terms(vo_json *j, const char *key, const vibopt_optimize_result *r,
                       const vibopt_opt_stage *s)
{
    vo_json_object_begin(j, key);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        if (r->enabled[t])
            vo_json_number(j, vibopt_term_name(t), s->terms[t]);
    vo_json_object_end(j);
}

static void json_checks(vo_json *j, const char *key, const vibopt_opt_stage *s)
{
    vo_json_array_begin(j, key);
    for (size_t k = 0; k < s->nchecks; k++) {
        const vibopt_check *c = &s->checks[k];
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", c->name);
        vo_json_string(j, "bound", c->bound);
        if (c->subject)
            vo_json_string(j, "subject", c->subject);
        vo_json_number(j, "value", c->value);
        vo_json_number(j, "limit", c->limit);
        vo_json_bool(j, "satisfied", c->satisfied);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
}

static void json_tra(vo_json *j, const vibopt_tra *t, const vibopt_tra *t0)
{
    vo_json_object_begin(j, "tra");
    vo_json_vec(j, "crank_axis", t->crank_axis, 3);
    vo_json_vec(j, "axis", t->direction, 3);
    vo_json_int(j, "mode", (long long)t->roll_mode);
    vo_json_number(j, "mode_frequency_hz", t->roll_mode_frequency_hz);
    vo_json_vec(j, "mode_axis", t->mode_axis, 3);
    vo_json_number(j, "angle", t->roll_mode_angle);
    vo_json_number(j, "angle_initial", t0->roll_mode_angle);
    vo_json_object_end(j);
}

static void json_variables(vo_json *j, const vibopt_optimize_result *r)
{
    vo_json_array_begin(j, "variables");
    for (size_t i = 0; i < r->nvars; i++) {
        const vibopt_opt_variable *v = &r->vars[i];
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", v->name);
        vo_json_number(j, "initial", v->initial);
        vo_json_number(j, "final", v->final);
        vo_json_number(j, "min", v->min);
        vo_json_number(j, "max", v->max);
        vo_json_bool(j, "at_bound", v->at_bound);
        if (r->has_catalogue)
            vo_json_number(j, "continuous", v->continuous);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
}

static void json_history(vo_json *j, const vibopt_optimize_result *r)
{
    vo_json_object_begin(j, "history");
    vo_json_array_begin(j, "evaluation");
    for (size_t i = 0; i < r->nhistory; i++)
        vo_json_int(j, NULL, (long long)r->history[i].evaluation);
    vo_json_array_end(j);
    vo_json_array_begin(j, "objective");
    for (size_t i = 0; i < r->nhistory; i++)
        vo_json_number(j, NULL, r->history[i].objective);
    vo_json_array_end(j);
    vo_json_object_end(j);
}

static void json_continuous(vo_json *j, const vibopt_optimize_result *r)
{
    const vibopt_opt_stage *s = &r->continuous;
    vo_json_object_begin(j, "continuous");
    vo_json_number(j, "objective", s->objective);
    vo_json_bool(j, "feasible", s->feasible);
    json_terms(j, "terms", r, s);
    json_checks(j, "constraints", s);
    vo_json_array_begin(j, "variables");
    for (size_t i = 0; i < r->nvars; i++) {
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", r->vars[i].name);
        vo_json_number(j, "value", r->vars[i].continuous);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_object_end(j);
}

void vo_results_optimize_json(vo_json *j, const vibopt_problem *p,
                              const vibopt_optimize_result *r, int feasible)
{
    vo_json_object_begin(j, "optimization");
    vo_json_string(j, "algorithm", r->algorithm);
    vo_json_string(j, "requested_algorithm", r->requested);
    vo_json_int(j, "evaluations", (long long)r->evaluations);
    vo_json_number(j, "objective_initial", r->initial.objective);
    vo_json_number(j, "objective_final", r->final.objective);
    json_terms(j, "terms", r, &r->final);
    json_terms(j, "terms_initial", r, &r->initial);
    json_checks(j, "constraints", &r->final);
    json_checks(j, "constraints_initial", &r->initial);
    json_variables(j, r);
    vo_json_string(j, "stop_reason", r->stop_reason ? r->stop_reason : "");
    vo_json_bool(j, "interrupted", r->interrupted);
    vo_json_bool(j, "feasible", feasible);
    /* no wall-clock time here: the same file and seed must give the same results.json
     * (the time is in the summary and the report) */
    vo_json_int(j, "seed", (long long)r->seed);
    vo_json_int(j, "starts", (long long)r->starts);
    vo_json_int(j, "runs", (long long)r->runs);
    json_tra(j, &r->final.tra, &r->initial.tra);
    if (r->has_catalogue) {
        vo_json_array_begin(j, "parts");
        for (size_t m = 0; m < r->nmounts && m < p->nmounts; m++) {
            vo_json_object_begin(j, NULL);
            vo_json_string(j, "mount", p->mounts[m].name);
            if (r->parts[m])
                vo_json_string(j, "part", r->parts[m]);
            else
                vo_json_null(j, "part");
            vo_json_object_end(j);
        }
        vo_json_array_end(j);
        vo_json_int(j, "catalogue_combinations", (long long)r->catalogue_tried);
        vo_json_int(j, "catalogue_failed", (long long)r->catalogue_failed);
        json_continuous(j, r);
    }
    json_history(j, r);
    vo_json_object_end(j);
}
