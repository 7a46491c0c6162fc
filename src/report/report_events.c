/* report/report_events.c: the report's drive-event section (contract 11.2): per event the
 * travel each mount axis uses, the peak forces, and a plot of the mount deflections (with
 * their travel limits) and forces over time. */
#include <math.h>
#include <stdlib.h>
#include <plplot.h>
#include "solve/analysis_impl.h"
#include "solve/event.h"
#include "report/report_impl.h"

static const int series_col[] = {VO_C_BEFORE, VO_C_AFTER, VO_C_GREEN, VO_C_PURPLE,
                                 VO_C_FG, VO_C_IDLE_DARK, VO_C_CRUISE_DARK};
#define NCOL (sizeof series_col / sizeof series_col[0])

static const vo_event_result *result_of(const vo_rep *r, size_t k, size_t idx)
{
    const vo_event_result *e = r->a[k] ? vo_events_get(r->a[k]->events, idx) : NULL;
    return e && e->valid ? e : NULL;
}

/* The total deflection per axis that uses most travel (the larger in size without a
 * limit), its share and its side: one instant and side per cell. */
static void extreme(const vo_event_mount *em, double d[3], double used[3], int has[3],
                    double t[3], int *fail)
{
    *fail = 0;
    for (int a = 0; a < 3; a++) {
        int neg = em->has_travel[a] ? em->peak_travel_used[a] < 0 ||
                                          (em->peak_travel_used[a] == 0 &&
                                           -em->total_min[a] > em->total_max[a])
                                    : -em->total_min[a] > em->total_max[a];
        d[a] = neg ? em->total_min[a] : em->total_max[a];
        t[a] = neg ? em->time_of_min[a] : em->time_of_max[a];
        used[a] = em->peak_travel_used[a];
        has[a] = em->has_travel[a];
        *fail |= has[a] && fabs(used[a]) > 1;
    }
}

