/* bench_newton.c: speed of the nonlinear statics and of the operating point (no main). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/objective.h"
#include "vibopt/assemble.h"
#include "vibopt/static.h"
#include "model/problem_impl.h"
#include "solve/static_impl.h"
#include "bench_newton.h"

/* CPU time of the process: the machine is shared, and the ratio of two rows is what the
 * budgets judge (the bench runs single-threaded, OPENBLAS_NUM_THREADS=1) */
static double tnow(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void snub(vo_mount *m, int a, double lo, double hi)
{
    m->law[a].kind = VO_LAW_SNUBBER;
    m->law[a].gap_lo = lo;
    m->law[a].gap_hi = hi;
    m->law[a].rate = 1.5e6;
    m->law[a].k_ref = m->k[a];
    m->nonlinear = 1;
}

static void snubbered(vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++) {
        snub(&p->mounts[i], 0, -0.007, 0.007);
        snub(&p->mounts[i], 1, -0.007, 0.007);
        snub(&p->mounts[i], 2, -0.0015, 0.003);
    }
}

/* us per load case: warm static runs alternating between the design and one whose rates
 * differ by a factor (1 + step); step 0 repeats the converged point. */
static double static_case_us(vibopt_problem *p, double step, double *iters)
{
    vibopt_system *s = vibopt_system_create(p);
    vibopt_static *w = vibopt_static_create(p);
    double us = -1;
    *iters = 0;
    if (s && w && vibopt_system_run(s, p) == VIBOPT_OK) {
        vo_static_set_warm(w, 1);
        vibopt_static_run(w, p, s);
        size_t n = 0, it = 0;
        double t0 = tnow();
        for (; n < 20000; n++) {
            double f = (n & 1) ? 1 + step : 1 / (1 + step);
            for (size_t m = 0; m < p->nmounts; m++)
                for (int a = 0; a < 3; a++)
                    p->mounts[m].k[a] *= f;
            if (vibopt_static_run(w, p, s) != VIBOPT_OK)
                break;
            for (size_t c = 0; c < p->nloads; c++)
                it += vibopt_static_get(w, c)->iterations;
        }
        us = 1e6 * (tnow() - t0) / (double)(n * (p->nloads ? p->nloads : 1));
        *iters = (double)it / (double)(n * (p->nloads ? p->nloads : 1));
    }
    vibopt_static_free(w);
    vibopt_system_free(s);
    return us;
}

/* us per evaluation (gradient = 0) or per gradient along a slow walk through the bounds. */
static double eval_us(const vibopt_problem *p, int gradient)
{
    vibopt_objective *o = vibopt_objective_create(p);
    if (!o)
        return -1;
    size_t nv = p->design.nvars, ng = vibopt_objective_ng(o);
    double *x = calloc(nv + 1, sizeof *x), *df = calloc(nv + 1, sizeof *df);
    double *dg = calloc((ng + 1) * (nv + 1), sizeof *dg);
    size_t n = 0;
    double t0 = tnow(), t = t0;
    for (; t - t0 < 0.5; n++) {
        for (size_t i = 0; i < nv; i++) {
            const vo_variable *v = &p->design.vars[i];
            double u = 0.5 + 0.3 * sin(1e-3 * (double)n * (double)(i + 1));
            x[i] = v->min + u * (v->max - v->min);
        }
        if (gradient)
            vibopt_objective_gradient(o, x, NULL, df, dg);
        else
            vibopt_objective_run(o, x);
        t = tnow();
    }
    free(x);
    free(df);
    free(dg);
    vibopt_objective_free(o);
    return 1e6 * (t - t0) / (double)n;
}

/* The comparison is of modal + static evaluations: p's shock term and shock
 * constraints off (a travel constraint keeps its load cases). */
static void modal_static_only(vibopt_problem *p)
{
    vo_design *d = &p->design;
    size_t k = 0;
    d->terms[VIBOPT_TERM_SHOCK_DEFLECTION].enabled = 0;
    for (size_t i = 0; i < d->ncons; i++) {
        vo_constraint *c = &d->cons[i];
        if (c->kind == VIBOPT_CONS_TRAVEL)
            c->nshocks = 0;
        if (c->kind == VIBOPT_CONS_SHOCK_DEFLECTION ||
            (c->kind == VIBOPT_CONS_TRAVEL && c->nloads == 0)) {
            free(c->dofs), free(c->loads), free(c->shocks);
            continue;
        }
        d->cons[k++] = *c;
    }
    d->ncons = k;
}

void bench_newton(const char *problem_path)
{
    vibopt_problem *lin = vibopt_problem_create(), *nl = vibopt_problem_create();
    if (!lin || !nl || vibopt_problem_load(lin, problem_path) != VIBOPT_OK ||
        vibopt_problem_load(nl, problem_path) != VIBOPT_OK || !lin->nloads) {
        printf("bench_newton: %s: needs a loadable file with a load case\n", problem_path);
        vibopt_problem_free(lin);
        vibopt_problem_free(nl);
        return;
    }
    snubbered(nl);
    double it0, it1;
    double us0 = static_case_us(nl, 0, &it0), us1 = static_case_us(nl, 1e-4, &it1);
    printf("(CPU time; the file's mounts with snubbers)\n");
    printf("nonlinear static, converged point      %9.2f us / load case (%.2f Newton steps; "
           "target < 20 us: %s)\n", us0, it0, us0 < 20 ? "met" : "NOT met");
    printf("nonlinear static, neighbouring design  %9.2f us / load case (%.2f Newton steps; "
           "target < 20 us: %s)\n", us1, it1, us1 < 20 ? "met" : "NOT met");
    if (lin->design.present) {
        nl->operating_point = 0;
        modal_static_only(lin);
        modal_static_only(nl);
        double e0 = eval_us(lin, 0), e1 = eval_us(nl, 0);
        double g0 = eval_us(lin, 1), g1 = eval_us(nl, 1);
        printf("(modal + static terms and constraints: the shock term and constraints off)\n");
        printf("design evaluation, linear              %9.2f us  (no target)\n", e0);
        printf("design evaluation, operating point     %9.2f us  (%.2fx; target < 2x: %s)\n",
               e1, e1 / e0, e1 < 2 * e0 ? "met" : "NOT met");
        printf("gradient, linear                       %9.2f us  (no target)\n", g0);
        printf("gradient, operating point              %9.2f us  (%.2fx; no target)\n", g1,
               g1 / g0);
    }
    vibopt_problem_free(lin);
    vibopt_problem_free(nl);
}
