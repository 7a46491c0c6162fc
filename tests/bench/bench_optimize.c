/* bench_optimize.c: speed of the objective layer and of a whole optimisation (no main). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/objective.h"
#include "vibopt/optimize.h"
#include "model/problem_impl.h"
#include "bench_optimize.h"

static double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Point k of a simple additive-recurrence sequence inside the variables' bounds. */
static void bench_point(const vibopt_problem *p, size_t k, double *x)
{
    for (size_t i = 0; i < p->design.nvars; i++) {
        const vo_variable *v = &p->design.vars[i];
        double a = 0.6180339887498949 * (double)(i + 1), u = (double)k * a;
        u -= (double)(long long)u;
        x[i] = v->min + u * (v->max - v->min);
    }
}

/* Evaluations per second over at least 0.5 s. */
static double bench_evals(const vibopt_problem *p, int gradient, size_t *count)
{
    vibopt_objective *o = vibopt_objective_create(p);
    size_t nv = p->design.nvars, ng = o ? vibopt_objective_ng(o) : 0;
    double *x = calloc(nv ? nv : 1, sizeof *x), *df = calloc(nv ? nv : 1, sizeof *df);
    double *dg = calloc((ng ? ng : 1) * (nv ? nv : 1), sizeof *dg);
    double rate = 0;
    size_t n = 0;
    if (o && x && df && dg) {
        double t0 = bench_now(), t = t0;
        for (; t - t0 < 0.5; n++) {
            bench_point(p, n + 1, x);
            if (gradient)
                vibopt_objective_gradient(o, x, NULL, df, dg);
            else
                vibopt_objective_run(o, x);
            if ((n & 63) == 0)
                t = bench_now();
        }
        t = bench_now();
        rate = (double)n / (t - t0);
    }
    *count = n;
    free(x);
    free(df);
    free(dg);
    vibopt_objective_free(o);
    return rate;
}

void bench_optimize(const char *problem_path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, problem_path) != VIBOPT_OK) {
        printf("bench_optimize: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return;
    }
    if (!p->design.present) {
        printf("bench_optimize: %s has no design section\n", problem_path);
        vibopt_problem_free(p);
        return;
    }
    vo_term *ts = &p->design.terms[VIBOPT_TERM_SHOCK_DEFLECTION];
    /* the modal + static figure runs without the shock term and the shock constraints */
    vo_constraint *all = p->design.cons, *kept = calloc(p->design.ncons + 1, sizeof *kept);
    size_t nall = p->design.ncons, nkept = 0;
    for (size_t i = 0; kept && i < nall; i++)
        if (all[i].kind != VIBOPT_CONS_SHOCK_DEFLECTION && all[i].kind != VIBOPT_CONS_TRAVEL)
            kept[nkept++] = all[i];
    int te = ts->enabled;
    size_t n;
    ts->enabled = 0;
    p->design.cons = kept ? kept : all;
    p->design.ncons = kept ? nkept : nall;
    double r1 = bench_evals(p, 0, &n);
    printf("objective, modal + static terms:  %10.0f evaluations/s (%zu; target 50000)\n", r1, n);
    ts->enabled = te;
    p->design.cons = all;
    p->design.ncons = nall;
    free(kept);
    double r2 = bench_evals(p, 0, &n);
    printf("objective, with the shock term:   %10.0f evaluations/s (%zu; target 5000)\n", r2, n);
    double r3 = bench_evals(p, 1, &n);
    printf("objective gradient (%zu variables): %8.0f gradients/s\n", p->design.nvars, r3);
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    if (h) {
        double t0 = bench_now();
        vibopt_status st = vibopt_optimize_run(h);
        double t = bench_now() - t0;
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        printf("optimisation (%s, %zu starts, %zu runs): %.3f s, %zu evaluations, objective "
               "%.4g -> %.4g, %s (target < 2 s)\n", r->algorithm, r->starts, r->runs, t,
               r->evaluations, r->initial.objective, r->final.objective,
               st == VIBOPT_OK ? "feasible" : vibopt_strerror(st));
    }
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}
