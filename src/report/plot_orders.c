/* report/plot_orders.c: the order plots: mount force against engine speed (one order sweep)
 * and the Campbell diagram (natural frequencies against engine speed with the order lines). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <plplot.h>
#include "vibopt/harmonic.h"
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

static const int order_col[] = {VO_C_BEFORE, VO_C_AFTER, VO_C_GREEN, VO_C_PURPLE,
                                VO_C_IDLE_DARK, VO_C_CRUISE_DARK, VO_C_FG};
#define NOCOL (sizeof order_col / sizeof order_col[0])

/* 20 log10 of the magnitude of mount m's force vector at point i of x (dB re 1 N),
 * floored at lo. */
static double mount_db(const vibopt_harmonic_result *x, size_t i, size_t m, double lo)
{
    const double *f = x->force + (i * x->nmounts + m) * 3;
    double F = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    return F > 0 ? fmax(20 * log10(F), lo) : lo;
}

/* The dB window of every design's mount forces: 60 dB below the top at most. */
static void db_range(const vo_rep *r, size_t idx, double *lo, double *hi)
{
    double top = -INFINITY, bot = INFINITY;
    for (size_t k = 0; k < r->ndesigns; k++) {
        const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
        for (size_t i = 0; i < x->npoints; i++)
            for (size_t m = 0; m < x->nmounts; m++) {
                double v = mount_db(x, i, m, -400);
                if (v > -400) {
                    top = fmax(top, v);
                    bot = fmin(bot, v);
                }
            }
    }
    if (!(top > -INFINITY)) {
        top = 0;
        bot = -20;
    }
    *hi = 5 * ceil(top / 5 + 0.2);
    *lo = fmax(5 * floor(bot / 5 - 0.2), *hi - 60);
    if (!(*hi > *lo))
        *lo = *hi - 10;
}

vibopt_status vo_plot_order_forces(const vo_rep *r, size_t idx, const char *file)
{
    const vo_harmonic *h = &r->p[0]->harmonics[idx];
    double lo, hi;
    db_range(r, idx, &lo, &hi);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 760, 420, 1, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    vo_plot_frame(60 * h->speed[0], 60 * h->speed[1], lo, hi, 0.2, "bcnst", "bcnstv");
    char title[160];
    snprintf(title, sizeof title, "Order %g (%s): mount forces", h->order, h->name);
    pllab("engine speed (rpm)", "mount force (dB re 1 N)", title);
    for (size_t k = 0; k < r->ndesigns; k++) {
        const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
        PLFLT *xs = malloc(2 * (x->npoints ? x->npoints : 1) * sizeof *xs);
        if (!xs) {
            vo_plot_end(&pl, r->err);
            return vo_set_error(r->err, VIBOPT_ENOMEM, "out of memory");
        }
        PLFLT *ys = xs + x->npoints;
        for (size_t i = 0; i < x->npoints; i++)
            xs[i] = 60 * x->speed[i];
        pllsty(k + 1 == r->ndesigns ? 1 : 2);
        for (size_t m = 0; m < x->nmounts; m++) {
            for (size_t i = 0; i < x->npoints; i++)
                ys[i] = mount_db(x, i, m, lo);
            plcol0(order_col[m % NOCOL]);
            plwidth(k + 1 == r->ndesigns ? 1.5 : 0.8);
            plline((PLINT)x->npoints, xs, ys);
            if (k + 1 == r->ndesigns)
                plmtex("rv", 1.0, 1.0 - 0.08 * (double)m, 0, r->p[k]->mounts[m].name);
        }
        free(xs);
    }
    pllsty(1);
    plwidth(1);
    return vo_plot_end(&pl, r->err);
}

/* ---- Campbell diagram ---- */

#define MAX_ORDERS 32

/* The distinct orders of the order sweeps and of the engine block, ascending; count. */
static size_t campbell_orders(const vibopt_problem *p, double *o)
{
    size_t n = 0;
    for (size_t i = 0; i < p->nharmonics + (p->engine.present ? p->engine.norders : 0); i++) {
        double v;
        if (i < p->nharmonics) {
            if (!p->harmonics[i].is_order)
                continue;
            v = p->harmonics[i].order;
        } else {
            v = p->engine.orders[i - p->nharmonics];
        }
        size_t j = 0;
        while (j < n && fabs(o[j] - v) > 1e-12 * v)
            j++;
        if (j == n && n < MAX_ORDERS)
            o[n++] = v;
    }
    for (size_t i = 1; i < n; i++)   /* a handful: insertion sort */
        for (size_t j = i; j > 0 && o[j] < o[j - 1]; j--) {
            double t = o[j];
            o[j] = o[j - 1];
            o[j - 1] = t;
        }
    return n;
}

