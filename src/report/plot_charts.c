/* report/plot_charts.c: the report's mode charts: frequency map and KED heat map (the layout
 * views are in report/plot_layout.c). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <plplot.h>
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

static const char *const hb_dof[6] = {"X", "Y", "Z", "#ga", "#gb", "#gg"};

/* Short DOF label for a chart ("Z", "engine Z" with several bodies). */
static void dof_short(const vibopt_problem *p, size_t k, char *buf, size_t len)
{
    if (p->nbodies == 1)
        snprintf(buf, len, "%s", hb_dof[k % 6]);
    else
        snprintf(buf, len, "%s %s", p->bodies[k / 6].name, hb_dof[k % 6]);
}

/* ---- frequency map ---- */

static double clamp_lo(double f) { return f > 0.1 ? f : 0.1; }

static void freq_limits(const vo_rep *r, double *lo, double *hi)
{
    double a = INFINITY, b = 0;
    for (size_t d = 0; d < r->ndesigns; d++) {
        const vibopt_modes *m = vibopt_analysis_modes(r->a[d]);
        for (size_t i = 0; i < m->n; i++) {
            a = fmin(a, clamp_lo(m->freq_hz[i]));
            b = fmax(b, clamp_lo(m->freq_hz[i]));
        }
    }
    for (size_t i = 0; i < r->nbands; i++) {
        a = fmin(a, clamp_lo(r->bands[i].flo));
        b = fmax(b, r->bands[i].fhi);
    }
    const vo_constraint *c = vo_design_constraint(&r->p[0]->design, VIBOPT_CONS_FREQUENCY);
    if (c && c->has_min)
        a = fmin(a, clamp_lo(c->min));
    if (c && c->has_max)
        b = fmax(b, c->max);
    if (!(a < INFINITY) || !(b > a)) {
        a = 1;
        b = 100;
    }
    *lo = log10(a / 1.4);
    *hi = log10(b * 1.4);
}

static void shade(double x0, double x1, double y0, double y1, int color)
{
    PLFLT x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
    plcol0(color);
    plfill(4, x, y);
}

static void draw_bands(const vo_rep *r, double ytop)
{
    static const int light[3] = {VO_C_IDLE, VO_C_CRUISE, VO_C_LIGHT};
    static const int dark[3] = {VO_C_IDLE_DARK, VO_C_CRUISE_DARK, VO_C_GREY};
    static const char *const name[3] = {"idle", "cruise", "avoid"};
    for (size_t i = 0; i < r->nbands; i++) {
        const vo_band *b = &r->bands[i];
        shade(log10(clamp_lo(b->flo)), log10(clamp_lo(b->fhi)), 0, ytop, light[b->kind]);
    }
    for (size_t i = 0; i < r->nbands; i++) {
        const vo_band *b = &r->bands[i];
        shade(log10(clamp_lo(b->lo)), log10(clamp_lo(b->hi)), 0, ytop, dark[b->kind]);
        char lab[64];
        if (b->kind == 2)
            snprintf(lab, sizeof lab, "avoid");
        else
            snprintf(lab, sizeof lab, "%s x%g", name[b->kind], b->order);
        plcol0(VO_C_FG);
        plschr(0, 0.6);
        plptex(0.5 * (log10(clamp_lo(b->lo)) + log10(clamp_lo(b->hi))), ytop - 0.12 -
               0.12 * (double)(i % 2), 0, 0, 0.5, lab);
        plschr(0, 0.8);
    }
}

static void draw_window(const vo_rep *r, double ytop)
{
    const vo_constraint *c = vo_design_constraint(&r->p[0]->design, VIBOPT_CONS_FREQUENCY);
    double v[2] = {c ? c->min : 0, c ? c->max : 0};
    int has[2] = {c && c->has_min, c && c->has_max};
    plcol0(VO_C_GREEN);
    plwidth(2);
    pllsty(2);
    for (int i = 0; i < 2; i++) {
        if (!has[i] || !(v[i] > 0))
            continue;
        PLFLT x[2] = {log10(v[i]), log10(v[i])}, y[2] = {0, ytop};
        plline(2, x, y);
        plptex(x[0], ytop - 0.05, 0, 0, i ? 1.1 : -0.1, i ? "window max" : "window min");
    }
    pllsty(1);
    plwidth(1);
}

