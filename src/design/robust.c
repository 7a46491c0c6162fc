/* design/robust.c: the tolerance Monte Carlo of a design (README 'Robust design'): every
 * sample point is a perturbed copy of the design, analysed as the objective analyses it;
 * statistics and yields come from the rows in sample order, whatever the worker count. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include "design/robust.h"
#include "design/objective_impl.h"
#include "model/tolerance.h"
#include "solve/operating.h"

/* Where each quantity sits in a sample's row. */
typedef struct mc_layout {
    size_t nmodes, nloads, nshocks, nchecks, width;
    size_t freq, dec, sdef, strav, shock, cval, csat, obj;
} mc_layout;

/* What every sample point shares (read-only during the map). */
typedef struct mc_ctx {
    const vibopt_problem *q;    /* the design */
    vo_sample sample;
    mc_layout L;
    const vibopt_objective *ref;/* plain objective of the problem as loaded (isolation
                                 * reference, check names and limits); NULL without design */
} mc_ctx;

static void layout(mc_layout *L, const vibopt_problem *q, size_t nchecks)
{
    L->nmodes = 6 * q->nbodies;
    L->nloads = q->nloads;
    L->nshocks = q->nshocks;
    L->nchecks = nchecks;
    L->freq = 0;
    L->dec = L->freq + L->nmodes;
    L->sdef = L->dec + L->nmodes;
    L->strav = L->sdef + L->nloads;
    L->shock = L->strav + L->nloads;
    L->cval = L->shock + L->nshocks;
    L->csat = L->cval + nchecks;
    L->obj = L->csat + nchecks;
    L->width = L->obj + 1;
}

/* Largest |deflection| and |travel used| of a load case over the mounts. */
static void static_row(const vibopt_problem *q, const vibopt_static_case *c, double *def,
                       double *trav)
{
    *def = *trav = 0;
    for (size_t m = 0; m < q->nmounts; m++) {
        *def = fmax(*def, vo_mount_deflection(c, m));
        for (int a = 0; a < 3; a++)
            *trav = fmax(*trav, fabs(c->mounts[m].travel_used[a]));
    }
}

/* The shocks on the objective's analysed design, each at its own operating state
 * (contract 11.1), as its terms run them: those the terms ran are read again. */
static vibopt_status shock_row(const mc_ctx *c, vibopt_objective *o, double *row, char *msg)
{
    size_t nm = c->q->nmounts;
    double *ratio = malloc(6 * (nm ? nm : 1) * sizeof *ratio);
    vibopt_status st = ratio ? VIBOPT_OK : VIBOPT_ENOMEM;
    if (st != VIBOPT_OK)
        vo_set_error(msg, st, "out of memory");
    for (size_t s = 0; st == VIBOPT_OK && s < c->L.nshocks; s++) {
        if ((st = vo_objective_shock_at(o, s, ratio, ratio + 3 * nm)) != VIBOPT_OK) {
            vo_set_error(msg, st, "%s", o->errmsg);
            break;
        }
        double t = 0;
        for (size_t i = 0; i < 3 * nm; i++)
            t = fmax(t, ratio[3 * nm + i]);
        row[c->L.shock + s] = t;
    }
    free(ratio);
    return st;
}

static void fill_row(const mc_ctx *c, vibopt_objective *o, double *row)
{
    const mc_layout *L = &c->L;
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    for (size_t r = 0; r < L->nmodes; r++) {
        row[L->freq + r] = m->freq_hz[r];
        row[L->dec + r] = m->decoupling[r];
    }
    for (size_t l = 0; l < L->nloads; l++)
        static_row(o->view, vibopt_static_get(o->stat, l), row + L->sdef + l, row + L->strav + l);
    for (size_t k = 0; k < L->nchecks; k++) {
        row[L->cval + k] = o->checks[k].value;
        row[L->csat + k] = o->checks[k].satisfied;
    }
    row[L->obj] = o->res.objective;
}

/* One sample point: the design perturbed by it, analysed, into its row. Each point plans
 * its own workspaces: the bodies' scatter changes the mass matrix, which the modal solve
 * factors once at planning. */
