/* output/results_robust.c: the "robustness" block of results.json (README 'Robust design';
 * contract section 8), SI like the rest. */
#include <math.h>
#include "output/results_impl.h"

static void metric_json(vo_json *j, const vibopt_robust_metric *m)
{
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "name", m->name);
    vo_json_number(j, "mean", m->mean);
    vo_json_number(j, "sd", m->sd);
    vo_json_number(j, "min", m->min);
    vo_json_number(j, "max", m->max);
    vo_json_number(j, "p01", m->p01);
    vo_json_number(j, "p99", m->p99);
    if (m->has_limit) {
        vo_json_number(j, "limit", m->limit);
        vo_json_string(j, "bound", m->bound);
    }
    vo_json_object_end(j);
}

/* A yield, or null where it was not estimated (NaN). */
static void share(vo_json *j, const char *key, double v)
{
    if (isnan(v))
        vo_json_null(j, key);
    else
        vo_json_number(j, key, v);
}

static void yield_json(vo_json *j, const vibopt_robustness *r, const vibopt_robust_yield *y)
{
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "name", y->name);
    vo_json_number(j, "yield", y->yield);
    if (r->optimised) {
        share(j, "yield_fresh", y->fresh);
        vo_json_bool(j, "yield_short", y->yield_short);
        if (r->has_det) {
            share(j, "deterministic_yield", y->det);
            share(j, "deterministic_yield_fresh", y->det_fresh);
        }
    }
    vo_json_object_end(j);
}

static void optimisation_json(vo_json *j, const vibopt_robustness *r)
{
    vo_json_object_begin(j, "optimization");
    vo_json_string(j, "objective", r->objective);
    vo_json_number(j, "yield_target", r->yield_target);
    vo_json_number(j, "z", r->z);
    vo_json_number(j, "robust_objective", r->robust_objective);
    vo_json_int(j, "fresh_samples", (long long)r->fresh_samples);
    if (r->has_det) {
        vo_json_object_begin(j, "deterministic");
        vo_json_number(j, "robust_objective", r->det_robust_objective);
        vo_json_bool(j, "feasible", r->det_feasible);
        vo_json_object_end(j);
    } else {
        vo_json_null(j, "deterministic");
    }
    vo_json_object_end(j);
}

void vo_results_robust_json(vo_json *j, const vibopt_robustness *r)
{
    vo_json_object_begin(j, "robustness");
    vo_json_int(j, "samples", (long long)r->samples);
    vo_json_int(j, "seed", (long long)r->seed);
    vo_json_string(j, "distribution", r->distribution);
    vo_json_string(j, "sequence", r->sequence);
    vo_json_int(j, "parameters", (long long)r->parameters);
    vo_json_array_begin(j, "metrics");
    for (size_t k = 0; k < r->nmetrics; k++)
        metric_json(j, &r->metrics[k]);
    vo_json_array_end(j);
    vo_json_array_begin(j, "constraints");
    for (size_t k = 0; k < r->nyields; k++)
        yield_json(j, r, &r->yields[k]);
    vo_json_array_end(j);
    if (r->optimised)
        optimisation_json(j, r);
    vo_json_object_end(j);
}
