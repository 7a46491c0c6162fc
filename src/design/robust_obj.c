/* design/robust_obj.c: the robust objective (README 'Robust design'): every design is
 * evaluated on the same tolerance sample (common random numbers, so the objective stays as
 * smooth as the nominal one), and the sample's statistics replace the nominal values. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>
#include "design/objective_impl.h"
#include "model/tolerance.h"
#include "core/parallel.h"

struct vo_robust_obj {
    size_t n;                   /* sample points */
    vo_sample sample;           /* their perturbations */
    vibopt_problem **probs;     /* per point: the problem with its bodies perturbed */
    vibopt_objective **objs;    /* per point: a plain objective on it (mounts perturbed by
                                 * its perturb hook after the variables) */
    size_t ng, nchecks, width;  /* row: objective, ng g values, nchecks values, satisfied */
    double *rows;               /* n x width, in sample order */
    double z;                   /* Phi^-1(yield) */
    const vibopt_objective *nominal; /* during an evaluation: whose base mounts apply */
    const double *x;            /* during an evaluation: the design */
};

void vo_robust_obj_free(struct vo_robust_obj *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < r->n; i++) {
        if (r->objs)
            vibopt_objective_free(r->objs[i]);
        if (r->probs)
            vo_tol_sample_problem_free(r->probs[i]);
    }
    free(r->objs);
    free(r->probs);
    free(r->rows);
    vo_sample_free(&r->sample);
    free(r);
}

struct vo_robust_obj *vo_robust_obj_create(const vibopt_objective *o)
{
    const vibopt_problem *p = o->p;
    struct vo_robust_obj *r = calloc(1, sizeof *r);
    if (!r || vo_sample_make(p, p->robust.samples, 0, 0, &r->sample) != VIBOPT_OK) {
        free(r);
        return NULL;
    }
    r->n = p->robust.samples;
    r->ng = o->ng;
    r->nchecks = o->nchecks;
    r->width = 1 + r->ng + 2 * r->nchecks;
    r->z = gsl_cdf_ugaussian_Pinv(p->robust.yield);
    r->probs = calloc(r->n, sizeof *r->probs);
    r->objs = calloc(r->n, sizeof *r->objs);
    r->rows = calloc(r->n * r->width, sizeof *r->rows);
    if (!r->probs || !r->objs || !r->rows)
        goto fail;
    for (size_t i = 0; i < r->n; i++) {
        const double *pt = vo_sample_point(&r->sample, i);
        if (!(r->probs[i] = vo_tol_sample_problem(p, pt, 0)) ||
            !(r->objs[i] = vibopt_objective_create(r->probs[i])))
            goto fail;
        vibopt_objective *s = r->objs[i];
        s->perturb = pt;
        /* the isolation term divides by the nominal design as written, in every sample */
        s->iso_ref = o->iso_ref;
        s->iso_status = o->iso_status;
        memcpy(s->iso_msg, o->iso_msg, sizeof s->iso_msg);
    }
    return r;
fail:
    vo_robust_obj_free(r);
    return NULL;
}

/* One sample point: the design on it, into its row. */
static vibopt_status sample_item(void *ctx, size_t i, int w, double *row, char *msg)
{
    struct vo_robust_obj *r = ctx;
    vibopt_objective *s = r->objs[i];
    (void)w; /* each point has its own workspace: any worker may run it */
    /* the catalogue stage swaps parts into the nominal base: the sample follows */
    memcpy(s->base, r->nominal->base, s->nm * sizeof *s->base);
    vibopt_status st = vibopt_objective_run(s, r->x);
    if (st != VIBOPT_OK)
        return vo_set_error(msg, st, "tolerance sample %zu: %s", i + 1, s->errmsg);
    const vibopt_objective_result *res = vibopt_objective_get(s);
    row[0] = res->objective;
    memcpy(row + 1, res->g, r->ng * sizeof *row);
    for (size_t k = 0; k < r->nchecks; k++) {
        row[1 + r->ng + k] = res->checks[k].value;
        row[1 + r->ng + r->nchecks + k] = res->checks[k].satisfied;
    }
    return VIBOPT_OK;
}

static double col_mean(const struct vo_robust_obj *r, size_t c)
{
    return gsl_stats_mean(r->rows + c, r->width, r->n);
}

static double col_sd(const struct vo_robust_obj *r, size_t c)
{
    return gsl_stats_sd(r->rows + c, r->width, r->n);
}

static double robust_objective(const struct vo_robust_obj *r, const vibopt_problem *p)
{
    if (p->robust.form == VO_ROBUST_WORST)
        return gsl_stats_max(r->rows, r->width, r->n);
    double m = col_mean(r, 0);
    return p->robust.form == VO_ROBUST_MEAN ? m : m + p->robust.k * col_sd(r, 0);
}

vibopt_status vo_robust_obj_eval(struct vo_robust_obj *r, vibopt_objective *o, const double *x)
{
    char msg[VO_ERRMSG_MAX] = "";
    r->nominal = o;
    r->x = x;
    /* serial inside one evaluation: the optimiser's parallel level is the multistart */
    vibopt_status st = vo_map(NULL, r->n, r->width, sample_item, r, r->rows, msg);
    if (st != VIBOPT_OK)
        return vo_set_error(o->errmsg, st, "%s", msg);
    vibopt_objective_result *res = &o->res;
    res->objective = robust_objective(r, o->p);
    double gmax = 0;
    for (size_t i = 0; i < r->ng; i++) {
        o->g[i] = col_mean(r, 1 + i) + r->z * col_sd(r, 1 + i);
        gmax = fmax(gmax, o->g[i]);
    }
    res->max_violation = gmax;
    res->feasible = gmax <= VIBOPT_FEASIBILITY_TOL;
    for (size_t k = 0; k < r->nchecks; k++) {
        vibopt_check *c = &o->checks[k];
        int is_max = strcmp(c->bound, "max") == 0;
        double m = col_mean(r, 1 + r->ng + k), sd = col_sd(r, 1 + r->ng + k);
        double scale = c->limit > 0 ? c->limit : 1.0;
        c->value = is_max ? m + r->z * sd : m - r->z * sd;
        c->satisfied = (is_max ? c->value - c->limit : c->limit - c->value) / scale <=
                       VIBOPT_FEASIBILITY_TOL;
    }
    return VIBOPT_OK;
}