static vibopt_status mc_item(void *ctx, size_t i, int w, double *row, char *msg)
{
    const mc_ctx *c = ctx;
    (void)w;
    const double *pt = vo_sample_point(&c->sample, i);
    vibopt_problem *sp = vo_tol_sample_problem(c->q, pt, 1);
    vibopt_objective *o = sp ? vibopt_objective_create(sp) : NULL;
    vibopt_status st = o ? VIBOPT_OK : VIBOPT_ENOMEM;
    if (!o)
        vo_set_error(msg, st, "tolerance sample %zu: out of memory or a singular mass matrix",
                     i + 1);
    if (o) {
        o->perturb = pt;
        /* from cold, as an analysis of the perturbed design: not from the equilibria the
         * isolation reference left (of the design without the mounts' scatter) */
        vo_objective_forget(o);
        if (c->ref) {
            o->iso_ref = c->ref->iso_ref;
            o->iso_status = c->ref->iso_status;
            memcpy(o->iso_msg, c->ref->iso_msg, sizeof o->iso_msg);
        }
        if ((st = vibopt_objective_run(o, NULL)) != VIBOPT_OK)
            vo_set_error(msg, st, "tolerance sample %zu: %s", i + 1, o->errmsg);
    }
    if (st == VIBOPT_OK)
        fill_row(c, o, row);
    if (st == VIBOPT_OK && c->L.nshocks) {
        char m2[VO_ERRMSG_MAX];
        if ((st = shock_row(c, o, row, m2)) != VIBOPT_OK)
            vo_set_error(msg, st, "tolerance sample %zu: %s", i + 1, m2);
    }
    vibopt_objective_free(o);
    vo_tol_sample_problem_free(sp);
    return st;
}

/* The plain objective of p (robust off) evaluated at the design as written: the checks'
 * names and limits, and the isolation reference every sample divides by. */
static vibopt_status make_ref(const vibopt_problem *p, vibopt_problem **rp,
                              vibopt_objective **ro, char *msg)
{
    *ro = NULL;
    *rp = NULL;
    if (!p->design.present)
        return VIBOPT_OK;
    if (!(*rp = vo_tol_sample_problem(p, NULL, 0)) || !(*ro = vibopt_objective_create(*rp)))
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    vibopt_status st = vibopt_objective_run(*ro, NULL);
    if (st != VIBOPT_OK)
        return vo_set_error(msg, st, "design as written: %s", (*ro)->errmsg);
    return VIBOPT_OK;
}

/* The rows of design q on n points from skip of stream. */
static vibopt_status run_rows(const vibopt_problem *p, const vibopt_problem *q, size_t n,
                              size_t skip, size_t stream, const vo_exec *ex, mc_ctx *c,
                              double **rows, vibopt_problem **rp, vibopt_objective **ro,
                              char *msg)
{
    *rows = NULL;
    vibopt_status st = make_ref(p, rp, ro, msg);
    if (st != VIBOPT_OK)
        return st;
    c->q = q;
    c->ref = *ro;
    layout(&c->L, q, *ro ? (*ro)->nchecks : 0);
    if (vo_sample_make(p, n, skip, stream, &c->sample) != VIBOPT_OK ||
        !(*rows = calloc(n * c->L.width, sizeof **rows)))
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    return vo_map(ex, n, c->L.width, mc_item, c, *rows, msg);
}

static void free_rows(mc_ctx *c, double *rows, vibopt_problem *rp, vibopt_objective *ro)
{
    vo_sample_free(&c->sample);
    free(rows);
    vibopt_objective_free(ro);
    vo_tol_sample_problem_free(rp);
}

/* ---- statistics -------------------------------------------------------------------------- */

static double robust_of(const vo_robust *r, const double *col, size_t stride, size_t n)
{
    if (r->form == VO_ROBUST_WORST)
        return gsl_stats_max(col, stride, n);
    double m = gsl_stats_mean(col, stride, n);
    return r->form == VO_ROBUST_MEAN ? m : m + r->k * gsl_stats_sd(col, stride, n);
}

static double yield_of(const double *col, size_t stride, size_t n)
{
    double met = 0;
    for (size_t i = 0; i < n; i++)
        met += col[i * stride];
    return met / (double)n;
}

/* Statistics of column col of the rows into metric m (values copied, sorted for the
 * percentiles). */
