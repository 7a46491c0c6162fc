/* study/plot.c: the trade study's charts: variants side by side, and the Pareto front. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <plplot.h>
#include "vibopt/objective.h"
#include "report/report_impl.h"
#include "study/study_impl.h"

static void bar(double x0, double x1, double y0, double y1, int color)
{
    PLFLT x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
    plcol0(color);
    plfill(4, x, y);
    plcol0(VO_C_FG);
    PLFLT bx[5] = {x0, x1, x1, x0, x0}, by[5] = {y0, y0, y1, y1, y0};
    plline(5, bx, by);
}

static void names_below(const vibopt_study_result *r)
{
    size_t n = r->nvariants;
    plcol0(VO_C_FG);
    plschr(0, 0.7);
    for (size_t i = 0; i < n; i++)
        plmtex("b", 1.5 + 1.1 * (double)(i % 2), ((double)i + 0.5) / (double)n, 0.5,
               r->variants[i].name);
    plschr(0, 0.8);
}

static void objective_panel(const vibopt_study_result *r)
{
    size_t n = r->nvariants;
    double top = 0;
    for (size_t i = 0; i < n; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        if (isfinite(v->objective_final))
            top = fmax(top, v->objective_final);
        if (isfinite(v->objective_initial))
            top = fmax(top, v->objective_initial);
    }
    top = top > 0 ? 1.15 * top : 1;
    vo_plot_frame(0, (double)n, 0, top, 0, "bc", "bcnstv");
    pllab("", "objective", "Objective per variant (bar: optimised, line: as given)");
    for (size_t i = 0; i < n; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        double x = (double)i;
        if (isfinite(v->objective_final))
            bar(x + 0.2, x + 0.8, 0, v->objective_final,
                v->feasible && v->status == VIBOPT_OK ? VO_C_GREEN : VO_C_AFTER);
        if (isfinite(v->objective_initial)) {
            PLFLT lx[2] = {x + 0.1, x + 0.9}, ly[2] = {v->objective_initial,
                                                        v->objective_initial};
            plcol0(VO_C_BEFORE);
            plwidth(2);
            plline(2, lx, ly);
            plwidth(1);
        }
    }
    names_below(r);
}

static void frequency_panel(const vibopt_study_result *r)
{
    size_t n = r->nvariants;
    double lo = INFINITY, hi = 0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(r->variants[i].f_min_hz) && r->variants[i].f_min_hz > 0)
            lo = fmin(lo, r->variants[i].f_min_hz);
        if (isfinite(r->variants[i].f_max_hz))
            hi = fmax(hi, r->variants[i].f_max_hz);
    }
    if (!(hi > lo)) {
        lo = 1;
        hi = 10;
    }
    vo_plot_frame(0, (double)n, 0, 1.15 * hi, 0, "bc", "bcnstv");
    pllab("", "frequency (Hz)", "Span of the natural frequencies");
    for (size_t i = 0; i < n; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        if (isfinite(v->f_min_hz) && isfinite(v->f_max_hz))
            bar((double)i + 0.35, (double)i + 0.65, v->f_min_hz, v->f_max_hz, VO_C_CRUISE);
    }
    names_below(r);
}

vibopt_status vo_plot_study_variants(const vibopt_study_result *r, const char *dir,
                                     const char *file, char *err)
{
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, dir, file, 1000, 380, 2, 1, err);
    if (st != VIBOPT_OK)
        return st;
    objective_panel(r);
    frequency_panel(r);
    return vo_plot_end(&pl, err);
}

/* An axis range for v: 10% margins; a span below 0.1% of the values (VO_PARETO_FLAT, or one
 * point) is widened to +-0.5% so that the ticks read differently, and *flat says so. */
static void axis(const PLFLT *v, size_t n, double *lo, double *hi, int *flat)
{
    double a = INFINITY, b = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        a = fmin(a, v[i]);
        b = fmax(b, v[i]);
    }
    double mag = fmax(fabs(a), fabs(b));
    *flat = !(b - a >= VO_PARETO_FLAT * mag);
    if (*flat) {
        double c = 0.5 * (a + b), h = mag > 0 ? 5e-3 * mag : 0.5;
        a = c - h;
        b = c + h;
    }
    *lo = a - 0.1 * (b - a);
    *hi = b + 0.1 * (b - a);
}

/* A line under the title when an axis is flat or the sweep left no front. */
static void pareto_note(const vibopt_study_result *r, const PLFLT *x, const PLFLT *y,
                        int xflat, int yflat)
{
    char note[200] = "";
    size_t n = r->npoints;
    if (r->pareto_status != VIBOPT_PARETO_FRONT && r->pareto_status != VIBOPT_PARETO_FLAT)
        snprintf(note, sizeof note, "%s", vibopt_pareto_status_text(r->pareto_status));
    else if (xflat || yflat)
        snprintf(note, sizeof note, "%s varies by less than 0.1%%: %.6g to %.6g",
                 vibopt_term_name(xflat ? r->pareto_x : r->pareto_y), xflat ? x[0] : y[n - 1],
                 xflat ? x[n - 1] : y[0]);
    if (note[0]) {
        plcol0(VO_C_FG);
        plschr(0, 0.7);
        plmtex("t", 0.9, 0.5, 0.5, note);
        plschr(0, 0.8);
    }
}

vibopt_status vo_plot_pareto(const vibopt_study_result *r, const char *dir, const char *file,
                             char *err)
{
    size_t n = r->npoints;
    PLFLT *x = calloc(2 * (n ? n : 1), sizeof *x), *y = x ? x + (n ? n : 1) : NULL;
    if (!x)
        return vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; i++) {
        x[i] = r->points[i].x;
        y[i] = r->points[i].y;
    }
    double lim[4];
    int xflat, yflat;
    axis(x, n, &lim[0], &lim[1], &xflat);
    axis(y, n, &lim[2], &lim[3], &yflat);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, dir, file, 700, 480, 1, 1, err);
    if (st == VIBOPT_OK) {
        char xl[128], yl[128], lab[24];
        snprintf(xl, sizeof xl, "%s, minimised", vo_pareto_axis_label(r->pareto_x));
        snprintf(yl, sizeof yl, "%s, <= epsilon", vo_pareto_axis_label(r->pareto_y));
        vo_plot_frame(lim[0], lim[1], lim[2], lim[3], 0, "bcnst", "bcnstv");
        pllab(xl, yl, "Pareto front (epsilon-constraint)");
        pareto_note(r, x, y, xflat, yflat);
        /* the kept points are non-dominated and sorted by x: the line is the front */
        if (n > 1) {
            plcol0(VO_C_BEFORE);
            plline((PLINT)n, x, y);
        }
        for (size_t i = 0; i < n; i++) {
            plcol0(VO_C_GREEN);
            plssym(0, 1.5);
            plpoin(1, &x[i], &y[i], 17);
            snprintf(lab, sizeof lab, "%zu", r->points[i].index);
            plcol0(VO_C_FG);
            plptex(x[i], y[i] + 0.03 * (lim[3] - lim[2]), 0, 0, 0.5, lab);
        }
        st = vo_plot_end(&pl, err);
    }
    free(x);
    return st;
}
