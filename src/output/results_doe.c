/* output/results_doe.c: the "doe" (contract 12.2) and "correlation" (contract 12.3) blocks of
 * results.json, SI like the rest. */
#include "output/results_impl.h"

static void best_json(vo_json *j, const vibopt_doe_result *r)
{
    if (r->best == VIBOPT_NOT_FOUND) {
        vo_json_null(j, "best");
        return;
    }
    size_t i = r->best;
    vo_json_object_begin(j, "best");
    vo_json_int(j, "point", (long long)(i + 1));
    vo_json_number(j, "objective", r->objective[i]);
    vo_json_vec(j, "variables", r->x + i * r->nvars, r->nvars);
    vo_json_vec(j, "metrics", r->values + i * r->nmetrics, r->nmetrics);
    vo_json_object_end(j);
}

/* Per variable: the bins (centres, counts) and per metric the mean in each bin (null in an
 * empty bin). */
static void effects_json(vo_json *j, const vibopt_doe_result *r)
{
    size_t nb = r->nbins, nm = r->nmetrics;
    vo_json_array_begin(j, "main_effects");
    for (size_t v = 0; v < r->nvars; v++) {
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "variable", r->var_names[v]);
        vo_json_vec(j, "bins", r->bin_x + v * nb, nb);
        vo_json_array_begin(j, "counts");
        for (size_t b = 0; b < nb; b++)
            vo_json_int(j, NULL, (long long)r->bin_count[v * nb + b]);
        vo_json_array_end(j);
        vo_json_array_begin(j, "metrics");
        for (size_t m = 0; m < nm; m++) {
            vo_json_object_begin(j, NULL);
            vo_json_string(j, "name", r->metrics[m].name);
            vo_json_array_begin(j, "mean");
            for (size_t b = 0; b < nb; b++)
                if (r->bin_count[v * nb + b])
                    vo_json_number(j, NULL, r->effect[(v * nm + m) * nb + b]);
                else
                    vo_json_null(j, NULL);
            vo_json_array_end(j);
            vo_json_object_end(j);
        }
        vo_json_array_end(j);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
}

void vo_results_doe_json(vo_json *j, const vibopt_doe_result *r)
{
    vo_json_object_begin(j, "doe");
    vo_json_string(j, "method", r->method);
    vo_json_int(j, "points", (long long)r->npoints);
    if (r->levels)
        vo_json_int(j, "levels", (long long)r->levels);
    else
        vo_json_int(j, "seed", (long long)r->seed);
    vo_json_string(j, "csv", "doe.csv");
    vo_json_array_begin(j, "variables");
    for (size_t v = 0; v < r->nvars; v++) {
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", r->var_names[v]);
        vo_json_number(j, "min", r->lo[v]);
        vo_json_number(j, "max", r->hi[v]);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_array_begin(j, "metrics");
    for (size_t m = 0; m < r->nmetrics; m++)
        vo_json_string(j, NULL, r->metrics[m].name);
    vo_json_array_end(j);
    vo_json_int(j, "feasible_points", (long long)r->nfeasible);
    vo_json_bool(j, "has_objective", r->has_objective);
    best_json(j, r);
    effects_json(j, r);
    vo_json_object_end(j);
}

void vo_results_correlation_json(vo_json *j, const vibopt_correlation *c)
{
    vo_json_object_begin(j, "correlation");
    vo_json_string(j, "paired_by", c->has_shapes ? "mac" : "frequency order");
    vo_json_array_begin(j, "pairs");
    for (size_t i = 0; i < c->nmeasured; i++) {
        vo_json_object_begin(j, NULL);
        vo_json_int(j, "measured", (long long)(i + 1));
        vo_json_int(j, "mode", (long long)c->pair[i]);
        vo_json_number(j, "measured_hz", c->measured_hz[i]);
        vo_json_number(j, "computed_hz", c->computed_hz[i]);
        vo_json_number(j, "frequency_error_percent", c->error_pct[i]);
        if (c->has_shapes)
            vo_json_number(j, "mac", c->pair_mac[i]);
        else
            vo_json_null(j, "mac");
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    if (c->has_shapes) {
        vo_json_array_begin(j, "mac");
        for (size_t i = 0; i < c->nmeasured; i++)
            vo_json_vec(j, NULL, c->mac + i * c->ncomputed, c->ncomputed);
        vo_json_array_end(j);
    } else {
        vo_json_null(j, "mac");
    }
    vo_json_object_end(j);
}