static int stat_column(vibopt_robust_metric *m, const double *rows, size_t width, size_t n,
                       size_t col)
{
    double *sorted = malloc(n * sizeof *sorted);
    m->values = malloc(n * sizeof *m->values);
    if (!sorted || !m->values) {
        free(sorted);
        return 0;
    }
    for (size_t i = 0; i < n; i++)
        m->values[i] = sorted[i] = rows[i * width + col];
    gsl_sort(sorted, 1, n);
    m->mean = gsl_stats_mean(m->values, 1, n);
    m->sd = gsl_stats_sd(m->values, 1, n);
    m->min = sorted[0];
    m->max = sorted[n - 1];
    m->p01 = gsl_stats_quantile_from_sorted_data(sorted, 1, n, 0.01);
    m->p99 = gsl_stats_quantile_from_sorted_data(sorted, 1, n, 0.99);
    free(sorted);
    return 1;
}

static int check_quantity(int cons)
{
    switch (cons) {
    case VIBOPT_CONS_FREQUENCY:
    case VIBOPT_CONS_BANDS: return VIBOPT_RQ_FREQUENCY;
    case VIBOPT_CONS_STATIC_DEFLECTION: return VIBOPT_RQ_LENGTH;
    case VIBOPT_CONS_TILT: return VIBOPT_RQ_ANGLE;
    case VIBOPT_CONS_TRANSMITTED_FORCE: return VIBOPT_RQ_FORCE;
    case VIBOPT_CONS_ISOLATION_DB: return VIBOPT_RQ_OTHER;   /* dB */
    default: return VIBOPT_RQ_FRACTION;
    }
}

static int any_travel(const vibopt_problem *q)
{
    for (size_t m = 0; m < q->nmounts; m++)
        if (q->mounts[m].has_travel)
            return 1;
    return 0;
}

/* The metrics' names and columns, in the results' order; returns the count (names and
 * cols may be NULL to count). */
static size_t metric_plan(const vibopt_problem *q, const mc_layout *L, const vibopt_objective *ro,
                          vibopt_robust_metric *out, size_t *cols)
{
    size_t k = 0;
    int trav = any_travel(q);
#define ADD(col, q_, ...)                                                                     \
    do {                                                                                      \
        if (out) {                                                                            \
            snprintf(out[k].name, sizeof out[k].name, __VA_ARGS__);                           \
            out[k].quantity = (q_);                                                           \
            out[k].has_limit = 0;                                                             \
            out[k].limit = NAN; /* none unless a constraint bounds it */                      \
            out[k].bound = NULL;                                                              \
            cols[k] = (col);                                                                  \
        }                                                                                     \
        k++;                                                                                  \
    } while (0)
    for (size_t r = 0; r < L->nmodes; r++) {
        ADD(L->freq + r, VIBOPT_RQ_FREQUENCY, "mode%zu.frequency_hz", r + 1);
        ADD(L->dec + r, VIBOPT_RQ_FRACTION, "mode%zu.decoupling", r + 1);
    }
    for (size_t l = 0; l < L->nloads; l++) {
        ADD(L->sdef + l, VIBOPT_RQ_LENGTH, "static.%s.max_deflection", q->loads[l].name);
        if (trav)
            ADD(L->strav + l, VIBOPT_RQ_FRACTION, "static.%s.max_travel_used", q->loads[l].name);
    }
    for (size_t s = 0; trav && s < L->nshocks; s++)
        ADD(L->shock + s, VIBOPT_RQ_FRACTION, "shock.%s.max_travel_used", q->shocks[s].name);
    for (size_t c = 0; c < L->nchecks; c++) {
        const vibopt_check *ck = &ro->checks[c];
        if (ck->subject)
            ADD(L->cval + c, check_quantity(ck->cons), "constraint.%s.%s.%s", ck->name,
                ck->subject, ck->bound);
        else
            ADD(L->cval + c, check_quantity(ck->cons), "constraint.%s.%s", ck->name, ck->bound);
        if (out) {
            out[k - 1].has_limit = 1;
            out[k - 1].limit = ck->limit;
            out[k - 1].bound = ck->bound;
        }
    }
#undef ADD
    return k;
}

/* ---- the metrics of one evaluated design, for the design of experiments ------------------ */

size_t vo_robust_metric_plan(const vibopt_problem *q, const vibopt_objective *o,
                             vibopt_robust_metric *meta)
{
    mc_layout L;
    layout(&L, q, o->nchecks);
    size_t n = metric_plan(q, &L, o, NULL, NULL);
    size_t *cols = meta ? calloc(n ? n : 1, sizeof *cols) : NULL;
    if (meta && !cols)
        return 0;
    if (meta)
        metric_plan(q, &L, o, meta, cols);
    free(cols);
    return n;
}