/* The speed window (rpm): 0 to past every order sweep and engine speed band. */
static double campbell_speed_max(const vibopt_problem *p)
{
    double top = 0;
    for (size_t i = 0; i < p->nharmonics; i++)
        if (p->harmonics[i].is_order)
            top = fmax(top, 60 * p->harmonics[i].speed[1]);
    if (p->engine.has_idle)
        top = fmax(top, 60 * p->engine.idle[1]);
    if (p->engine.has_cruise)
        top = fmax(top, 60 * p->engine.cruise[1]);
    return top > 0 ? 1.05 * top : 1000;
}

static void speed_band(const double band[2], double ytop, int color, const char *name)
{
    PLFLT x[4] = {60 * band[0], 60 * band[1], 60 * band[1], 60 * band[0]};
    PLFLT y[4] = {0, 0, ytop, ytop};
    plcol0(color);
    plfill(4, x, y);
    plcol0(VO_C_FG);
    plschr(0, 0.6);
    plptex(30 * (band[0] + band[1]), 0.02 * ytop, 0, 0, 0.5, name);   /* below the order labels */
    plschr(0, 0.8);
}

void vo_campbell_window(const vibopt_problem *p, const double *modes_hz, size_t nmodes,
                        const double *o, size_t no, double *xmax, double *ymax)
{
    double fmax_n = 0;
    for (size_t i = 0; i < nmodes; i++)
        fmax_n = fmax(fmax_n, modes_hz[i]);
    *xmax = campbell_speed_max(p);
    *ymax = fmax_n > 0 ? 1.6 * fmax_n : 50;
    /* every order line over the whole speed window, with room above its end for its label */
    for (size_t j = 0; j < no; j++)
        *ymax = fmax(*ymax, 1.08 * o[j] * *xmax / 60);
}

void vo_campbell_labels(vo_labels *L, const double *modes_hz, size_t nmodes, const double *o,
                        size_t no, double xmax, double ymax, vo_lbox *boxes)
{
    /* the modes' labels in a column at the right, each on its line where it can be, pushed
     * up off the one below (modes a few Hz apart), the column then pushed down to fit */
    double h = L->ch, top = -INFINITY, shift = 0;
    size_t first = no;
    for (size_t i = 0; i < nmodes; i++) {
        boxes[first + i] = (vo_lbox){0, 0, 0, 0};
        if (!(modes_hz[i] > 0 && modes_hz[i] < ymax))
            continue;
        char lab[32];
        double w = L->cw * (double)snprintf(lab, sizeof lab, "%.1f Hz", modes_hz[i]);
        double y0 = fmax(modes_hz[i] + 0.1 * h, top); /* modes_hz ascends: a column */
        boxes[first + i] = (vo_lbox){xmax - w - 0.5 * L->cw, xmax - 0.5 * L->cw, y0, y0 + h};
        top = y0 + h;
    }
    if (top > ymax)
        shift = top - ymax;
    for (size_t i = 0; i < nmodes; i++) {
        vo_lbox *b = &boxes[first + i];
        if (b->x1 <= b->x0)
            continue;
        b->y0 -= shift;
        b->y1 -= shift;
        vo_labels_marker(L, 0.5 * (b->x0 + b->x1), 0.5 * (b->y0 + b->y1),
                         0.5 * (b->x1 - b->x0) / L->cw, 0.5 * h / L->ch);
    }
    /* the lines' crossings: the order labels keep off them too */
    for (size_t i = 0; i < nmodes; i++)
        for (size_t j = 0; j < no; j++)
            if (60 * modes_hz[i] / o[j] <= xmax)
                vo_labels_marker(L, 60 * modes_hz[i] / o[j], modes_hz[i], 0.8, 0.5);
    for (size_t j = 0; j < no; j++) { /* "x2" by the line's end */
        char lab[32];
        size_t n = (size_t)snprintf(lab, sizeof lab, "x%g", o[j]);
        double xe = fmin(xmax, 60 * ymax / o[j]);
        boxes[j] = vo_labels_place(L, xe, o[j] * xe / 60, n, "hgblar");
    }
}

