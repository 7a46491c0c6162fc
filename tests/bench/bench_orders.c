/* bench_orders.c: the whole fwd-pendulum optimisation with the isolation term (no main). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/objective.h"
#include "vibopt/optimize.h"
#include "bench_orders.h"

#define PENDULUM "problems/fwd-pendulum.problem"
/* the same model with its torque rod a zero-length mount (before it became a link) */
#define PENDULUM_MOUNT "tests/problems/fwd-pendulum-mount.problem"
/* and with its link written out by hand as a body and two plain mounts */
#define PENDULUM_BODY "tests/problems/fwd-pendulum-rod-body.problem"
#define LINK_EVALS 400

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

/* Median seconds of one objective evaluation of the file's design (alternating with its
 * first variable 10 % up, so that no evaluation repeats the last one); -1 on failure. */
static double objective_median(const char *path)
{
    static double t[LINK_EVALS];
    vibopt_problem *p = vibopt_problem_create();
    double med = -1;
    if (!p || vibopt_problem_load(p, path) != VIBOPT_OK) {
        printf("bench_links: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return -1;
    }
    vibopt_objective *o = vibopt_objective_create(p);
    size_t nv = o ? vibopt_objective_nvars(o) : 0;
    double *x = calloc(2 * (nv + 1), sizeof *x);
    if (o && x && nv) {
        memcpy(x, vibopt_objective_initial(o), nv * sizeof *x);
        memcpy(x + nv, x, nv * sizeof *x);
        x[nv] *= 1.1;
        int ok = 1;
        for (size_t i = 0; i < LINK_EVALS && ok; i++) {
            double t0 = orders_now();
            ok = vibopt_objective_run(o, x + (i % 2) * nv) == VIBOPT_OK;
            t[i] = orders_now() - t0;
        }
        for (size_t i = 1; ok && i < LINK_EVALS; i++) /* insertion sort: small */
            for (size_t j = i; j > 0 && t[j - 1] > t[j]; j--) {
                double y = t[j];
                t[j] = t[j - 1];
                t[j - 1] = y;
            }
        if (ok)
            med = t[LINK_EVALS / 2];
        else
            printf("bench_links: %s: %s\n", path, vibopt_objective_errmsg(o));
    }
    free(x);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
    return med;
}

void bench_links(const char *unused)
{
    (void)unused;
    double a = objective_median(PENDULUM), b = objective_median(PENDULUM_BODY);
    double c = objective_median(PENDULUM_MOUNT);
    if (a > 0 && b > 0 && c > 0)
        /* issue 23's target: the link within 1.5x of the model without it (the rod a
         * zero-length mount); the hand-written body and mounts is the same model */
        printf("pendulum objective, rod as a link: %.1f us; as a body and two mounts: %.1f us "
               "(ratio %.2f); as one zero-length mount (6 DOFs fewer): %.1f us (ratio %.2f, "
               "target < 1.5: %s)\n", 1e6 * a, 1e6 * b, a / b, 1e6 * c, a / c,
               a / c < 1.5 ? "met" : "NOT met");
}
