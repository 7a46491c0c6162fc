/* design/robust_obj.c: the robust objective's sample and statistics (README 'Robust
 * design'): the perturbed problems every design is evaluated on (the same for every design:
 * common random numbers, so the objective stays as smooth as the nominal one), and the
 * statistics that turn the sample's rows into the robust objective and constraints. The
 * objective (objective.c) evaluates the sample; this file calls nothing of it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>
#include "design/objective_impl.h"
#include "model/tolerance.h"

struct vo_robust_obj {
    size_t n;                   /* sample points */
    vo_sample sample;           /* their perturbations */
    vibopt_problem **probs;     /* per point: the problem with its bodies perturbed */
    size_t ng, nchecks, width;  /* row: objective, ng g values, nchecks values, satisfied */
    double *rows;               /* n x width, in sample order */
    double z;                   /* Phi^-1(yield) */
};

void vo_robust_obj_free(vo_robust_obj *r)
{
    if (!r)
        return;
    for (size_t i = 0; r->probs && i < r->n; i++)
        vo_tol_sample_problem_free(r->probs[i]);
    free(r->probs);
    free(r->rows);
    vo_sample_free(&r->sample);
    free(r);
}

vo_robust_obj *vo_robust_obj_create(const vibopt_problem *p, size_t ng, size_t nchecks)
{
    vo_robust_obj *r = calloc(1, sizeof *r);
    if (!r || vo_sample_make(p, p->robust.samples, 0, 0, &r->sample) != VIBOPT_OK) {
        free(r);
        return NULL;
    }
    r->n = p->robust.samples;
    r->ng = ng;
    r->nchecks = nchecks;
    r->width = 1 + ng + 2 * nchecks;
    r->z = gsl_cdf_ugaussian_Pinv(p->robust.yield);
    r->probs = calloc(r->n, sizeof *r->probs);
    r->rows = calloc(r->n * r->width, sizeof *r->rows);
    if (!r->probs || !r->rows)
        goto fail;
    for (size_t i = 0; i < r->n; i++)
        if (!(r->probs[i] = vo_tol_sample_problem(p, vo_sample_point(&r->sample, i), 0)))
            goto fail;
    return r;
fail:
    vo_robust_obj_free(r);
    return NULL;
}

size_t vo_robust_obj_n(const vo_robust_obj *r) { return r->n; }
size_t vo_robust_obj_width(const vo_robust_obj *r) { return r->width; }
double *vo_robust_obj_rows(vo_robust_obj *r) { return r->rows; }
const vibopt_problem *vo_robust_obj_problem(const vo_robust_obj *r, size_t i)
{
    return r->probs[i];
}
const double *vo_robust_obj_point(const vo_robust_obj *r, size_t i)
{
    return vo_sample_point(&r->sample, i);
}

void vo_robust_obj_row(const vo_robust_obj *r, const vibopt_objective_result *res, double *row)
{
    row[0] = res->objective;
    memcpy(row + 1, res->g, r->ng * sizeof *row);
    for (size_t k = 0; k < r->nchecks; k++) {
        row[1 + r->ng + k] = res->checks[k].value;
        row[1 + r->ng + r->nchecks + k] = res->checks[k].satisfied;
    }
}

static double col_mean(const vo_robust_obj *r, size_t c)
{
    return gsl_stats_mean(r->rows + c, r->width, r->n);
}

static double col_sd(const vo_robust_obj *r, size_t c)
{
    return gsl_stats_sd(r->rows + c, r->width, r->n);
}

static double robust_objective(const vo_robust_obj *r, const vo_robust *rb)
{
    if (rb->form == VO_ROBUST_WORST)
        return gsl_stats_max(r->rows, r->width, r->n);
    double m = col_mean(r, 0);
    return rb->form == VO_ROBUST_MEAN ? m : m + rb->k * col_sd(r, 0);
}

/* The g values steer the optimiser; feasible and max_violation are judged on the checks
 * (the values the console, report and results.json print, contract part three): the robust
 * check of an aggregate (the worst mount, a bands depth clamped at 0) is not the largest
 * robust g, so the two can disagree, and the printed one decides. */
void vo_robust_obj_finish(const vo_robust_obj *r, const vo_robust *rb,
                          vibopt_objective_result *res, double *g, vibopt_check *checks)
{
    res->objective = robust_objective(r, rb);
    for (size_t i = 0; i < r->ng; i++)
        g[i] = col_mean(r, 1 + i) + r->z * col_sd(r, 1 + i);
    double vmax = 0;
    int all = 1;
    for (size_t k = 0; k < r->nchecks; k++) {
        vibopt_check *c = &checks[k];
        int is_max = strcmp(c->bound, "max") == 0;
        double m = col_mean(r, 1 + r->ng + k), sd = col_sd(r, 1 + r->ng + k);
        double scale = c->limit > 0 ? c->limit : 1.0;
        c->value = is_max ? m + r->z * sd : m - r->z * sd;
        double v = (is_max ? c->value - c->limit : c->limit - c->value) / scale;
        c->satisfied = v <= VIBOPT_FEASIBILITY_TOL;
        all = all && c->satisfied;
        vmax = fmax(vmax, v);
    }
    res->feasible = all;
    res->max_violation = all ? 0 : vmax;
}
