/* design/doe.c: the design of experiments (contract 12.2): points of the design variables'
 * box (Latin hypercube, Sobol, full factorial), each evaluated by the objective as the
 * optimiser evaluates it; the metrics are the Monte Carlo's (design/robust.c, one rule), the
 * rows gathered by index (core/parallel.c), so every output is the same whatever the
 * threads and ranks. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include "vibopt/doe.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/qmc.h"
#include "design/objective_impl.h"
#include "design/robust.h"
#include "design/doe.h"
#include "model/units.h"
#include "core/blas.h"

struct vibopt_doe {
    const vibopt_problem *p;
    vo_doe s;                   /* the method: the file's doe:, or as vibopt_doe_set says */
    vibopt_problem *plain;      /* p without robust: (a DOE point is the nominal design) */
    vibopt_objective **obj;     /* one per worker */
    int nobj;
    vibopt_doe_result r;
    int have;
    const char **names;
    int *quantity;
    double *lo, *hi, *x, *values, *objective, *bin_x, *effect;
    int *feasible;
    size_t *bin_count;
    vibopt_robust_metric *metrics;
    char errmsg[VO_ERRMSG_MAX];
};

static const char *const method_names[] = {"lhs", "sobol", "factorial"};

/* The unit kind of what a variable moves (the file's units show it). */
static int var_quantity(vo_param prm)
{
    switch (prm) {
    case VO_PARAM_POS_X:
    case VO_PARAM_POS_Y:
    case VO_PARAM_POS_Z: return VO_Q_LENGTH;
    case VO_PARAM_ORI_A:
    case VO_PARAM_ORI_B:
    case VO_PARAM_ORI_C: return VO_Q_ANGLE;
    case VO_PARAM_K_U:
    case VO_PARAM_K_V:
    case VO_PARAM_K_W: return VO_Q_STIFFNESS;
    case VO_PARAM_K_SCALE:
    case VO_NPARAMS: return VO_Q_NONE;
    }
    return VO_Q_NONE;
}

vibopt_doe *vibopt_doe_create(const vibopt_problem *p)
{
    if (!p || !p->design.present || !p->design.nvars)
        return NULL;
    vibopt_doe *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    d->p = p;
    d->s = p->doe;
    if (!p->doe.present) { /* doe:'s defaults (model/parse_doe.c) */
        d->s.method = VO_DOE_LHS;
        d->s.samples = 100;
        d->s.levels = 3;
        d->s.seed = 1;
    }
    return d;
}

/* The limits of model/parse_doe.c: doe.samples, doe.levels, the factorial grid's size and
 * the Sobol sequence's dimensions. */
#define DOE_SAMPLES_MAX 1000000UL
#define DOE_LEVELS_MAX 1000UL
#define DOE_GRID_MAX 1e6
#define DOE_SOBOL_DIMS 40

vibopt_status vibopt_doe_set(vibopt_doe *d, const char *method, size_t points, unsigned long seed)
{
    VO_ARG(d, VIBOPT_EARG);
    VO_ARG_MSG(d, method, "vibopt_doe_set: no method");
    size_t nv = d->p->design.nvars, m = 0;
    while (m < 3 && strcmp(method, method_names[m]) != 0)
        m++;
    if (m == 3)
        return VO_ERR(d, VIBOPT_EARG, "vibopt_doe_set: method '%.40s': expected lhs, sobol "
                                      "or factorial", method);
    if (m == VO_DOE_FACTORIAL && (points < 2 || points > DOE_LEVELS_MAX ||
                                  pow((double)points, (double)nv) > DOE_GRID_MAX))
        return VO_ERR(d, VIBOPT_EARG, "vibopt_doe_set: factorial of %zu levels over %zu design "
                                      "variables: expected 2 to %lu levels and at most %.0f "
                                      "points", points, nv, DOE_LEVELS_MAX, DOE_GRID_MAX);
    if (m != VO_DOE_FACTORIAL && (points < 1 || points > DOE_SAMPLES_MAX))
        return VO_ERR(d, VIBOPT_EARG, "vibopt_doe_set: %zu points: expected 1 to %lu", points,
                      DOE_SAMPLES_MAX);
    if (m == VO_DOE_SOBOL && nv > DOE_SOBOL_DIMS)
        return VO_ERR(d, VIBOPT_EARG, "vibopt_doe_set: method sobol takes at most %d design "
                                      "variables, the design has %zu; use lhs", DOE_SOBOL_DIMS,
                      nv);
    if (seed > 4294967295UL)
        return VO_ERR(d, VIBOPT_EARG, "vibopt_doe_set: seed %lu: expected 0 to 4294967295",
                      seed);
    d->s.method = (vo_doe_method)m;
    if (m == VO_DOE_FACTORIAL)
        d->s.levels = points;
    else
        d->s.samples = points;
    d->s.seed = seed;
    return VIBOPT_OK;
}

