/* report/plot_sensitivity.c: the heat map of the sensitivity table's elasticities (contract
 * 12.1): one row per metric, one column per parameter, blue negative, red positive, the
 * colour scale symmetric about 0 up to the largest |elasticity|; a metric of 0 (no
 * elasticity) is drawn grey. */
#include <math.h>
#include <stdio.h>
#include <plplot.h>
#include "report/report_impl.h"
#include "vibopt/sensitivity.h"

/* The largest |elasticity| of the table (1 when there is none). */
static double scale_of(const vibopt_sensitivity_result *s)
{
    double e = 0;
    for (size_t i = 0; i < s->nmetrics * s->nparams; i++)
        if (isfinite(s->elasticity[i]))
            e = fmax(e, fabs(s->elasticity[i]));
    return e > 0 ? e : 1;
}

static void cell(double x0, double y0, double e, double emax, int numbers)
{
    PLFLT x[4] = {x0, x0 + 1, x0 + 1, x0}, y[4] = {y0, y0, y0 + 1, y0 + 1};
    if (isfinite(e)) {
        plcol1(0.5 + 0.5 * e / emax);
        plfill(4, x, y);
    } else {
        plcol0(VO_C_LIGHT);
        plfill(4, x, y);
    }
    if (numbers && isfinite(e)) {
        char lab[32];
        snprintf(lab, sizeof lab, "%+.2f", fabs(e) < 0.005 ? 0.0 : e);
        plcol0(fabs(e) > 0.6 * emax ? VO_C_BG : VO_C_FG);
        plptex(x0 + 0.5, y0 + 0.35, 0, 0, 0.5, lab);
    }
}

vibopt_status vo_plot_sensitivity(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    const vibopt_sensitivity_result *s = r->run->sensitivity;
    size_t np = s->nparams, nm = s->nmetrics;
    int w = 320 + 46 * (int)np, h = 150 + 22 * (int)nm;
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, w < 700 ? 700 : w, h, 1, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    PLFLT pos[3] = {0, 0.5, 1}, rr[3] = {0.1, 1, 0.75}, gg[3] = {0.3, 1, 0.1},
          bb[3] = {0.75, 1, 0.1};
    plscmap1l(1, 3, pos, rr, gg, bb, NULL);
    double emax = scale_of(s);
    pladv(0);
    plvpor(0.3, 0.97, 120.0 / h, 1 - 30.0 / h);
    plwind(0, (double)(np ? np : 1), 0, (double)(nm ? nm : 1));
    plschr(0, 0.6);
    for (size_t i = 0; i < nm; i++)
        for (size_t j = 0; j < np; j++)
            cell((double)j, (double)(nm - 1 - i), s->elasticity[i * np + j], emax, np <= 24);
    plcol0(VO_C_FG);
    plbox("bc", 1, 0, "bc", 1, 0);
    for (size_t i = 0; i < nm; i++)
        plmtex("lv", 0.6, 1 - ((double)i + 0.5) / (double)nm, 1, s->metrics[i]);
    for (size_t j = 0; j < np; j++)
        plmtex("bv", 0.6, ((double)j + 0.5) / (double)np, 1, s->param_labels[j]);
    plschr(0, 0.8);
    char title[128];
    snprintf(title, sizeof title, "Elasticities (p/m) dm/dp; colour scale +-%.3g", emax);
    plmtex("t", 1.0, 0.5, 0.5, title);
    return vo_plot_end(&pl, r->err);
}