vibopt_status vo_robust_metric_row(const vibopt_problem *q, vibopt_objective *o, double *vals,
                                   char *msg)
{
    mc_ctx c;
    memset(&c, 0, sizeof c);
    c.q = q;
    layout(&c.L, q, o->nchecks);
    size_t n = metric_plan(q, &c.L, o, NULL, NULL);
    double *row = calloc(c.L.width, sizeof *row);
    size_t *cols = calloc(n ? n : 1, sizeof *cols);
    vibopt_robust_metric *meta = calloc(n ? n : 1, sizeof *meta);
    vibopt_status st = row && cols && meta ? VIBOPT_OK : VIBOPT_ENOMEM;
    if (st != VIBOPT_OK)
        vo_set_error(msg, st, "out of memory");
    if (st == VIBOPT_OK) {
        metric_plan(q, &c.L, o, meta, cols);
        fill_row(&c, o, row);
        if (c.L.nshocks)
            st = shock_row(&c, o, row, msg);
    }
    for (size_t k = 0; st == VIBOPT_OK && k < n; k++)
        vals[k] = row[cols[k]];
    free(row);
    free(cols);
    free(meta);
    return st;
}

static vibopt_status build_result(const vibopt_problem *p, const mc_ctx *c, const double *rows,
                                  const vibopt_objective *ro, vibopt_robustness *r, char *msg)
{
    const mc_layout *L = &c->L;
    size_t n = c->sample.n, nm = metric_plan(c->q, L, ro, NULL, NULL);
    size_t *cols = calloc(nm ? nm : 1, sizeof *cols);
    r->metrics = calloc(nm ? nm : 1, sizeof *r->metrics);
    r->yields = calloc(L->nchecks ? L->nchecks : 1, sizeof *r->yields);
    int ok = cols && r->metrics && r->yields;
    if (ok) {
        r->nmetrics = metric_plan(c->q, L, ro, r->metrics, cols);
        for (size_t k = 0; ok && k < nm; k++)
            ok = stat_column(&r->metrics[k], rows, L->width, n, cols[k]);
    }
    free(cols);
    if (!ok)
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    r->nyields = L->nchecks;
    for (size_t k = 0; k < L->nchecks; k++) {
        const vibopt_check *ck = &ro->checks[k];
        vibopt_robust_yield *y = &r->yields[k];
        if (ck->subject)
            snprintf(y->name, sizeof y->name, "%s %s (%s)", ck->name, ck->bound, ck->subject);
        else
            snprintf(y->name, sizeof y->name, "%s %s", ck->name, ck->bound);
        y->yield = yield_of(rows + L->csat + k, L->width, n);
        y->fresh = y->det = y->det_fresh = NAN; /* not estimated (vo_robust_compare) */
    }
    r->det_robust_objective = NAN;
    if (!p->robust.present) { /* no robust objective to state */
        r->yield_target = r->z = r->robust_objective = NAN;
        return VIBOPT_OK;
    }
    vo_robust_form_text(&p->robust, r->objective, sizeof r->objective);
    r->yield_target = p->robust.yield;
    r->z = gsl_cdf_ugaussian_Pinv(p->robust.yield);
    r->robust_objective = robust_of(&p->robust, rows + L->obj, L->width, n);
    return VIBOPT_OK;
}

vibopt_status vo_robust_analyse(const vibopt_problem *p, const vibopt_problem *q,
                                const vo_exec *ex, vibopt_robustness **out, char *msg)
{
    mc_ctx c;
    double *rows = NULL;
    vibopt_problem *rp = NULL;
    vibopt_objective *ro = NULL;
    memset(&c, 0, sizeof c);
    *out = NULL;
    vibopt_robustness *r = calloc(1, sizeof *r);
    if (!r)
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    size_t n = p->robust.samples;
    vibopt_status st = run_rows(p, q, n, 0, 0, ex, &c, &rows, &rp, &ro, msg);
    r->samples = n;
    r->seed = p->robust.seed;
    r->distribution = p->tol.uniform ? "uniform" : "normal";
    r->sequence = c.sample.sequence ? c.sample.sequence : "none";
    r->parameters = c.sample.dims;
    if (st == VIBOPT_OK)
        st = build_result(p, &c, rows, ro, r, msg);
    free_rows(&c, rows, rp, ro);
    if (st != VIBOPT_OK) {
        vibopt_robustness_free(r);
        return st;
    }
    *out = r;
    return VIBOPT_OK;
}