static void release(vibopt_doe *d)
{
    for (int w = 0; w < d->nobj; w++)
        vibopt_objective_free(d->obj[w]);
    free(d->obj);
    d->obj = NULL;
    d->nobj = 0;
    vibopt_problem_free(d->plain);
    d->plain = NULL;
    free(d->names);
    free(d->quantity);
    free(d->lo);
    free(d->hi);
    free(d->x);
    free(d->values);
    free(d->objective);
    free(d->bin_x);
    free(d->effect);
    free(d->feasible);
    free(d->bin_count);
    free(d->metrics);
    d->names = NULL;
    d->quantity = NULL;
    d->lo = d->hi = d->x = d->values = d->objective = d->bin_x = d->effect = NULL;
    d->feasible = NULL;
    d->bin_count = NULL;
    d->metrics = NULL;
    d->have = 0;
}

void vibopt_doe_free(vibopt_doe *d)
{
    if (!d)
        return;
    release(d);
    free(d);
}

const vibopt_doe_result *vibopt_doe_get(const vibopt_doe *d)
{
    return d && d->have ? &d->r : NULL;
}

const char *vibopt_doe_errmsg(const vibopt_doe *d) { return d ? d->errmsg : VO_NO_HANDLE; }

/* ---- the points ---------------------------------------------------------------------------- */

/* Latin hypercube: per variable (in order) a random permutation of the n strata, then one
 * uniform draw inside each stratum; MT19937 seeded with seed. */
static int lhs_points(size_t n, size_t nv, unsigned long seed, double *u)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    size_t *perm = malloc(n * sizeof *perm);
    if (!g || !perm) {
        gsl_rng_free(g);
        free(perm);
        return 0;
    }
    gsl_rng_set(g, seed);
    for (size_t j = 0; j < nv; j++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        gsl_ran_shuffle(g, perm, n, sizeof *perm);
        for (size_t i = 0; i < n; i++)
            u[i * nv + j] = ((double)perm[i] + gsl_rng_uniform(g)) / (double)n;
    }
    gsl_rng_free(g);
    free(perm);
    return 1;
}

static int sobol_points(size_t n, size_t nv, unsigned long seed, double *u)
{
    vo_qmc *q = vo_qmc_create(nv, seed, 0);
    if (!q)
        return 0;
    for (size_t i = 0; i < n; i++)
        vo_qmc_next(q, u + i * nv);
    vo_qmc_free(q);
    return 1;
}

/* levels^nv points, the last variable fastest; level k of L at lo + k (hi - lo) / (L - 1),
 * the top level at hi exactly. */
static void factorial_points(size_t n, size_t nv, size_t levels, const double *lo,
                             const double *hi, double *x)
{
    for (size_t i = 0; i < n; i++) {
        size_t rest = i;
        for (size_t j = nv; j-- > 0;) {
            size_t k = rest % levels;
            rest /= levels;
            x[i * nv + j] = k + 1 == levels ? hi[j]
                                            : lo[j] + (double)k * (hi[j] - lo[j]) /
                                                          (double)(levels - 1);
        }
    }
}

static vibopt_status make_points(vibopt_doe *d)
{
    const vo_doe *s = &d->s;
    size_t nv = d->r.nvars, n = d->r.npoints;
    if (s->method == VO_DOE_FACTORIAL) {
        factorial_points(n, nv, s->levels, d->lo, d->hi, d->x);
        return VIBOPT_OK;
    }
    int ok = s->method == VO_DOE_LHS ? lhs_points(n, nv, s->seed, d->x)
                                     : sobol_points(n, nv, s->seed, d->x);
    if (!ok)
        return vo_set_error(d->errmsg, VIBOPT_ENOMEM, "doe: out of memory");
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < nv; j++) {
            double *v = &d->x[i * nv + j];
            *v = d->lo[j] + *v * (d->hi[j] - d->lo[j]);
        }
    return VIBOPT_OK;
}

/* ---- the evaluation ------------------------------------------------------------------------ */

/* One point: the objective of worker w at x (cold: no warm start from the point before),
 * its metrics, feasible and objective into row. */
