/* output/csv_doe.c: doe.csv (contract 12.2): one row per point, the variables in the file's
 * units, every metric by its contract-8 name (SI, like results.json), feasible and the
 * objective; %.9g like the other CSV files. */
#include <stdio.h>
#include "output/csv.h"
#include "model/problem_impl.h"
#include "model/units.h"
#include "core/fileio.h"

/* One ",value" cell; a zero of either sign is written 0 (never "-0"). */
static void cell(FILE *f, double v)
{
    fprintf(f, ",%.9g", v == 0 ? 0.0 : v);
}

static void header(FILE *f, const vibopt_problem *p, const vibopt_doe_result *r)
{
    fputs("point", f);
    for (size_t j = 0; j < r->nvars; j++) {
        const char *u = vo_show_unit(p, (vo_quantity)r->var_quantity[j]);
        if (u && *u)
            fprintf(f, ",%s [%s]", r->var_names[j], u);
        else
            fprintf(f, ",%s", r->var_names[j]);
    }
    for (size_t m = 0; m < r->nmetrics; m++)
        fprintf(f, ",%s", r->metrics[m].name);
    fputs(",feasible,objective\n", f);
}

vibopt_status vo_csv_write_doe(const vibopt_problem *p, const vibopt_doe_result *r,
                               const char *dir, char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, "doe.csv", err);
    if (st != VIBOPT_OK)
        return st;
    header(o.f, p, r);
    for (size_t i = 0; i < r->npoints; i++) {
        fprintf(o.f, "%zu", i + 1);
        for (size_t j = 0; j < r->nvars; j++)
            cell(o.f, vo_show_value(p, (vo_quantity)r->var_quantity[j], r->x[i * r->nvars + j]));
        for (size_t m = 0; m < r->nmetrics; m++)
            cell(o.f, r->values[i * r->nmetrics + m]);
        fprintf(o.f, ",%d", r->feasible[i] ? 1 : 0);
        if (r->has_objective)
            cell(o.f, r->objective[i]);
        else
            fputc(',', o.f);
        fputc('\n', o.f);
    }
    return vo_outfile_commit(&o, err);
}
