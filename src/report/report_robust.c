/* report/report_robust.c: the report's tolerance Monte Carlo (README 'Robust design'): the
 * metrics' spread, the yield table, and histograms of the frequencies and of every
 * constrained quantity with its limit drawn. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <plplot.h>
#include "report/report_impl.h"
#include "output/summary.h"
#include "vibopt/robust.h"

#define NBINS 16

static int is_frequency(const vibopt_robust_metric *m)
{
    return strstr(m->name, ".frequency_hz") != NULL && strncmp(m->name, "mode", 4) == 0;
}

/* One histogram panel of metric m (values in p's units), its limit as a vertical line. */
static void histogram(const vibopt_problem *p, const vibopt_robust_metric *m, size_t n)
{
    vo_quantity q = vo_robust_quantity(m->quantity);
    PLFLT x[NBINS], y[NBINS] = {0}, v[2], lo, hi, top = 1;
    PLFLT *val = malloc(n * sizeof *val);
    if (!val)
        return;
    for (size_t i = 0; i < n; i++)
        val[i] = vo_show_value(p, q, m->values[i]);
    double lim = m->has_limit ? vo_show_value(p, q, m->limit) : 0;
    /* bins over the sample's range; the window also takes in the limit */
    double dlo, dhi;
    vo_plot_range(val, n, 0.02, &dlo, &dhi);
    lo = dlo;
    hi = dhi;
    if (m->has_limit) {
        lo = fmin(lo, lim - 0.02 * (dhi - dlo));
        hi = fmax(hi, lim + 0.02 * (dhi - dlo));
    }
    double w = (dhi - dlo) / NBINS;
    for (int b = 0; b < NBINS; b++)
        x[b] = dlo + (b + 0.5) * w;
    for (size_t i = 0; i < n; i++) {
        int b = (int)floor((val[i] - dlo) / w);
        b = b < 0 ? 0 : b >= NBINS ? NBINS - 1 : b;
        y[b] += 1;
        top = fmax(top, y[b]);
    }
    char unit[64];
    snprintf(unit, sizeof unit, "%s", vo_show_unit(p, q));
    plenv(lo, hi, 0, 1.1 * top, 0, 0);
    pllab(unit, "samples", m->name);
    plcol0(VO_C_BEFORE);
    plbin(NBINS, x, y, PL_BIN_CENTRED | PL_BIN_NOEXPAND);
    if (m->has_limit) {
        plcol0(VO_C_AFTER);
        plwidth(2);
        v[0] = v[1] = lim;
        PLFLT yy[2] = {0, 1.1 * top};
        plline(2, v, yy);
        plwidth(1);
    }
    plcol0(VO_C_FG);
    free(val);
}

/* The panels of the metrics that pass keep (frequencies or constrained quantities). */
static vibopt_status panels(const vo_rep *r, const char *file, int frequencies)
{
    const vibopt_robustness *rb = r->run->robustness;
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    size_t count = 0;
    for (size_t k = 0; k < rb->nmetrics; k++)
        count += (size_t)(frequencies ? is_frequency(&rb->metrics[k]) : rb->metrics[k].has_limit);
    int nx = count < 3 ? (int)count : 3, ny = (int)((count + 2) / 3);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 300 * nx, 240 * ny, nx, ny, r->err);
    if (st != VIBOPT_OK)
        return st;
    for (size_t k = 0; k < rb->nmetrics; k++)
        if (frequencies ? is_frequency(&rb->metrics[k]) : rb->metrics[k].has_limit)
            histogram(p, &rb->metrics[k], rb->samples);
    return vo_plot_end(&pl, r->err);
}

static vibopt_status plot_frequencies(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    return panels(r, file, 1);
}

static vibopt_status plot_constraints(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    return panels(r, file, 0);
}

