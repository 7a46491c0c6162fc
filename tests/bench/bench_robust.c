/* bench_robust.c: the tolerance Monte Carlo and the robust optimisation of engine.problem
 * (README 'Performance'); serial until vo_map runs threads. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/optimize.h"
#include "model/problem_impl.h"
#include "design/robust.h"
#include "bench_robust.h"

#define SAMPLES 64
#define STARTS 16
#define ROBUST_EVALS 800   /* robust evaluations: each is SAMPLES + 1 objective evaluations */

static double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* problems/engine-robust.problem's tolerances and robust: block, 64 points. */
static void tolerate(vibopt_problem *p)
{
    vo_tolerances *t = &p->tol;
    t->present = 1;
    t->stiffness = 0.15;
    t->position = 0.002;
    t->orientation = 2 * VO_PI / 180;
    t->mass = 0.02;
    t->inertia = 0.05;
    t->cog = 0.003;
    vo_robust *r = &p->robust;
    r->samples = SAMPLES;
    r->seed = 7;
    r->form = VO_ROBUST_MEAN_SD;
    r->k = 2;
    r->yield = 0.9;
}

void bench_robust(const char *problem_path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, problem_path) != VIBOPT_OK || !p->design.present) {
        printf("bench_robust: %s: %s\n", problem_path, p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return;
    }
    tolerate(p);
    char msg[VO_ERRMSG_MAX];
    vibopt_robustness *r = NULL;
    double t0 = bench_now();
    vibopt_status st = vo_robust_analyse(p, p, NULL, &r, msg);
    printf("Monte Carlo, %d samples (modes, static, shock, constraints): %.3f s%s%s\n", SAMPLES,
           bench_now() - t0, st == VIBOPT_OK ? "" : ": ", st == VIBOPT_OK ? "" : msg);
    vibopt_robustness_free(r);
    p->robust.present = 1;
    p->design.opt.starts = STARTS;
    p->design.opt.max_evaluations = ROBUST_EVALS;
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    if (h) {
        t0 = bench_now();
        st = vibopt_optimize_run(h);
        double t = bench_now() - t0;
        const vibopt_optimize_result *o = vibopt_optimize_get(h);
        printf("robust optimisation (%d samples, %zu starts, %zu robust evaluations = %zu "
               "analyses, shock term included): %.2f s, robust objective %.4g -> %.4g, %s "
               "(target < 20 s with --jobs 2)\n", SAMPLES, o->starts, o->evaluations,
               o->evaluations * (SAMPLES + 1), t, o->initial.objective, o->final.objective,
               st == VIBOPT_OK ? "feasible" : vibopt_strerror(st));
    }
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}
