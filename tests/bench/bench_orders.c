/* bench_orders.c: the whole fwd-pendulum optimisation with the isolation term (no main). */
#include <stdio.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/optimize.h"
#include "bench_orders.h"

#define PENDULUM "problems/fwd-pendulum.problem"

static double orders_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void bench_orders(const char *unused)
{
    (void)unused;
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, PENDULUM) != VIBOPT_OK) {
        printf("bench_orders: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return;
    }
    double t0 = orders_now();
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    vibopt_status st = h ? vibopt_optimize_run(h) : VIBOPT_ENOMEM;
    double t = orders_now() - t0;
    const vibopt_optimize_result *r = h ? vibopt_optimize_get(h) : NULL;
    if (r)
        printf("pendulum optimisation with isolation (%s, %zu runs): %.3f s, %zu evaluations, "
               "objective %.4g -> %.4g, %s (target < 5 s: %s)\n", r->algorithm, r->runs, t,
               r->evaluations, r->initial.objective, r->final.objective,
               st == VIBOPT_OK ? "feasible" : vibopt_strerror(st), t < 5 ? "met" : "NOT met");
    else
        printf("bench_orders: %s\n", vibopt_strerror(st));
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}
