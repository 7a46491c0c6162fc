/* tests/python/bench_loop.c: the C side of make bench's Python row: N modal+static analyses
 * of a problem in one analysis handle, reading the first frequency and the first mount's
 * static deflection of each, as tests/python/bench_loop.py does through the module.
 * usage: bench_loop FILE.problem N   (prints the seconds of the loop) */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <vibopt.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc != 3)
        return fprintf(stderr, "usage: bench_loop FILE.problem N\n"), 2;
    long n = atol(argv[2]);
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load(p, argv[1]);
    vibopt_analysis *a = st == VIBOPT_OK ? vibopt_analysis_create(p) : NULL;
    if (!a || vibopt_analysis_select(a, VIBOPT_ANALYSIS_MODES | VIBOPT_ANALYSIS_STATIC))
        return fprintf(stderr, "%s\n", vibopt_errmsg(p)), 1;
    double sum = 0, t0 = now();
    for (long i = 0; i < n; i++) {
        if ((st = vibopt_analysis_run(a, p)) != VIBOPT_OK)
            return fprintf(stderr, "%s\n", vibopt_analysis_errmsg(a)), 1;
        const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), 0);
        sum += vibopt_analysis_modes(a)->freq_hz[0] + c->mounts[0].deflection[2];
    }
    double t = now() - t0;
    printf("%.6f %.17g\n", t, sum / (double)n);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    return 0;
}