vibopt_status vo_robust_yields(const vibopt_problem *p, const vibopt_problem *q, size_t n,
                               size_t skip, size_t stream, const vo_exec *ex, double *yields,
                               double *objective, char *msg)
{
    mc_ctx c;
    double *rows = NULL;
    vibopt_problem *rp = NULL;
    vibopt_objective *ro = NULL;
    memset(&c, 0, sizeof c);
    vibopt_status st = run_rows(p, q, n, skip, stream, ex, &c, &rows, &rp, &ro, msg);
    if (st == VIBOPT_OK) {
        for (size_t k = 0; k < c.L.nchecks; k++)
            yields[k] = yield_of(rows + c.L.csat + k, c.L.width, n);
        if (objective)
            *objective = robust_of(&p->robust, rows + c.L.obj, c.L.width, n);
    }
    free_rows(&c, rows, rp, ro);
    return st;
}

/* ---- the robust optimisation's checks ------------------------------------------------------ */

vibopt_status vo_robust_compare(const vibopt_problem *p, const vibopt_problem *fin,
                                const vibopt_problem *det, int det_feasible, const vo_exec *ex,
                                vibopt_robustness *r, char *msg)
{
    size_t n = p->robust.samples, nf = 10 * n, ny = r->nyields;
    double *y = malloc((ny ? ny : 1) * sizeof *y);
    if (!y)
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    r->optimised = 1;
    vo_robust_form_text(&p->robust, r->objective, sizeof r->objective);
    r->yield_target = p->robust.yield;
    r->z = gsl_cdf_ugaussian_Pinv(p->robust.yield);
    r->fresh_samples = nf;
    /* the fresh sample: the points after the sample's, rotated by the next shifts */
    vibopt_status st = vo_robust_yields(p, fin, nf, n, 1, ex, y, NULL, msg);
    for (size_t k = 0; st == VIBOPT_OK && k < ny; k++) {
        r->yields[k].fresh = y[k];
        /* a yield is a count over nf: 1e-9 keeps k / nf == target from reading short */
        r->yields[k].yield_short = y[k] < r->yield_target - 1e-9;
        r->yield_short += (size_t)r->yields[k].yield_short;
    }
    if (st == VIBOPT_OK && det) {
        r->has_det = 1;
        r->det_feasible = det_feasible;
        st = vo_robust_yields(p, det, n, 0, 0, ex, y, &r->det_robust_objective, msg);
        for (size_t k = 0; st == VIBOPT_OK && k < ny; k++)
            r->yields[k].det = y[k];
        if (st == VIBOPT_OK)
            st = vo_robust_yields(p, det, nf, n, 1, ex, y, NULL, msg);
        for (size_t k = 0; st == VIBOPT_OK && k < ny; k++)
            r->yields[k].det_fresh = y[k];
    }
    free(y);
    return st;
}

size_t vo_robust_short_text(const vibopt_robustness *r, char *buf, size_t len)
{
    if (len)
        buf[0] = '\0';
    if (!r || !r->optimised || !r->yield_short || !len)
        return r && r->optimised ? r->yield_short : 0;
    int m = snprintf(buf, len, "yield short on the fresh sample of %zu (target %.4g%%):",
                     r->fresh_samples, 100 * r->yield_target);
    size_t at = m > 0 ? (size_t)m : 0, named = 0;
    for (size_t k = 0; k < r->nyields && at < len; k++) {
        const vibopt_robust_yield *y = &r->yields[k];
        if (!y->yield_short)
            continue;
        m = snprintf(buf + at, len - at, "%s %s %.1f%%", named++ ? ";" : "", y->name,
                     100 * y->fresh);
        at += m > 0 ? (size_t)m : 0;
    }
    return r->yield_short;
}

vibopt_problem *vo_robust_deterministic(const vibopt_problem *p)
{
    vibopt_problem *c = vibopt_problem_copy(p);
    if (c)
        c->robust.present = 0;
    return c;
}

void vo_robust_form_text(const vo_robust *r, char *buf, size_t len)
{
    if (r->form == VO_ROBUST_MEAN_SD)
        snprintf(buf, len, "mean + %g sd", r->k);
    else
        snprintf(buf, len, "%s", r->form == VO_ROBUST_MEAN ? "mean" : "worst");
}

void vibopt_robustness_free(vibopt_robustness *r)
{
    if (!r)
        return;
    for (size_t k = 0; k < r->nmetrics; k++)
        free(r->metrics[k].values);
    free(r->metrics);
    free(r->yields);
    free(r);
}
