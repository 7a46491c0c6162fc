/* report/report_doe.c: the report's design of experiments (contract 12.2: the best feasible
 * point, a main-effect table and main-effect plots) and correlation with measured modes
 * (contract 12.3: the pairing table and a MAC heat map). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <plplot.h>
#include "report/report_impl.h"
#include "vibopt/doe.h"
#include "vibopt/correlate.h"

#define PANEL_MAX 12        /* main-effect panels drawn (the table lists every variable) */

static int is_frequency(const char *name)
{
    return strncmp(name, "mode", 4) == 0 && strstr(name, ".frequency_hz") != NULL;
}

/* One panel: the mean of every mode frequency per bin of variable v (file units). */
static void effect_panel(const vibopt_problem *p, const vibopt_doe_result *e, size_t v)
{
    size_t nb = e->nbins, nm = e->nmetrics;
    vo_quantity q = (vo_quantity)e->var_quantity[v];
    PLFLT x[64], y[64];
    double ylo = HUGE_VAL, yhi = -HUGE_VAL;
    for (size_t m = 0; m < nm; m++)
        for (size_t b = 0; is_frequency(e->metrics[m].name) && b < nb; b++)
            if (e->bin_count[v * nb + b]) {
                ylo = fmin(ylo, e->effect[(v * nm + m) * nb + b]);
                yhi = fmax(yhi, e->effect[(v * nm + m) * nb + b]);
            }
    if (!(yhi >= ylo)) {
        ylo = 0;
        yhi = 1;
    }
    double pad = 0.05 * (yhi - ylo) + 1e-3;
    double xlo = vo_show_value(p, q, e->lo[v]), xhi = vo_show_value(p, q, e->hi[v]);
    if (!(xhi > xlo))
        xhi = xlo + 1;
    plenv(xlo, xhi, ylo - pad, yhi + pad, 0, 0);
    char lab[160];
    const char *u = vo_show_unit(p, q);
    snprintf(lab, sizeof lab, "%s%s%s%s", e->var_names[v], u && *u ? " (" : "", u ? u : "",
             u && *u ? ")" : "");
    pllab(lab, "mean frequency (Hz)", e->var_names[v]);
    int colour = VO_C_BEFORE;
    for (size_t m = 0; m < nm; m++) {
        if (!is_frequency(e->metrics[m].name))
            continue;
        PLINT k = 0;
        for (size_t b = 0; b < nb && b < 64; b++)
            if (e->bin_count[v * nb + b]) {
                x[k] = vo_show_value(p, q, e->bin_x[v * nb + b]);
                y[k++] = e->effect[(v * nm + m) * nb + b];
            }
        plcol0(colour);
        plline(k, x, y);
        plpoin(k, x, y, 17);
        colour = colour == VO_C_BEFORE ? VO_C_AFTER : VO_C_BEFORE;
    }
    plcol0(VO_C_FG);
}

static vibopt_status plot_effects(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    const vibopt_doe_result *e = r->run->doe;
    size_t n = e->nvars < PANEL_MAX ? e->nvars : PANEL_MAX;
    int nx = n < 3 ? (int)n : 3, ny = (int)((n + 2) / 3);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 300 * nx, 240 * ny, nx, ny, r->err);
    if (st != VIBOPT_OK)
        return st;
    for (size_t v = 0; v < n; v++)
        effect_panel(r->run->problem, e, v);
    return vo_plot_end(&pl, r->err);
}

