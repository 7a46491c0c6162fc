/* output/summary_robust.c: the console's tolerance Monte Carlo: each metric's spread and the
 * yield table (README 'Robust design'), in the file's units. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "output/summary.h"
#include "vibopt/robust.h"

vo_quantity vo_robust_quantity(int q)
{
    switch (q) {
    case VIBOPT_RQ_FREQUENCY: return VO_Q_FREQUENCY;
    case VIBOPT_RQ_LENGTH: return VO_Q_LENGTH;
    case VIBOPT_RQ_ANGLE: return VO_Q_ANGLE;
    case VIBOPT_RQ_FORCE: return VO_Q_FORCE;
    case VIBOPT_RQ_FRACTION: return VO_Q_PERCENT;
    default: return VO_Q_NONE;
    }
}

static void metric_line(FILE *out, const vibopt_problem *p, const vibopt_robust_metric *m)
{
    vo_quantity q = vo_robust_quantity(m->quantity);
    char a[48], b[48], c[48], d[48];
    fprintf(out, "  %-44s %14s %14s %14s %14s", m->name, vo_show(a, sizeof a, p, q, m->mean, 4),
            vo_show(b, sizeof b, p, q, m->sd, 3), vo_show(c, sizeof c, p, q, m->p01, 4),
            vo_show(d, sizeof d, p, q, m->p99, 4));
    if (m->has_limit)
        fprintf(out, "  %s %s", m->bound, vo_show(a, sizeof a, p, q, m->limit, 4));
    fputc('\n', out);
}

static void pct(FILE *out, double v)
{
    if (isnan(v)) /* not estimated */
        fprintf(out, " %12s", "-");
    else
        fprintf(out, " %11.1f%%", 100 * v);
}

static void yield_table(FILE *out, const vibopt_robustness *r)
{
    fprintf(out, "  yield (share of the sample meeting each constraint):\n");
    fprintf(out, "    %-42s %12s", "constraint", "sample");
    if (r->optimised) {
        char h[32];
        snprintf(h, sizeof h, "fresh %zu", r->fresh_samples);
        fprintf(out, " %12s", h);
        if (r->has_det)
            fprintf(out, " %12s %12s", "determ.", "det. fresh");
    }
    fputc('\n', out);
    for (size_t k = 0; k < r->nyields; k++) {
        const vibopt_robust_yield *y = &r->yields[k];
        fprintf(out, "    %-42s", y->name);
        pct(out, y->yield);
        if (r->optimised) {
            pct(out, y->fresh);
            if (r->has_det) {
                pct(out, y->det);
                pct(out, y->det_fresh);
            }
            if (y->yield_short)
                fputs("  yield short", out);
        }
        fputc('\n', out);
    }
}

void vo_summary_robust(FILE *out, const vibopt_problem *p, const vibopt_robustness *r)
{
    fprintf(out, "tolerances: %zu samples (seed %lu, %s law, %s over %zu parameters)\n",
            r->samples, r->seed, r->distribution, r->sequence, r->parameters);
    fprintf(out, "  %-44s %14s %14s %14s %14s\n", "metric", "mean", "sd", "p01", "p99");
    for (size_t k = 0; k < r->nmetrics; k++)
        if (!strstr(r->metrics[k].name, ".decoupling") || r->metrics[k].has_limit)
            metric_line(out, p, &r->metrics[k]);
    if (r->nyields)
        yield_table(out, r);
    if (r->optimised) {
        fprintf(out, "  robust objective (%s, constraints at mean + %.3g sd for a %.4g%% yield): "
                     "%.6g", r->objective, r->z, 100 * r->yield_target, r->robust_objective);
        if (r->has_det)
            fprintf(out, "; deterministic optimum %.6g%s", r->det_robust_objective,
                    r->det_feasible ? "" : " (infeasible)");
        fputc('\n', out);
        fprintf(out, "  (the optimisation's constraint values above are the robust ones, mean "
                     "+/- z sd on the sample; its terms and nominal objective the nominal design's;"
                     " a fresh yield below %.4g%% is yield short: infeasible)\n",
                100 * r->yield_target);
    }
}
