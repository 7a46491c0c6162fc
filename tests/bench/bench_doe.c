/* bench_doe.c: a 10000-point DOE of engine.problem's modal and static metrics on two threads,
 * doe.csv included (issue 25: under 2 s). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "vibopt/doe.h"
#include "model/problem_impl.h"
#include "output/csv.h"
#include "core/fileio.h"
#include "bench_doe.h"

#define DOE_POINTS 10000

static double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void bench_doe(const char *problem_path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, problem_path) != VIBOPT_OK || !p->design.present) {
        printf("bench_doe: %s: %s\n", problem_path, p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return;
    }
    /* modal and static only: the shocks and harmonics, and what uses them, set aside (put
     * back before the problem is freed) */
    size_t nshocks = p->nshocks, nharm = p->nharmonics, ncons = p->design.ncons;
    p->nshocks = p->nharmonics = 0;
    p->design.terms[VIBOPT_TERM_SHOCK_DEFLECTION].enabled = 0;
    p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY].enabled = 0;
    p->design.terms[VIBOPT_TERM_ISOLATION].enabled = 0;
    vo_constraint *keep = malloc((ncons ? ncons : 1) * sizeof *keep);
    size_t nk = 0;
    for (size_t i = 0; keep && i < ncons; i++)
        if (p->design.cons[i].kind != VIBOPT_CONS_SHOCK_DEFLECTION &&
            p->design.cons[i].kind != VIBOPT_CONS_TRANSMITTED_FORCE &&
            p->design.cons[i].kind != VIBOPT_CONS_TRAVEL)
            keep[nk++] = p->design.cons[i];
    vo_constraint *all = p->design.cons;
    p->design.cons = keep;
    p->design.ncons = nk;
    p->doe.present = 1;
    p->doe.method = VO_DOE_LHS;
    p->doe.samples = DOE_POINTS;
    p->doe.seed = 7;
    char dir[] = "/tmp/vibopt-bench-doe-XXXXXX", err[VO_ERRMSG_MAX] = "";
    vibopt_doe *d = keep && mkdtemp(dir) ? vibopt_doe_create(p) : NULL;
    double t0 = bench_now();
    vibopt_status st = d ? vibopt_doe_run(d, 2) : VIBOPT_ENOMEM;
    if (st == VIBOPT_OK)
        st = vo_csv_write_doe(p, vibopt_doe_get(d), dir, err);
    double t = bench_now() - t0;
    if (st == VIBOPT_OK)
        printf("DOE, %d LHS points (modes, static, constraints) --jobs 2, doe.csv: %.3f s "
               "(budget 2 s)\n", DOE_POINTS, t);
    else
        printf("bench_doe: %s\n", d && !err[0] ? vibopt_doe_errmsg(d) : err);
    vibopt_doe_free(d);
    char path[sizeof dir + 16];
    snprintf(path, sizeof path, "%s/doe.csv", dir);
    remove(path);
    remove(dir);
    p->design.cons = all;
    p->design.ncons = ncons;
    p->nshocks = nshocks;
    p->nharmonics = nharm;
    free(keep);
    vibopt_problem_free(p);
}