static void travel_table(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "extreme u (@L)", "v", "w",
                                    "at u (s)", "v", "w", "travel used there u (%)", "v", "w",
                                    "within travel", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t m = 0; m < p->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vo_event_result *e = result_of(r, k, idx);
            if (!e)
                continue;
            const vo_mount *mt = &r->p[k]->mounts[m];
            double dd[3], used[3], t[3];
            int has[3], fail;
            extreme(&e->mounts[m], dd, used, has, t, &fail);
            vo_doc_cell(d, "%s", mt->name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_LENGTH, dd, VO_RES_FINE);
            for (int a = 0; a < 3; a++)
                vo_doc_cell(d, "%.4f", t[a]);
            vo_rep_travel_cells(d, mt, mt->has_travel, &mt->limits, used, has, fail);
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

static void force_table(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "peak force u (@F)", "v", "w",
                                    "at u (s)", "v", "w", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t m = 0; m < p->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vo_event_result *e = result_of(r, k, idx);
            if (!e)
                continue;
            vo_doc_cell(d, "%s", r->p[k]->mounts[m].name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_FORCE, e->mounts[m].peak_force, 1.0);
            for (int a = 0; a < 3; a++)
                vo_doc_cell(d, "%.4f", e->mounts[m].time_of_force[a]);
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

/* ---- the plot ------------------------------------------------------------------------ */

/* One design's history: rows of vo_events_row. */
typedef struct ev_hist {
    size_t nr, width;
    double *rows;
} ev_hist;

static vibopt_status sample(const vo_rep *r, size_t k, size_t idx, ev_hist *h)
{
    const vibopt_problem *p = r->p[k];
    const vo_events *ev = r->a[k]->events;
    h->nr = vo_events_nrows(ev, idx);
    h->width = 1 + 6 * p->nbodies + 6 * p->nmounts;
    if (h->nr < 2)
        return VIBOPT_EARG;
    h->rows = malloc(h->nr * h->width * sizeof *h->rows);
    if (!h->rows)
        return VIBOPT_ENOMEM;
    for (size_t i = 0; i < h->nr; i++)
        vo_events_row(ev, idx, i, h->rows + i * h->width);
    return VIBOPT_OK;
}

/* Column of mount m axis a: 0 deflection, 1 force. */
static size_t col(const vibopt_problem *p, size_t m, int a, int force)
{
    return 1 + 6 * p->nbodies + (force ? 3 * p->nmounts : 0) + 3 * m + (size_t)a;
}

static void panel(const vo_rep *r, const ev_hist *h, int axis, int force, const char *title)
{
    static const char *const ax[3] = {"u", "v", "w"};
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    size_t nm = p->nmounts, last = r->ndesigns - 1;
    vo_quantity q = force ? VO_Q_FORCE : VO_Q_LENGTH;
    double ymax = 0, tmax = 0;
    for (size_t k = 0; k < r->ndesigns; k++) {
        tmax = fmax(tmax, h[k].rows[(h[k].nr - 1) * h[k].width]);
        for (size_t i = 0; i < h[k].nr; i++)
            for (size_t m = 0; m < nm; m++)
                ymax = fmax(ymax, fabs(vo_show_value(p, q, h[k].rows[i * h[k].width +
                                                                     col(p, m, axis, force)])));
    }
    for (size_t m = 0; !force && m < nm; m++)
        if (p->mounts[m].has_travel)
            ymax = fmax(ymax, fmax(vo_show_value(p, q, p->mounts[m].limits.hi[axis]),
                                   -vo_show_value(p, q, p->mounts[m].limits.lo[axis])));
    ymax = ymax > 0 ? 1.1 * ymax : 1;
    vo_plot_frame(0, tmax > 0 ? tmax : 1, -ymax, ymax, force ? 0.3 : 0.02, "bcnst", "bcnstv");
    char yl[64];
    snprintf(yl, sizeof yl, "%s %s (%s)", force ? "force" : "deflection", ax[axis],
             vo_show_unit(p, q));
    pllab(axis == 2 ? "time (s)" : "", yl, axis == 0 ? title : "");
    for (size_t k = 0; k < r->ndesigns; k++) {
        PLFLT *t = malloc(h[k].nr * sizeof *t), *y = malloc(h[k].nr * sizeof *y);
        for (size_t m = 0; t && y && m < nm; m++) {
            for (size_t i = 0; i < h[k].nr; i++) {
                t[i] = h[k].rows[i * h[k].width];
                y[i] = vo_show_value(p, q, h[k].rows[i * h[k].width + col(p, m, axis, force)]);
            }
            plcol0(k == last ? series_col[m % NCOL] : VO_C_GREY);
            plwidth(k == last ? 1.5 : 0.8);
            plline((PLINT)h[k].nr, t, y);
        }
        free(t);
        free(y);
    }
    /* the travel limits of both sides, thick and solid, in the mount's colour */
    plwidth(2.5);
    for (size_t m = 0; !force && m < nm; m++) {
        double hi = vo_show_value(p, q, p->mounts[m].limits.hi[axis]);
        double lo = vo_show_value(p, q, p->mounts[m].limits.lo[axis]);
        PLFLT tx[2] = {0, tmax}, ty[2] = {hi, hi}, ny[2] = {lo, lo};
        if (!p->mounts[m].has_travel)
            continue;
        plcol0(series_col[m % NCOL]);
        if (hi > 0)
            plline(2, tx, ty);
        if (lo < 0)
            plline(2, tx, ny);
    }
    plwidth(1);
    for (size_t m = 0; force && axis == 0 && m < nm; m++) {
        plcol0(series_col[m % NCOL]);
        plmtex("rv", 1.0, 1.0 - 0.14 * (double)m, 0, p->mounts[m].name);
    }
}

static vibopt_status plot_event(const vo_rep *r, size_t idx, const char *file)
{
    ev_hist h[2] = {{0, 0, NULL}, {0, 0, NULL}};
    vibopt_status st = VIBOPT_OK;
    for (size_t k = 0; st == VIBOPT_OK && k < r->ndesigns; k++)
        st = sample(r, k, idx, &h[k]);
    vo_plot pl;
    if (st == VIBOPT_OK)
        st = vo_plot_begin(&pl, r->dir, file, 1000, 680, 2, 3, r->err);
    else
        vo_set_error(r->err, st, "event %s: time history not available",
                     r->p[0]->events[idx].name);
    if (st == VIBOPT_OK) {
        char title[192];
        snprintf(title, sizeof title, "Event %s: total deflections, travel limits (thick)",
                 r->p[0]->events[idx].name);
        for (int a = 0; a < 3; a++) {
            panel(r, h, a, 0, title);
            panel(r, h, a, 1, "force on the body (elastic + damping)");
        }
        st = vo_plot_end(&pl, r->err);
    }
    free(h[0].rows);
    free(h[1].rows);
    return st;
}

void vo_rep_events(vo_rep *r, vo_doc *d)
{
    const vibopt_problem *p = r->p[0];
    char title[160], file[160], id[32];
    if (!p->nevents)
        return;
    vo_doc_heading(d, 1, "events", "Drive events: mount travel and forces over time");
    for (size_t i = 0; i < p->nevents; i++) {
        const vo_event *e = &p->events[i];
        snprintf(title, sizeof title, "Event %s", e->name);
        snprintf(id, sizeof id, "event-%zu", i + 1);
        vo_doc_heading(d, 2, id, title);
        if (!result_of(r, r->ndesigns - 1, i)) {
            vo_doc_para(d, "The event could not be computed.");
            continue;
        }
        vo_doc_para(d, "A %s about the crank axis on %s, from %s%s, integrated over %.4g s "
                    "on the mounts' full laws. Per mount axis the total deflection that uses "
                    "most travel, when, and the travel used there (signed by the deflection); "
                    "then the largest force of each axis (elastic + damping), at its own time.",
                    e->kind == VO_EVENT_ORDER ? "order torque T(rpm) sin(order theta)"
                                              : "crank torque history",
                    p->bodies[e->body].name,
                    e->start != VO_NONE ? "the equilibrium of load case " : "rest, unloaded",
                    e->start != VO_NONE ? p->loads[e->start].name : "", e->duration);
        travel_table(r, i, d);
        force_table(r, i, d);
        snprintf(file, sizeof file, "plot-event-%zu.svg", i + 1);
        vo_rep_plot(r, d, plot_event, i, file,
                    "Left: total mount deflections along u, v, w with the travel limits "
                    "(thick horizontal lines); right: the forces the mounts put on the body; "
                    "thin grey: the design as given.");
    }
}