/* The natural frequencies of design k as horizontal lines (the last design bold, in
 * colour; the design as given thin grey), with the crossings of the order lines. */
static void campbell_modes(const vo_rep *r, size_t k, const double *o, size_t no, double xmax,
                           double ymax)
{
    const vibopt_modes *md = vibopt_analysis_modes(r->a[k]);
    int last = k + 1 == r->ndesigns;
    for (size_t i = 0; md && i < md->n; i++) {
        double f = md->freq_hz[i];
        if (!(f > 0 && f < ymax))
            continue;
        PLFLT x[2] = {0, xmax}, y[2] = {f, f};
        plcol0(last ? VO_C_BEFORE : VO_C_GREY);
        plwidth(last ? 1.5 : 0.8);
        pllsty(last ? 1 : 2);
        plline(2, x, y);
        pllsty(1);
        plwidth(1);
        if (!last)
            continue;
        for (size_t j = 0; j < no; j++) {   /* the speed at which order j excites mode i */
            double n = 60 * f / o[j];
            if (n <= xmax) {
                plcol0(VO_C_AFTER);
                vo_plot_diamond(n, f, 0.008 * xmax, 0.015 * ymax, 1);
            }
        }
    }
}

/* The order and mode labels, none over another nor over a crossing (vo_campbell_labels). */
static void campbell_texts(const vibopt_modes *md, const double *o, size_t no, double xmax,
                           double ymax)
{
    size_t nm = md ? md->n : 0;
    vo_lbox *b = malloc((no + nm + 1) * sizeof *b);
    if (!b)
        return;
    vo_labels L;
    vo_labels_init(&L, 0.6, 1, 1);
    vo_campbell_labels(&L, nm ? md->freq_hz : NULL, nm, o, no, xmax, ymax, b);
    for (size_t j = 0; j < no + nm; j++) {
        char lab[32];
        if (j < no) {
            snprintf(lab, sizeof lab, "x%g", o[j]);
            plcol0(order_col[(j + 2) % NOCOL]);
        } else if (md->freq_hz[j - no] > 0 && md->freq_hz[j - no] < ymax) {
            snprintf(lab, sizeof lab, "%.1f Hz", md->freq_hz[j - no]);
            plcol0(VO_C_BEFORE);
        } else {
            continue;
        }
        plptex(b[j].x0, 0.5 * (b[j].y0 + b[j].y1), 1, 0, 0, lab);
    }
    plschr(0, 0.8);
    free(b);
}

vibopt_status vo_plot_campbell(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    double o[MAX_ORDERS], xmax, ymax;
    size_t no = campbell_orders(p, o);
    const vibopt_modes *last = vibopt_analysis_modes(r->a[r->ndesigns - 1]);
    double fall[2 * 6 * 64];
    size_t nf = 0;
    for (size_t k = 0; k < r->ndesigns; k++) {
        const vibopt_modes *md = vibopt_analysis_modes(r->a[k]);
        for (size_t i = 0; md && i < md->n && nf < sizeof fall / sizeof *fall; i++)
            fall[nf++] = md->freq_hz[i];
    }
    vo_campbell_window(p, fall, nf, o, no, &xmax, &ymax);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 760, 480, 1, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    pladv(0);
    plvpor(0.1, 0.95, 0.12, 0.9);
    plwind(0, xmax, 0, ymax);
    if (p->engine.present && p->engine.has_idle)
        speed_band(p->engine.idle, ymax, VO_C_IDLE, "idle");
    if (p->engine.present && p->engine.has_cruise)
        speed_band(p->engine.cruise, ymax, VO_C_CRUISE, "cruise");
    plcol0(VO_C_FG);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    pllab("engine speed (rpm)", "frequency (Hz)", "Campbell diagram");
    for (size_t j = 0; j < no; j++) {   /* f = order rpm / 60, inside the window */
        double xe = fmin(xmax, 60 * ymax / o[j]);
        PLFLT x[2] = {0, xe}, y[2] = {0, o[j] * xe / 60};
        plcol0(order_col[(j + 2) % NOCOL]);
        plwidth(1.2);
        plline(2, x, y);
        plwidth(1);
    }
    for (size_t k = 0; k < r->ndesigns; k++)
        campbell_modes(r, k, o, no, xmax, ymax);
    campbell_texts(last, o, no, xmax, ymax);
    return vo_plot_end(&pl, r->err);
}
