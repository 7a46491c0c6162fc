/* model/parse_orders.c: a harmonic's sweep (range:, or order: with speed:) and its crank
 * torque (README 'Harmonics'), for model/parse.c's harmonic reader. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "model/parse_impl.h"

static vibopt_status key_error(vo_pctx *c, struct fy_node *item, const char *key,
                               const char *msg)
{
    struct fy_node *k;
    vo_pget(item, key, &k);
    vo_ppush_key(c, key, k);
    return vo_perr(c, k, "%s", msg);
}

/* speed: [lo, hi] with 0 <= lo < hi, stored in rev/s (the frequency quantity: rpm / 60). */
static vibopt_status parse_speed(vo_pctx *c, struct fy_node *item, vo_harmonic *h)
{
    VO_TRY(vo_pvec(c, item, "speed", VO_Q_FREQUENCY, VO_REQ | VO_NONNEG, 2, h->speed, NULL));
    if (!(h->speed[0] < h->speed[1])) {
        char msg[160];
        snprintf(msg, sizeof msg, "expected [lo, hi] with lo < hi, got [%g, %g] rpm",
                 60 * h->speed[0], 60 * h->speed[1]);
        return key_error(c, item, "speed", msg);
    }
    return VIBOPT_OK;
}

/* range: [f0, f1] or order: + speed:, not both; an order sweep's range is order * speed,
 * so every later use of the range (plausibility, summary, report) sees the frequencies. */
static vibopt_status parse_sweep(vo_pctx *c, struct fy_node *item, vo_harmonic *h)
{
    struct fy_node *kr, *ko, *ks;
    vo_pget(item, "range", &kr);
    vo_pget(item, "order", &ko);
    vo_pget(item, "speed", &ks);
    if (kr && (ko || ks))
        return key_error(c, item, ks ? "speed" : "order",
                         "give either range (a frequency sweep) or order with speed (an "
                         "engine-order sweep), not both");
    if (ks && !ko)
        return key_error(c, item, "speed", "needs order (the frequency is order * speed / 60)");
    if (ko && !ks)
        return key_error(c, item, "order", "needs speed: [lo rpm, hi rpm] (instead of range)");
    if (!ko) {
        VO_TRY(vo_pvec(c, item, "range", VO_Q_FREQUENCY, VO_REQ | VO_NONNEG, 2, h->range, NULL));
        if (!(h->range[0] < h->range[1])) {
            char msg[160];
            snprintf(msg, sizeof msg, "expected [f0, f1] with f0 < f1, got [%g, %g] Hz",
                     h->range[0], h->range[1]);
            return key_error(c, item, "range", msg);
        }
        return VIBOPT_OK;
    }
    h->is_order = 1;
    VO_TRY(vo_pnum(c, item, "order", VO_Q_NONE, VO_POS, &h->order, NULL));
    if (!c->has_engine)
        return key_error(c, item, "order", "an engine-order sweep " VO_NEEDS_ENGINE);
    VO_TRY(parse_speed(c, item, h));
    h->range[0] = h->order * h->speed[0];
    h->range[1] = h->order * h->speed[1];
    return VIBOPT_OK;
}

static vibopt_status alloc_crank(vo_pctx *c, vo_harmonic *h, size_t n)
{
    h->crank_speed = calloc(n, sizeof(double));
    h->crank_torque = calloc(n, sizeof(double));
    if (!h->crank_speed || !h->crank_torque)
        return vo_pnomem(c);
    h->ncrank = n;
    return VIBOPT_OK;
}

/* One table row [speed, torque] (the path names the row). */
static vibopt_status parse_crank_row(vo_pctx *c, struct fy_node *row, double *n, double *t)
{
    char d[96];
    row = vo_pderef(row);
    if (!row || !fy_node_is_sequence(row) || fy_node_sequence_item_count(row) != 2)
        return vo_perr(c, row, "expected a row [speed, torque] such as [600 rpm, 140 N*m], got %s",
                       vo_pdescribe(row, d, sizeof d));
    VO_TRY(vo_pnum_node(c, fy_node_sequence_get_by_index(row, 0), VO_Q_FREQUENCY, VO_NONNEG, n));
    return vo_pnum_node(c, fy_node_sequence_get_by_index(row, 1), VO_Q_MOMENT, 0, t);
}

