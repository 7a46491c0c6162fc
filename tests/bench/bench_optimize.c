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

/* The modal + static design of p: its shock term and shock constraints switched off.
 * Returns the constraint array to restore (kept must be freed by the caller). */
typedef struct bench_strip {
    vo_constraint *all, *kept;
    size_t nall;
    int term;
} bench_strip;

static void bench_strip_shock(vibopt_problem *p, bench_strip *b)
{
    vo_term *ts = &p->design.terms[VIBOPT_TERM_SHOCK_DEFLECTION];
    b->all = p->design.cons;
    b->nall = p->design.ncons;
    b->kept = calloc(b->nall + 1, sizeof *b->kept);
    b->term = ts->enabled;
    size_t nkept = 0;
    for (size_t i = 0; b->kept && i < b->nall; i++)
        if (b->all[i].kind != VIBOPT_CONS_SHOCK_DEFLECTION && b->all[i].kind != VIBOPT_CONS_TRAVEL)
            b->kept[nkept++] = b->all[i];
    ts->enabled = 0;
    p->design.cons = b->kept ? b->kept : b->all;
    p->design.ncons = b->kept ? nkept : b->nall;
}

static void bench_restore(vibopt_problem *p, bench_strip *b)
{
    p->design.terms[VIBOPT_TERM_SHOCK_DEFLECTION].enabled = b->term;
    p->design.cons = b->all;
    p->design.ncons = b->nall;
    free(b->kept);
}

static vibopt_problem *bench_load(const char *problem_path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, problem_path) != VIBOPT_OK) {
        printf("bench_optimize: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return NULL;
    }
    if (!p->design.present) {
        printf("bench_optimize: %s has no design section\n", problem_path);
        vibopt_problem_free(p);
        return NULL;
    }
    return p;
}

int bench_objective_count(const char *problem_path, size_t count)
{
    vibopt_problem *p = bench_load(problem_path);
    if (!p)
        return 1;
    bench_strip b;
    int shock = getenv("VIBOPT_BENCH_WITH_SHOCK") != NULL; /* the engine's shock term kept */
    bench_strip_shock(p, &b);
    if (shock)
        bench_restore(p, &b);
    vibopt_objective *o = vibopt_objective_create(p);
    double *x = calloc(p->design.nvars ? p->design.nvars : 1, sizeof *x), sum = 0;
    for (size_t n = 0; o && x && n < count; n++) {
        bench_point(p, n + 1, x);
        vibopt_objective_run(o, x);
        sum += vibopt_objective_get(o)->objective;
    }
    printf("%zu %s evaluations, sum of objectives %.17g\n", count,
           shock ? "modal + static + shock" : "modal + static", sum);
    free(x);
    vibopt_objective_free(o);
    if (!shock)
        bench_restore(p, &b);
    vibopt_problem_free(p);
    return 0;
}

void bench_optimize(const char *problem_path)
{
    vibopt_problem *p = bench_load(problem_path);
    if (!p)
        return;
    bench_strip b;
    size_t n;
    /* the modal + static figure runs without the shock term and the shock constraints */
    bench_strip_shock(p, &b);
    double r1 = bench_evals(p, 0, &n);
    printf("objective, modal + static terms:  %10.0f evaluations/s (%zu; target >= 200000/s: "
           "%s)\n", r1, n, r1 >= 200000 ? "met" : "NOT met");
    bench_restore(p, &b);
    double r2 = bench_evals(p, 0, &n);
    printf("objective, with the shock term:   %10.0f evaluations/s (%zu; target >= 5000/s: %s)\n",
           r2, n, r2 >= 5000 ? "met" : "NOT met");
    double r3 = bench_evals(p, 1, &n);
    printf("objective gradient (%zu variables): %8.0f gradients/s (no target)\n", p->design.nvars,
           r3);
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    if (h) {
        double t0 = bench_now();
        vibopt_status st = vibopt_optimize_run(h);
        double t = bench_now() - t0;
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        printf("optimisation (%s, %zu starts, %zu runs): %.3f s, %zu evaluations, objective "
               "%.4g -> %.4g, %s (target < 2 s: %s)\n", r->algorithm, r->starts, r->runs, t,
               r->evaluations, r->initial.objective, r->final.objective,
               st == VIBOPT_OK ? "feasible" : vibopt_strerror(st), t < 2 ? "met" : "NOT met");
    }
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}