static vibopt_status doe_item(void *ctx, size_t i, int w, double *row, char *msg)
{
    vibopt_doe *d = ctx;
    vibopt_objective *o = d->obj[w];
    size_t nm = d->r.nmetrics;
    vo_objective_forget(o);
    vibopt_status st = vibopt_objective_run(o, d->x + i * d->r.nvars);
    if (st != VIBOPT_OK)
        return vo_set_error(msg, st, "doe point %zu: %s", i + 1, vibopt_objective_errmsg(o));
    char m2[VO_ERRMSG_MAX];
    if ((st = vo_robust_metric_row(d->plain, o, row, m2)) != VIBOPT_OK)
        return vo_set_error(msg, st, "doe point %zu: %s", i + 1, m2);
    const vibopt_objective_result *res = vibopt_objective_get(o);
    for (size_t k = 0; k < nm; k++)
        if (!isfinite(row[k]))
            return vo_set_error(msg, VIBOPT_ENUMERIC, "doe point %zu: %s is not finite", i + 1,
                                d->metrics[k].name);
    if (!isfinite(res->objective))
        return vo_set_error(msg, VIBOPT_ENUMERIC, "doe point %zu: the objective is not finite",
                            i + 1);
    row[nm] = res->feasible;
    row[nm + 1] = res->objective;
    return VIBOPT_OK;
}

static vibopt_status setup(vibopt_doe *d, int workers)
{
    const vibopt_problem *p = d->p;
    const vo_doe *s = &d->s;
    size_t nv = p->design.nvars;
    size_t n = s->method == VO_DOE_FACTORIAL
                   ? (size_t)llround(pow((double)s->levels, (double)nv))
                   : s->samples;
    d->r.method = method_names[s->method];
    d->r.seed = s->method == VO_DOE_FACTORIAL ? 0 : s->seed;
    d->r.levels = s->method == VO_DOE_FACTORIAL ? s->levels : 0;
    d->r.npoints = n;
    d->r.nvars = nv;
    d->r.nbins = s->method == VO_DOE_FACTORIAL ? s->levels : VIBOPT_DOE_BINS;
    if (!(d->plain = vibopt_problem_copy(p)))
        return vo_set_error(d->errmsg, VIBOPT_ENOMEM, "doe: out of memory");
    d->plain->robust.present = 0;
    d->nobj = workers;
    if (!(d->obj = calloc((size_t)workers, sizeof *d->obj)))
        return vo_set_error(d->errmsg, VIBOPT_ENOMEM, "doe: out of memory");
    for (int w = 0; w < workers; w++)
        if (!(d->obj[w] = vibopt_objective_create(d->plain)))
            return vo_set_error(d->errmsg, VIBOPT_ENOMEM,
                                "doe: out of memory or a singular mass matrix");
    /* the checks carry their names once evaluated: the design as written names them */
    vibopt_status st = vibopt_objective_run(d->obj[0], NULL);
    if (st != VIBOPT_OK)
        return vo_set_error(d->errmsg, st, "doe: the design as written: %s",
                            vibopt_objective_errmsg(d->obj[0]));
    size_t nm = vo_robust_metric_plan(d->plain, d->obj[0], NULL), nb = d->r.nbins;
    d->r.nmetrics = nm;
    d->names = calloc(nv, sizeof *d->names);
    d->quantity = calloc(nv, sizeof *d->quantity);
    d->lo = calloc(nv, sizeof *d->lo);
    d->hi = calloc(nv, sizeof *d->hi);
    d->x = calloc(n * nv, sizeof *d->x);
    d->values = calloc(n * (nm + 2), sizeof *d->values);
    d->objective = calloc(n, sizeof *d->objective);
    d->feasible = calloc(n, sizeof *d->feasible);
    d->metrics = calloc(nm ? nm : 1, sizeof *d->metrics);
    d->bin_x = calloc(nv * nb, sizeof *d->bin_x);
    d->bin_count = calloc(nv * nb, sizeof *d->bin_count);
    d->effect = calloc(nv * (nm ? nm : 1) * nb, sizeof *d->effect);
    if (!d->names || !d->quantity || !d->lo || !d->hi || !d->x || !d->values ||
        !d->objective || !d->feasible || !d->metrics || !d->bin_x || !d->bin_count ||
        !d->effect || (nm && vo_robust_metric_plan(d->plain, d->obj[0], d->metrics) != nm))
        return vo_set_error(d->errmsg, VIBOPT_ENOMEM, "doe: out of memory");
    for (size_t j = 0; j < nv; j++) {
        const vo_variable *v = &p->design.vars[j];
        d->names[j] = v->name;
        d->quantity[j] = var_quantity(v->param);
        d->lo[j] = v->min;
        d->hi[j] = v->max;
    }
    return VIBOPT_OK;
}

