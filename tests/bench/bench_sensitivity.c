/* bench_sensitivity.c: the sensitivity table of engine.problem against one evaluation
 * (contract 12.1, issue 25: < 10 x one evaluation). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "vibopt/analysis.h"
#include "vibopt/objective.h"
#include "vibopt/problem.h"
#include "vibopt/sensitivity.h"
#include "bench_sensitivity.h"

#define REPS 15

static double sens_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *t)
{
    qsort(t, REPS, sizeof *t, cmp);
    return t[REPS / 2];
}

void bench_sensitivity(const char *problem_path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, problem_path) != VIBOPT_OK) {
        printf("sensitivity table: %s not loaded\n", problem_path);
        vibopt_problem_free(p);
        return;
    }
    vibopt_analysis *a = vibopt_analysis_create(p);
    vibopt_objective *o = vibopt_objective_create(p);
    vibopt_sensitivity *s = vibopt_sensitivity_create(p, NULL);
    double ts[REPS], ta[REPS], to[REPS];
    int ok = a && o && s;
    for (int i = 0; ok && i < REPS; i++) {
        double t0 = sens_now();
        ok = vibopt_sensitivity_run(s) == VIBOPT_OK;
        double t1 = sens_now();
        ok = ok && vibopt_analysis_run(a, p) == VIBOPT_OK;
        double t2 = sens_now();
        ok = ok && vibopt_objective_run(o, NULL) == VIBOPT_OK;
        double t3 = sens_now();
        ts[i] = t1 - t0;
        ta[i] = t2 - t1;
        to[i] = t3 - t2;
    }
    if (ok) {
        const vibopt_sensitivity_result *r = vibopt_sensitivity_get(s);
        double ms = median(ts), ma = median(ta), mo = median(to);
        printf("sensitivity table (%zu variables x %zu metrics): %.3f ms = %.2f x one analysis "
               "(%.3f ms), %.2f x one objective evaluation (%.3f ms) (target < 10 x)\n",
               r->nparams, r->nmetrics, 1e3 * ms, ms / ma, 1e3 * ma, ms / mo, 1e3 * mo);
    } else {
        printf("sensitivity table: FAILED (%s)\n", s ? vibopt_sensitivity_errmsg(s) : "no memory");
    }
    vibopt_sensitivity_free(s);
    vibopt_objective_free(o);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}