/* crank_torque: [[speed, torque], ...], speeds strictly increasing, not all torques 0. */
static vibopt_status parse_crank_table(vo_pctx *c, struct fy_node *v, vo_harmonic *h)
{
    size_t count;
    void *it = NULL;
    struct fy_node *row;
    VO_TRY(vo_pseq_node(c, v, &count));
    if (count < 1)
        return vo_perr(c, v, "expected at least one row [speed, torque]");
    VO_TRY(alloc_crank(c, h, count));
    int nonzero = 0;
    v = vo_pderef(v);
    for (size_t i = 0; (row = fy_node_sequence_iterate(v, &it)) != NULL && i < count; i++) {
        vo_pmark m = vo_ppush_index(c, i, row);
        VO_TRY(parse_crank_row(c, row, &h->crank_speed[i], &h->crank_torque[i]));
        if (i > 0 && !(h->crank_speed[i] > h->crank_speed[i - 1]))
            return vo_perr(c, row, "speeds must increase from row to row: %g rpm after %g rpm",
                           60 * h->crank_speed[i], 60 * h->crank_speed[i - 1]);
        nonzero |= h->crank_torque[i] != 0;
        vo_ppop(c, m);
    }
    return nonzero ? VIBOPT_OK : vo_perr(c, v, "every torque of the table is zero");
}

/* crank_torque: a constant moment or a table over engine speed (order sweeps only). */
static vibopt_status parse_crank(vo_pctx *c, struct fy_node *item, vo_harmonic *h)
{
    struct fy_node *k, *v = vo_pget(item, "crank_torque", &k);
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "crank_torque", k);
    if (v && fy_node_is_sequence(vo_pderef(v))) {
        if (!h->is_order)
            return vo_perr(c, v, "a table over engine speed needs an order sweep (order: and "
                                 "speed: instead of range:); give a constant torque here");
        VO_TRY(parse_crank_table(c, v, h));
    } else {
        VO_TRY(alloc_crank(c, h, 1));
        VO_TRY(vo_pnum_node(c, v, VO_Q_MOMENT, 0, &h->crank_torque[0]));
        if (h->crank_torque[0] == 0)
            return vo_perr(c, v, "must not be zero");
    }
    if (!c->has_engine)
        return vo_perr(c, k, VO_NEEDS_ENGINE);
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* The sweep's grid is formed in doubles (solve/harmonic.c): its frequencies within
 * VO_HARMONIC_FREQ_MAX, every point x0 + (x1 - x0) i / (points - 1) finite, and neighbours
 * at least 2 VO_HARMONIC_GRID_RTOL x1 apart (closer ones would merge into one point). */
static vibopt_status check_grid(vo_pctx *c, struct fy_node *item, const vo_harmonic *h)
{
    const char *key = h->is_order ? "speed" : "range";
    const double *x = h->is_order ? h->speed : h->range;
    double gaps = (double)(h->points > 1 ? h->points - 1 : 1), step = (x[1] - x[0]) / gaps;
    char msg[240];
    if (!(h->range[1] <= VO_HARMONIC_FREQ_MAX)) {
        if (h->is_order)
            snprintf(msg, sizeof msg, "up to %g %s at order %g is %g Hz: a sweep reaches at "
                     "most %g Hz (a rigid-body mount model means nothing beyond)",
                     isfinite(60 * x[1]) ? 60 * x[1] : x[1], isfinite(60 * x[1]) ? "rpm" : "Hz",
                     h->order, h->range[1], VO_HARMONIC_FREQ_MAX);
        else
            snprintf(msg, sizeof msg, "up to %g Hz: a sweep reaches at most %g Hz (a "
                     "rigid-body mount model means nothing beyond)", x[1], VO_HARMONIC_FREQ_MAX);
        return key_error(c, item, key, msg);
    }
    if (!isfinite((x[1] - x[0]) * gaps)) {
        snprintf(msg, sizeof msg, "its %zu points cannot be formed in double precision",
                 h->points);
        return key_error(c, item, key, msg);
    }
    if (!(step >= 2 * VO_HARMONIC_GRID_RTOL * x[1])) {
        snprintf(msg, sizeof msg, "%zu points %.3g %s apart, closer than %g of the top %s: "
                 "give fewer points or a wider range", h->points, h->is_order ? 60 * step : step,
                 h->is_order ? "rpm" : "Hz", 2 * VO_HARMONIC_GRID_RTOL,
                 h->is_order ? "speed" : "frequency");
        return key_error(c, item, key, msg);
    }
    return VIBOPT_OK;
}

vibopt_status vo_parse_harmonic_sweep(vo_pctx *c, struct fy_node *item, vo_harmonic *h)
{
    VO_TRY(parse_sweep(c, item, h));
    VO_TRY(check_grid(c, item, h));
    return parse_crank(c, item, h);
}

double vo_harmonic_crank_torque(const vo_harmonic *h, double n)
{
    size_t k = h->ncrank;
    if (k == 0)
        return 0;
    if (k == 1 || n <= h->crank_speed[0])
        return h->crank_torque[0];
    if (n >= h->crank_speed[k - 1])
        return h->crank_torque[k - 1];
    size_t i = 1;
    while (h->crank_speed[i] < n)
        i++;
    double x = (n - h->crank_speed[i - 1]) / (h->crank_speed[i] - h->crank_speed[i - 1]);
    return h->crank_torque[i - 1] + (h->crank_torque[i] - h->crank_torque[i - 1]) * x;
}
