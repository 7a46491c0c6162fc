/* report/plot_responses.c: shock time histories, frequency responses and optimiser convergence. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <plplot.h>
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "vibopt/optimize.h"
#include "solve/analysis_impl.h"
#include "solve/shock_impl.h"
#include "report/report_impl.h"

#define NT 400
static const int series_col[] = {VO_C_BEFORE, VO_C_AFTER, VO_C_GREEN, VO_C_PURPLE,
                                 VO_C_FG, VO_C_IDLE_DARK, VO_C_CRUISE_DARK};
#define NCOL (sizeof series_col / sizeof series_col[0])

/* A length (m) in the file's length unit, the unit the plots are drawn in. */
static double len(const vo_rep *r, double si)
{
    return vo_show_value(r->p[0], VO_Q_LENGTH, si);
}

/* Sampled mount deflections (file units) of one design: d[(t * nm + m) * 3 + axis]. */
typedef struct history {
    double t[NT];
    double *d;
} history;

static vibopt_status sample_shock(const vo_rep *r, size_t k, size_t idx, history *h)
{
    const vibopt_problem *p = r->p[k];
    size_t nm = p->nmounts;
    h->d = malloc(NT * 3 * (nm ? nm : 1) * sizeof *h->d);
    if (!h->d)
        return VIBOPT_ENOMEM;
    vibopt_status st = vibopt_shock_run(r->shock[k], p, idx);
    double tend = vibopt_shock_get(r->shock[k], idx)->t_end;
    for (size_t i = 0; st == VIBOPT_OK && i < NT; i++) {
        h->t[i] = tend * (double)i / (NT - 1);
        st = vibopt_shock_response(r->shock[k], idx, h->t[i], NULL, h->d + i * 3 * nm);
        for (size_t j = 0; j < 3 * nm; j++) {
            /* the total deflection, which the travel limits and snubber gaps bound */
            double op = vo_shock_operating_deflection(vo_shock_of(r->shock[k], idx), j / 3)[j % 3];
            double v = h->d[i * 3 * nm + j];
            h->d[i * 3 * nm + j] = len(r, op != 0 ? op + v : v);
        }
    }
    return st;
}

/* Snubber gaps of the last design's laws as thin dashed lines (the region beyond them is
 * where the snubber's rate adds). */
static void snubber_gaps(const vo_rep *r, int axis, double tmax)
{
    const vibopt_problem *p = vo_shock_law_problem(r->shock[r->ndesigns - 1],
                                                   r->p[r->ndesigns - 1]);
    plwidth(1);
    pllsty(2);
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_law *L = &p->mounts[m].law[axis];
        if (L->kind != VO_LAW_SNUBBER)
            continue;
        PLFLT tx[2] = {0, tmax}, hi[2], lo[2];
        hi[0] = hi[1] = len(r, L->gap_hi);
        lo[0] = lo[1] = len(r, L->gap_lo);
        plcol0(series_col[m % NCOL]);
        plline(2, tx, hi);
        plline(2, tx, lo);
    }
    pllsty(1);
}

static void shock_panel(const vo_rep *r, const history *h, int axis, const char *title)
{
    static const char *const ax[3] = {"u", "v", "w"};
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    size_t nm = p->nmounts, last = r->ndesigns - 1;
    double ymax = 0, tmax = 0;
    for (size_t k = 0; k < r->ndesigns; k++) {
        tmax = fmax(tmax, h[k].t[NT - 1]);
        for (size_t i = 0; i < NT * nm; i++)
            ymax = fmax(ymax, fabs(h[k].d[i * 3 + (size_t)axis]));
    }
    for (size_t m = 0; m < nm; m++)
        if (p->mounts[m].has_travel)
            ymax = fmax(ymax, fmax(len(r, p->mounts[m].limits.hi[axis]),
                                   -len(r, p->mounts[m].limits.lo[axis])));
    ymax = ymax > 0 ? 1.1 * ymax : 1;
    vo_plot_frame(0, tmax > 0 ? tmax : 1, -ymax, ymax, 0.15, "bcnst", "bcnstv");
    char yl[64];
    snprintf(yl, sizeof yl, "deflection %s (%s)", ax[axis], vo_show_unit(r->p[0], VO_Q_LENGTH));
    pllab(axis == 2 ? "time (s)" : "", yl, axis == 0 ? title : "");
    PLFLT y[NT];
    for (size_t k = 0; k < r->ndesigns; k++)
        for (size_t m = 0; m < nm; m++) {
            for (size_t i = 0; i < NT; i++)
                y[i] = h[k].d[(i * nm + m) * 3 + (size_t)axis];
            plcol0(k == last ? series_col[m % NCOL] : VO_C_GREY);
            plwidth(k == last ? 1.5 : 0.8);
            plline(NT, h[k].t, y);
        }
    /* both sides' limits solid and thick: PLplot draws a dashed line as one path
     * per dash */
    plwidth(2.5);
    for (size_t m = 0; m < nm; m++) {
        double hi = len(r, p->mounts[m].limits.hi[axis]);
        double lo = len(r, p->mounts[m].limits.lo[axis]);
        PLFLT tx[2] = {0, tmax}, ty[2] = {hi, hi}, ny[2] = {lo, lo};
        if (!p->mounts[m].has_travel)
            continue;
        plcol0(series_col[m % NCOL]);
        if (hi > 0)
            plline(2, tx, ty);
        if (lo < 0)
            plline(2, tx, ny);
    }
    snubber_gaps(r, axis, tmax);
    plwidth(1);
    for (size_t m = 0; axis == 0 && m < nm; m++) {
        plcol0(series_col[m % NCOL]);
        plmtex("rv", 1.0, 1.0 - 0.14 * (double)m, 0, p->mounts[m].name);
    }
}