/* The bin of value v of variable j: a factorial's level, else one of nb equal widths. */
static size_t bin_of(const vibopt_doe *d, size_t j, double v)
{
    size_t nb = d->r.nbins;
    double w = d->hi[j] - d->lo[j], t = w > 0 ? (v - d->lo[j]) / w : 0;
    double b = d->r.levels ? floor(t * (double)(nb - 1) + 0.5) : floor(t * (double)nb);
    return b < 0 ? 0 : b >= (double)nb ? nb - 1 : (size_t)b;
}

/* Main effects (mean metric per bin, summed in point order) and the best feasible point. */
static void summarise(vibopt_doe *d, const double *rows)
{
    size_t n = d->r.npoints, nv = d->r.nvars, nm = d->r.nmetrics, nb = d->r.nbins;
    size_t width = nm + 2;
    d->r.best = VIBOPT_NOT_FOUND;
    d->r.nfeasible = 0;
    for (size_t t = 0; t < VIBOPT_NTERMS; t++)
        d->r.has_objective |= d->p->design.terms[t].enabled;
    for (size_t i = 0; i < n; i++) {
        const double *row = rows + i * width;
        memcpy(d->values + i * nm, row, nm * sizeof *row);
        d->feasible[i] = row[nm] != 0;
        d->objective[i] = row[nm + 1];
        d->r.nfeasible += (size_t)d->feasible[i];
        if (d->feasible[i] && d->r.has_objective &&
            (d->r.best == VIBOPT_NOT_FOUND || d->objective[i] < d->objective[d->r.best]))
            d->r.best = i;
    }
    for (size_t j = 0; j < nv; j++) {
        for (size_t b = 0; b < nb; b++)
            d->bin_x[j * nb + b] =
                d->r.levels ? (b + 1 == nb ? d->hi[j]
                                           : d->lo[j] + (double)b * (d->hi[j] - d->lo[j]) /
                                                            (double)(nb - 1))
                            : d->lo[j] + ((double)b + 0.5) * (d->hi[j] - d->lo[j]) / (double)nb;
        for (size_t i = 0; i < n; i++) {
            size_t b = bin_of(d, j, d->x[i * nv + j]);
            d->bin_count[j * nb + b]++;
            for (size_t m = 0; m < nm; m++)
                d->effect[(j * nm + m) * nb + b] += d->values[i * nm + m];
        }
        for (size_t b = 0; b < nb; b++)
            for (size_t m = 0; m < nm; m++) {
                size_t c = d->bin_count[j * nb + b];
                double *e = &d->effect[(j * nm + m) * nb + b];
                *e = c ? *e / (double)c : NAN; /* no point in the bin: no mean */
            }
    }
}

static void publish(vibopt_doe *d)
{
    vibopt_doe_result *r = &d->r;
    r->var_names = d->names;
    r->var_quantity = d->quantity;
    r->lo = d->lo;
    r->hi = d->hi;
    r->x = d->x;
    r->metrics = d->metrics;
    r->values = d->values;
    r->feasible = d->feasible;
    r->objective = d->objective;
    r->bin_x = d->bin_x;
    r->bin_count = d->bin_count;
    r->effect = d->effect;
    d->have = 1;
}

vibopt_status vibopt_doe_run(vibopt_doe *d, int jobs)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(d, VIBOPT_EARG);
    vo_exec ex = {jobs > 1 ? jobs : 1, NULL};
    return vo_doe_run(d, &ex);
}

vibopt_status vo_doe_run(vibopt_doe *d, const vo_exec *ex)
{
    VO_ARG(d && ex, VIBOPT_EARG);
    release(d);
    memset(&d->r, 0, sizeof d->r);
    d->errmsg[0] = '\0';
    vibopt_status st = setup(d, vo_exec_workers(ex));
    if (st == VIBOPT_OK)
        st = make_points(d);
    size_t width = d->r.nmetrics + 2;
    double *rows = st == VIBOPT_OK ? calloc(d->r.npoints * width, sizeof *rows) : NULL;
    if (st == VIBOPT_OK && !rows)
        st = vo_set_error(d->errmsg, VIBOPT_ENOMEM, "doe: out of memory");
    if (st == VIBOPT_OK)
        st = vo_map(ex, d->r.npoints, width, doe_item, d, rows, d->errmsg);
    if (st == VIBOPT_OK) {
        summarise(d, rows);
        publish(d);
    }
    free(rows);
    for (int w = 0; w < d->nobj; w++) /* the workspaces go; the result stays */
        vibopt_objective_free(d->obj[w]);
    d->nobj = 0;
    if (st != VIBOPT_OK) {
        char keep[VO_ERRMSG_MAX];
        snprintf(keep, sizeof keep, "%s", d->errmsg);
        release(d);
        snprintf(d->errmsg, sizeof d->errmsg, "%s", keep);
    }
    return st;
}