/* Each metric's main-effect range per variable: the largest minus the smallest bin mean. */
static void effect_table(vo_doc *d, const vibopt_doe_result *e)
{
    size_t nb = e->nbins, nm = e->nmetrics, nv = e->nvars < VO_DOC_CELLS - 1 ? e->nvars
                                                                              : VO_DOC_CELLS - 1;
    vo_doc_table(d);
    vo_doc_cell(d, "metric (SI)");
    for (size_t v = 0; v < nv; v++)
        vo_doc_cell(d, "%s", e->var_names[v]);
    vo_doc_row(d);
    for (size_t m = 0; m < nm; m++) {
        vo_doc_cell(d, "%s", e->metrics[m].name);
        for (size_t v = 0; v < nv; v++) {
            double lo = HUGE_VAL, hi = -HUGE_VAL;
            for (size_t b = 0; b < nb; b++)
                if (e->bin_count[v * nb + b]) {
                    lo = fmin(lo, e->effect[(v * nm + m) * nb + b]);
                    hi = fmax(hi, e->effect[(v * nm + m) * nb + b]);
                }
            if (hi >= lo)
                vo_doc_cell(d, "%.4g", hi - lo);
            else
                vo_doc_cell(d, "-");
        }
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_doe(vo_rep *r, vo_doc *d)
{
    const vibopt_doe_result *e = r->run->doe;
    if (!e)
        return;
    const vibopt_problem *p = r->run->problem;
    vo_doc_heading(d, 1, "doe", "Design of experiments");
    if (e->levels)
        vo_doc_para(d, "Full factorial of %zu levels over %zu design variables: %zu points of "
                    "the design variables' box, each analysed as the optimiser analyses a "
                    "design; every row is in doe.csv.", e->levels, e->nvars, e->npoints);
    else
        vo_doc_para(d, "%s sample of %zu points (seed %lu) of the %zu design variables' box, "
                    "each analysed as the optimiser analyses a design; every row is in "
                    "doe.csv.", strcmp(e->method, "lhs") == 0 ? "Latin hypercube" : "Sobol",
                    e->npoints, e->seed, e->nvars);
    vo_doc_para(d, "%zu of %zu points are feasible.", e->nfeasible, e->npoints);
    if (e->best != (size_t)-1) {
        vo_doc_para(d, "Best feasible point: point %zu, objective %.6g.", e->best + 1,
                    e->objective[e->best]);
        vo_doc_table(d);
        vo_doc_cell(d, "variable");
        vo_doc_cell(d, "value");
        vo_doc_row(d);
        for (size_t v = 0; v < e->nvars; v++) {
            vo_quantity q = (vo_quantity)e->var_quantity[v];
            vo_doc_cell(d, "%s", e->var_names[v]);
            vo_doc_cell(d, "%.6g %s", vo_show_value(p, q, e->x[e->best * e->nvars + v]),
                        vo_show_unit(p, q));
            vo_doc_row(d);
        }
        vo_doc_table_end(d);
    } else {
        vo_doc_para(d, "Best feasible point: none (%s).",
                    e->has_objective ? "no point meets every constraint"
                                     : "the design section has no objective terms");
    }
    vo_doc_heading(d, 2, "doe-effects", "Main effects");
    vo_doc_para(d, "Per variable the metric's mean over the points in each of %zu %s; the "
                "table gives the spread of those means (largest minus smallest), in SI like "
                "results.json.", e->nbins, e->levels ? "levels" : "equal-width bins");
    effect_table(d, e);
    vo_rep_plot(r, d, plot_effects, 0, "plot-doe-effects.svg",
                "Main effects: the mean of each natural frequency per bin of each design "
                "variable (the first 12 variables).");
}

/* ---- correlation ------------------------------------------------------------------------- */

static vibopt_status plot_mac(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    const vibopt_correlation *c = r->run->correlation;
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 480, 400, 1, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    double nm = (double)c->nmeasured, nc = (double)c->ncomputed;
    plenv(0.5, nc + 0.5, 0.5, nm + 0.5, 0, 0);
    pllab("computed mode", "measured mode", "MAC");
    for (size_t i = 0; i < c->nmeasured; i++)
        for (size_t j = 0; j < c->ncomputed; j++) {
            double v = c->mac[i * c->ncomputed + j];
            PLFLT x[4] = {(double)j + 0.5, (double)j + 1.5, (double)j + 1.5, (double)j + 0.5};
            PLFLT y[4] = {(double)i + 0.5, (double)i + 0.5, (double)i + 1.5, (double)i + 1.5};
            plcol1(v);
            plfill(4, x, y);
            char t[16];
            snprintf(t, sizeof t, "%.2f", v);
            plcol0(v > 0.5 ? VO_C_BG : VO_C_FG);
            plptex((double)j + 1, (double)i + 1, 1, 0, 0.5, t);
        }
    plcol0(VO_C_FG);
    return vo_plot_end(&pl, r->err);
}

void vo_rep_correlation(vo_rep *r, vo_doc *d)
{
    const vibopt_correlation *c = r->run->correlation;
    if (!c)
        return;
    static const char *const head[] = {"measured", "measured (Hz)", "mode", "computed (Hz)",
                                       "error (%)", "MAC", NULL};
    vo_doc_heading(d, 1, "correlation", "Correlation with measured modes");
    vo_doc_para(d, "%s", c->has_shapes
                             ? "Paired by MAC (plain inner product of the DOF vectors): the "
                               "largest MAC left pairs its measured and computed mode, both "
                               "leave, and so on. Error = 100 (computed - measured) / measured."
                             : "Measured modes without shapes: paired in frequency order (the "
                               "k-th lowest measured with the k-th computed mode). Error = 100 "
                               "(computed - measured) / measured.");
    vo_doc_table_head(d, head);
    for (size_t i = 0; i < c->nmeasured; i++) {
        vo_doc_cell(d, "%zu", i + 1);
        vo_doc_cell(d, "%.4g", c->measured_hz[i]);
        vo_doc_cell(d, "%zu", c->pair[i]);
        vo_doc_cell(d, "%.4g", c->computed_hz[i]);
        vo_doc_cell(d, "%+.2f", c->error_pct[i]);
        if (c->has_shapes)
            vo_doc_cell(d, "%.3f", c->pair_mac[i]);
        else
            vo_doc_cell(d, "-");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
    if (c->has_shapes)
        vo_rep_plot(r, d, plot_mac, 0, "plot-mac.svg",
                    "MAC of every measured (rows) against every computed mode (columns).");
}