static int has_snubber(const vo_rep *r)
{
    const vibopt_problem *p = vo_shock_law_problem(r->shock[r->ndesigns - 1],
                                                   r->p[r->ndesigns - 1]);
    for (size_t m = 0; m < p->nmounts; m++)
        for (int a = 0; a < 3; a++)
            if (p->mounts[m].law[a].kind == VO_LAW_SNUBBER)
                return 1;
    return 0;
}

vibopt_status vo_plot_shock(const vo_rep *r, size_t idx, const char *file)
{
    history h[2] = {{{0}, NULL}, {{0}, NULL}};
    vibopt_status st = VIBOPT_OK;
    for (size_t k = 0; st == VIBOPT_OK && k < r->ndesigns; k++)
        st = sample_shock(r, k, idx, &h[k]);
    if (st != VIBOPT_OK) {
        free(h[0].d);
        free(h[1].d);
        return vo_set_error(r->err, st, "shock %s: response not available",
                            r->p[0]->shocks[idx].name);
    }
    vo_plot pl;
    st = vo_plot_begin(&pl, r->dir, file, 800, 640, 1, 3, r->err);
    if (st == VIBOPT_OK) {
        char title[192];
        snprintf(title, sizeof title, "Shock %s: mount deflections and travel limits (thick lines)%s",
                 r->p[0]->shocks[idx].name, has_snubber(r) ? ", snubber gaps dashed" : "");
        for (int a = 0; a < 3; a++)
            shock_panel(r, h, a, title);
        st = vo_plot_end(&pl, r->err);
    }
    free(h[0].d);
    free(h[1].d);
    return st;
}

/* ---- frequency response ---- */

static double lg(double v, double floor) { return log10(v > floor ? v : floor); }

static void harm_range(const vo_rep *r, size_t idx, int trans, double lim[4])
{
    double lo = INFINITY, hi = 0;
    lim[0] = INFINITY;
    lim[1] = -INFINITY;
    for (size_t k = 0; k < r->ndesigns; k++) {
        const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
        lim[0] = fmin(lim[0], x->freq_hz[0]);
        lim[1] = fmax(lim[1], x->freq_hz[x->npoints - 1]);
        for (size_t i = 0; i < x->npoints; i++)
            for (size_t j = 0; j < (trans ? 1 : x->n); j++) {
                double v = trans ? x->total_transmissibility[i]
                                 : len(r, x->amplitude[i * x->n + j]);
                if (!trans && j % 6 >= 3)
                    continue;
                if (isfinite(v) && v > 0) {
                    lo = fmin(lo, v);
                    hi = fmax(hi, v);
                }
            }
    }
    if (!(hi > 0)) {
        lo = 1e-3;
        hi = 1;
    }
    lo = fmax(lo, hi * 1e-6);
    lim[2] = log10(lo) - 0.1;
    lim[3] = log10(hi) + 0.2 > lim[2] + 0.5 ? log10(hi) + 0.2 : lim[2] + 0.5;
    if (!(lim[1] > lim[0]))
        lim[1] = lim[0] + 1;
}

static void harm_panel(const vo_rep *r, size_t idx, int trans)
{
    double lim[4];
    char lab[160];
    harm_range(r, idx, trans, lim);
    vo_plot_frame(lim[0], lim[1], lim[2], lim[3], trans ? 0 : 0.2, "bcnst", "bcnstlv");
    char yl[64];
    snprintf(yl, sizeof yl, "COG amplitude (%s)", vo_show_unit(r->p[0], VO_Q_LENGTH));
    pllab("frequency (Hz)", trans ? "total force transmissibility" : yl,
          trans ? "Transmissibility to ground" : "Frequency response");
    double floor = pow(10, lim[2]);
    for (size_t k = 0; k < r->ndesigns; k++) {
        const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
        PLFLT *y = malloc(x->npoints * sizeof *y);
        if (!y)
            return;
        pllsty(k + 1 == r->ndesigns ? 1 : 2);
        for (size_t j = 0; j < (trans ? 1 : x->n); j++) {
            if (!trans && j % 6 >= 3)
                continue;
            for (size_t i = 0; i < x->npoints; i++)
                y[i] = lg(trans ? x->total_transmissibility[i]
                                : len(r, x->amplitude[i * x->n + j]), floor);
            plcol0(series_col[(trans ? 1u : 3 * (j / 6) + j % 6) % NCOL]);
            plline((PLINT)x->npoints, x->freq_hz, y);
            if (!trans && k + 1 == r->ndesigns) {
                vo_dof_label(r->p[k], j, lab, sizeof lab);
                plmtex("rv", 1.0, 1.0 - 0.08 * (double)(j % 6 + 3 * (j / 6)), 0, lab);
            }
        }
        free(y);
    }
    pllsty(1);
}

