/* output/results_sensitivity.c: the sensitivity table (contract 12.1) in results.json and
 * sensitivity.csv. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "output/results_sensitivity.h"
#include "core/fileio.h"

static void rows_json(vo_json *j, const char *key, const vibopt_sensitivity_result *r,
                      const double *t)
{
    vo_json_array_begin(j, key);
    for (size_t i = 0; i < r->nmetrics; i++)
        vo_json_vec(j, NULL, t + i * r->nparams, r->nparams); /* NaN: null */
    vo_json_array_end(j);
}

void vo_results_sensitivity_json(vo_json *j, const vibopt_sensitivity_result *r)
{
    vo_json_object_begin(j, "sensitivity");
    vo_json_array_begin(j, "parameters");
    for (size_t k = 0; k < r->nparams; k++)
        vo_json_string(j, NULL, r->params[k]);
    vo_json_array_end(j);
    vo_json_array_begin(j, "metrics");
    for (size_t k = 0; k < r->nmetrics; k++)
        vo_json_string(j, NULL, r->metrics[k]);
    vo_json_array_end(j);
    rows_json(j, "derivative", r, r->derivative);
    rows_json(j, "elasticity", r, r->elasticity);
    vo_json_object_end(j);
}

/* A CSV field (after a comma unless first), quoted when it holds a comma, a quote or a line
 * break. */
static void field(FILE *f, int first, const char *s, const char *suffix)
{
    if (!first)
        fputc(',', f);
    if (!strpbrk(s, ",\"\n\r")) {
        fprintf(f, "%s%s", s, suffix);
        return;
    }
    fputc('"', f);
    for (; *s; s++)
        fputs(*s == '"' ? "\"\"" : (char[2]){*s, 0}, f);
    fprintf(f, "%s\"", suffix);
}

static void number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, ",%.9g", v == 0 ? 0.0 : v);
    else
        fputc(',', f);
}

vibopt_status vo_csv_write_sensitivity(const vibopt_sensitivity_result *r, const char *dir,
                                       char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, "sensitivity.csv", err);
    if (st != VIBOPT_OK)
        return st;
    fputs("metric,value", o.f);
    for (size_t k = 0; k < r->nparams; k++) {
        field(o.f, 0, r->params[k], ".derivative");
        field(o.f, 0, r->params[k], ".elasticity");
    }
    fputc('\n', o.f);
    for (size_t i = 0; i < r->nmetrics; i++) {
        field(o.f, 1, r->metrics[i], "");
        number(o.f, r->metric_value[i]);
        for (size_t k = 0; k < r->nparams; k++) {
            number(o.f, r->derivative[i * r->nparams + k]);
            number(o.f, r->elasticity[i * r->nparams + k]);
        }
        fputc('\n', o.f);
    }
    return vo_outfile_commit(&o, err);
}