static void draw_modes(const vo_rep *r)
{
    static const int col[2] = {VO_C_BEFORE, VO_C_AFTER};
    for (size_t d = 0; d < r->ndesigns; d++) {
        const vibopt_modes *m = vibopt_analysis_modes(r->a[d]);
        double y = (double)(d + 1);
        int c = r->ndesigns == 2 ? col[d] : VO_C_AFTER;
        for (size_t i = 0; i < m->n; i++) {
            PLFLT x = log10(clamp_lo(m->freq_hz[i])), yy = y;
            char lab[96];
            plcol0(c);
            plssym(0, 1.3);
            plpoin(1, &x, &yy, 17);
            PLFLT ln[2] = {x, x}, ly[2] = {y - 0.15, y + 0.15};
            plline(2, ln, ly);
            dof_short(r->p[d], m->dominant[i], lab, sizeof lab);
            plcol0(VO_C_FG);
            plschr(0, 0.65);
            plptex(x, y + ((i % 2) ? -0.3 : 0.22), 0, 0, 0.5, lab);
            plschr(0, 0.8);
        }
        plmtex("lv", 0.8, y / (double)(r->ndesigns + 1), 1, r->label[d]);
    }
}

vibopt_status vo_plot_freqmap(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    vo_plot pl;
    double lo, hi, ytop = (double)r->ndesigns + 1;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 800, 300, 1, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    freq_limits(r, &lo, &hi);
    pladv(0);
    plvpor(0.12, 0.97, 0.18, 0.88);
    plwind(lo, hi, 0, ytop);
    draw_bands(r, ytop);
    draw_window(r, ytop);
    draw_modes(r);
    plcol0(VO_C_FG);
    plbox("bcnstl", 0, 0, "bc", 0, 0);
    pllab("frequency (Hz, log scale)", "", "Natural frequencies against the excitation bands");
    return vo_plot_end(&pl, r->err);
}

/* ---- KED heat map ---- */

static void ked_panel(const vo_rep *r, size_t d)
{
    const vibopt_modes *m = vibopt_analysis_modes(r->a[d]);
    size_t n = m->n;
    char lab[96], title[128];
    snprintf(title, sizeof title, "Kinetic energy distribution (%%): %s", r->label[d]);
    plenv(0, (double)n, 0, (double)n, 0, -2);
    for (size_t mo = 0; mo < n; mo++)
        for (size_t k = 0; k < n; k++) {
            double e = m->ked[mo * n + k];
            e = e < 0 ? 0 : (e > 1 ? 1 : e);
            double y0 = (double)(n - 1 - k);
            PLFLT x[4] = {(double)mo, (double)mo + 1, (double)mo + 1, (double)mo};
            PLFLT y[4] = {y0, y0, y0 + 1, y0 + 1};
            plcol1(e);
            plfill(4, x, y);
            if (n <= 12 && e >= 0.005) {
                snprintf(lab, sizeof lab, "%.0f", 100 * e);
                plcol0(e > 0.55 ? VO_C_BG : VO_C_FG);
                plptex((double)mo + 0.5, y0 + 0.35, 0, 0, 0.5, lab);
            }
        }
    plcol0(VO_C_FG);
    plbox("bc", 1, 0, "bc", 1, 0);
    for (size_t mo = 0; mo < n; mo++) {
        snprintf(lab, sizeof lab, "%.1f", m->freq_hz[mo]);
        plmtex("b", 1.2, ((double)mo + 0.5) / (double)n, 0.5, lab);
    }
    for (size_t k = 0; k < n; k++) {
        dof_short(r->p[d], k, lab, sizeof lab);
        plmtex("lv", 0.6, 1 - ((double)k + 0.5) / (double)n, 1, lab);
    }
    plmtex("b", 2.8, 0.5, 0.5, "mode frequency (Hz)");
    plmtex("t", 1.0, 0.5, 0.5, title);
}

vibopt_status vo_plot_ked(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    vo_plot pl;
    int nx = (int)r->ndesigns;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 430 * nx, 400, nx, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    PLFLT pos[2] = {0, 1}, rr[2] = {1, 0.1}, gg[2] = {1, 0.25}, bb[2] = {1, 0.6};
    plscmap1l(1, 2, pos, rr, gg, bb, NULL);
    for (size_t d = 0; d < r->ndesigns; d++)
        ked_panel(r, d);
    return vo_plot_end(&pl, r->err);
}