static void metric_table(vo_doc *d, const vibopt_problem *p, const vibopt_robustness *rb)
{
    static const char *const head[] = {"metric", "unit", "mean", "sd", "min", "max", "p01",
                                       "p99", "limit", NULL};
    vo_doc_table_head(d, head);
    for (size_t k = 0; k < rb->nmetrics; k++) {
        const vibopt_robust_metric *m = &rb->metrics[k];
        vo_quantity q = vo_robust_quantity(m->quantity);
        const double v[6] = {m->mean, m->sd, m->min, m->max, m->p01, m->p99};
        vo_doc_cell(d, "%s", m->name);
        vo_doc_cell(d, "%s", vo_show_unit(p, q));
        for (int i = 0; i < 6; i++)
            vo_doc_cell(d, "%.5g", vo_show_value(p, q, v[i]));
        if (m->has_limit)
            vo_doc_cell(d, "%s %.5g", m->bound, vo_show_value(p, q, m->limit));
        else
            vo_doc_cell(d, "-");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void share_cell(vo_doc *d, double v)
{
    if (isnan(v)) /* not estimated */
        vo_doc_cell(d, "-");
    else
        vo_doc_cell(d, "%.1f %%", 100 * v);
}

static void yield_table(vo_doc *d, const vibopt_robustness *rb)
{
    vo_doc_table(d);
    vo_doc_cell(d, "constraint");
    vo_doc_cell(d, "yield (%zu samples)", rb->samples);
    if (rb->optimised) {
        vo_doc_cell(d, "fresh sample (%zu)", rb->fresh_samples);
        if (rb->has_det) {
            vo_doc_cell(d, "deterministic optimum");
            vo_doc_cell(d, "deterministic, fresh");
        }
    }
    vo_doc_row(d);
    for (size_t k = 0; k < rb->nyields; k++) {
        const vibopt_robust_yield *y = &rb->yields[k];
        vo_doc_cell(d, "%s", y->name);
        share_cell(d, y->yield);
        if (rb->optimised) {
            if (y->yield_short)
                vo_doc_cell(d, "%.1f %% yield short", 100 * y->fresh);
            else
                share_cell(d, y->fresh);
            if (rb->has_det) {
                share_cell(d, y->det);
                share_cell(d, y->det_fresh);
            }
        }
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_robust(vo_rep *r, vo_doc *d)
{
    const vibopt_robustness *rb = r->run->robustness;
    if (!rb)
        return;
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    vo_doc_heading(d, 1, "robustness", "Robustness: tolerance Monte Carlo");
    vo_doc_para(d, "%zu samples of the %s design (seed %lu): %s laws on %zu toleranced "
                "parameters, points of the %s sequence. Modes are numbered in frequency order "
                "within each sample.", rb->samples, r->ndesigns > 1 ? "optimised" : "given",
                rb->seed, rb->distribution, rb->parameters, rb->sequence);
    metric_table(d, p, rb);
    if (rb->nyields) {
        vo_doc_heading(d, 2, "yield", "Yield");
        yield_table(d, rb);
    }
    if (rb->optimised) {
        vo_doc_para(d, "Robust optimisation: objective %s over the sample, every constraint at "
                    "mean + %.3g sd (a %.4g %% yield under a normal spread); a constraint "
                    "whose fresh-sample yield is below %.4g %% is yield short and makes the "
                    "design infeasible. Robust objective of the optimum: %.6g.", rb->objective,
                    rb->z, 100 * rb->yield_target, 100 * rb->yield_target, rb->robust_objective);
        if (rb->has_det)
            vo_doc_para(d, "The deterministic optimum of the same file (optimised without "
                        "robust:) scores %.6g on the same sample%s.", rb->det_robust_objective,
                        rb->det_feasible ? "" : " (it ended infeasible)");
    }
    vo_rep_plot(r, d, plot_frequencies, 0, "plot-robust-frequencies.svg",
                "Natural frequencies over the tolerance sample.");
    if (rb->nyields)
        vo_rep_plot(r, d, plot_constraints, 0, "plot-robust-constraints.svg",
                    "Every constrained quantity over the tolerance sample; the red line is "
                    "its limit.");
}
