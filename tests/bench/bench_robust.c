/* bench_robust.c: the tolerance Monte Carlo and the robust optimisation of engine.problem
 * (README 'Performance'), on one thread and on two. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/optimize.h"
#include "model/problem_impl.h"
#include "design/robust.h"
#include "core/parallel.h"
#include "bench_robust.h"

#define SAMPLES 64
#define STARTS 16
#define ROBUST_EVALS 800
#define MC_LARGE 2048     /* the Monte Carlo timed on one and two threads */   /* robust evaluations: each is SAMPLES + 1 objective evaluations */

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

/* The Monte Carlo of n points on jobs threads: wall seconds (negative on failure). */
static double monte_carlo(vibopt_problem *p, size_t n, int jobs)
{
    char msg[VO_ERRMSG_MAX];
    vibopt_robustness *r = NULL;
    vo_exec ex = {jobs, NULL};
    p->robust.samples = n;
    double t0 = bench_now();
    vibopt_status st = vo_robust_analyse(p, p, &ex, &r, msg);
    double t = bench_now() - t0;
    vibopt_robustness_free(r);
    p->robust.samples = SAMPLES;
    if (st != VIBOPT_OK)
        printf("bench_robust: Monte Carlo: %s\n", msg);
    return st == VIBOPT_OK ? t : -1;
}

/* The robust optimisation on jobs threads: prints its line, returns its wall seconds. */
static double robust_optimisation(const vibopt_problem *p, int jobs)
{
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    if (!h || vibopt_optimize_set_jobs(h, jobs) != VIBOPT_OK) {
        vibopt_optimize_free(h);
        return -1;
    }
    double t0 = bench_now();
    vibopt_status st = vibopt_optimize_run(h);
    double t = bench_now() - t0;
    const vibopt_optimize_result *o = vibopt_optimize_get(h);
    printf("robust optimisation, --jobs %d (%d samples, %zu starts, %zu robust evaluations = "
           "%zu analyses, shock term included): %.2f s, robust objective %.4g -> %.4g, %s%s\n",
           jobs, SAMPLES, o->starts, o->evaluations, o->evaluations * (SAMPLES + 1), t,
           o->initial.objective, o->final.objective,
           st == VIBOPT_OK ? "feasible" : vibopt_strerror(st),
           jobs != 2 ? " (target at --jobs 2)" : t < 20 ? " (target < 20 s: met)"
                                                         : " (target < 20 s: NOT met)");
    vibopt_optimize_free(h);
    return t;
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
    printf("Monte Carlo, %d samples (modes, static, shock, constraints): %.3f s (no target)\n",
           SAMPLES, monte_carlo(p, SAMPLES, 1));
    double t1 = monte_carlo(p, MC_LARGE, 1), t2 = monte_carlo(p, MC_LARGE, 2);
    printf("Monte Carlo, %d samples: --jobs 1 %.3f s, --jobs 2 %.3f s: %.2fx (target >= 1.7x: "
           "%s)\n", MC_LARGE, t1, t2, t1 / t2, t1 >= 1.7 * t2 ? "met" : "NOT met");
    p->robust.present = 1;
    p->design.opt.starts = STARTS;
    p->design.opt.max_evaluations = ROBUST_EVALS;
    t1 = robust_optimisation(p, 1);
    t2 = robust_optimisation(p, 2);
    printf("robust optimisation --jobs 1 -> 2: %.2fx (target >= 1.7x: %s)\n", t1 / t2,
           t1 >= 1.7 * t2 ? "met" : "NOT met");
    vibopt_problem_free(p);
}