int vo_harmonic_applies_force(const vo_rep *r, size_t idx)
{
    const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[0], idx);
    return x && isfinite(x->peak_transmissibility);
}

/* The response panel, and the transmissibility panel when there is an applied force (a
 * pure moment has none: no empty panel). */
vibopt_status vo_plot_harmonic(const vo_rep *r, size_t idx, const char *file)
{
    vo_plot pl;
    int force = vo_harmonic_applies_force(r, idx);
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, force ? 1000 : 560, 420, force ? 2 : 1,
                                     1, r->err);
    if (st != VIBOPT_OK)
        return st;
    harm_panel(r, idx, 0);
    if (force)
        harm_panel(r, idx, 1);
    return vo_plot_end(&pl, r->err);
}

/* ---- convergence ---- */

size_t vo_convergence_series(const vibopt_optimize_result *o, double *x, double *y, int *feasible)
{
    size_t k = 0;
    double best_f = INFINITY, best_i = INFINITY;
    int any_feasible = 0;
    for (size_t i = 0; i < o->nhistory; i++) {
        const vibopt_opt_point *h = &o->history[i];
        if (h->feasible) {
            any_feasible = 1;
            best_f = fmin(best_f, h->objective);
        } else if (!any_feasible) {
            best_i = fmin(best_i, h->objective);
        } else {
            continue; /* a feasible design is already the best */
        }
        x[k] = (double)h->evaluation;
        y[k] = h->feasible ? best_f : best_i;
        feasible[k++] = h->feasible;
    }
    return k;
}

/* One run of the series (same feasibility), as a line with its points. */
static void convergence_run(const PLFLT *x, const PLFLT *y, size_t n, int feasible)
{
    plcol0(feasible ? VO_C_GREEN : VO_C_AFTER);
    plwidth(1.5);
    if (n > 1)
        plline((PLINT)n, x, y);
    plwidth(1);
    plpoin((PLINT)n, x, y, 17);
}

vibopt_status vo_plot_convergence(const vo_rep *r, size_t idx, const char *file)
{
    const vibopt_optimize_result *o = r->opt;
    (void)idx;
    size_t n = o->nhistory + 1; /* and the final design */
    PLFLT *x = calloc(2 * n, sizeof *x);
    int *feas = calloc(n, sizeof *feas);
    if (!x || !feas) {
        free(x);
        free(feas);
        return vo_set_error(r->err, VIBOPT_ENOMEM, "out of memory");
    }
    PLFLT *y = x + n;
    n = vo_convergence_series(o, x, y, feas);
    /* the catalogue's final design may score above the continuous best: its own marker */
    int fin = o->has_catalogue && o->evaluations > 0;
    double fx = (double)o->evaluations, fy = o->final.objective;
    /* log scale only when the objective falls by more than a decade (labels are decades) */
    double lo = INFINITY, hi = 0;
    int logy = 1;
    for (size_t i = 0; i < n + (size_t)fin; i++) {
        double v = i < n ? y[i] : fy;
        logy &= v > 0 && isfinite(v);
        lo = fmin(lo, v);
        hi = fmax(hi, v);
    }
    logy = logy && hi > 20 * lo;
    for (size_t i = 0; logy && i < n; i++)
        y[i] = log10(y[i]);
    if (logy)
        fy = log10(fy);
    if (fin) { /* in the window's ranges, after the series */
        x[n] = fx;
        y[n] = fy;
    }
    double lim[4];
    vo_plot_range(x, n + (size_t)fin, 0.02, &lim[0], &lim[1]);
    vo_plot_range(y, n + (size_t)fin, 0.05, &lim[2], &lim[3]);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 800, 400, 1, 1, r->err);
    if (st == VIBOPT_OK) {
        plenv(lim[0], lim[1], lim[2], lim[3], 0, logy ? 20 : 0);
        pllab("design evaluations", "best objective (dimensionless)", "Optimiser convergence");
        size_t a = 0;
        while (a < n) { /* the infeasible run first (before any feasible design), then the rest */
            size_t b = a;
            while (b < n && feas[b] == feas[a])
                b++;
            convergence_run(x + a, y + a, b - a, feas[a]);
            a = b;
        }
        if (fin) {
            plcol0(VO_C_FG);
            plssym(0, 1.6);
            plpoin(1, &x[n], &y[n], 4);
            plssym(0, 1.0);
        }
        st = vo_plot_end(&pl, r->err);
    }
    free(x);
    free(feas);
    return st;
}
