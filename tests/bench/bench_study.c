/* bench_study.c: loading a study of 10000 variants, what `vibopt --check` does (no main). It
 * was quadratic in the variants (each variant copied the whole file, its study included). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "bench_study.h"

#define NVARIANTS 10000

static double study_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The problem text: one body on four mounts, a variant per stiffness of mount m1. */
static char *study_text(size_t n, size_t *len)
{
    size_t cap = 1024 + 96 * n, used = 0;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    used += (size_t)snprintf(s, cap,
                             "vibopt: 1\nname: study-bench\nbodies:\n  - {name: b, mass: 100, "
                             "cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}\nmounts:\n");
    for (int k = 0; k < 4; k++)
        used += (size_t)snprintf(s + used, cap - used,
                                 "  - {name: m%d, body: b, position: [%d.2, %d.2, 0], "
                                 "stiffness: [1e5, 1e5, 2e5]}\n", k, k & 1 ? 1 : -1,
                                 k & 2 ? 1 : -1);
    used += (size_t)snprintf(s + used, cap - used, "study:\n  variants:\n");
    for (size_t i = 0; i < n && used < cap; i++)
        used += (size_t)snprintf(s + used, cap - used,
                                 "    - {name: v%zu, set: {\"mounts[m1].stiffness\": [%zu, 1e5, "
                                 "2e5]}}\n", i, 100000 + i);
    *len = used;
    return s;
}

void bench_study(const char *unused)
{
    (void)unused;
    size_t len = 0;
    char *text = study_text(NVARIANTS, &len);
    vibopt_problem *p = vibopt_problem_create();
    if (!text || !p) {
        printf("bench_study: out of memory\n");
        free(text);
        vibopt_problem_free(p);
        return;
    }
    double t0 = study_now();
    clock_t c0 = clock();
    vibopt_status st = vibopt_problem_load_string(p, text, len, "study-bench.problem");
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC, t = study_now() - t0;
    if (st == VIBOPT_OK)
        printf("study of %d variants read and checked (--check): %.3f s, %.3f s CPU (target "
               "< 5 s)\n", NVARIANTS, t, cpu);
    else
        printf("bench_study: %s\n", vibopt_errmsg(p));
    vibopt_problem_free(p);
    free(text);
}
