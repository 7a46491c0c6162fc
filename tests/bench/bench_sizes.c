/* bench_sizes.c: how each cost grows with the model: engine.problem and generated chains of
 * 1, 10 and 100 bodies, every analysis per call, objective rate, optimisation, peak memory. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "vibopt.h"
#include "vibopt/harmonic.h"
#include "vibopt/objective.h"
#include "vibopt/optimize.h"
#include "vibopt/shock.h"
#include "model/problem_impl.h"
#include "bench_sizes.h"

#define MIN_SAMPLES 3
#define MAX_SAMPLES 51
#define SECONDS_PER_MEASURE 0.4   /* repeat a measure until this much time (or MAX_SAMPLES) */

static double sz_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int sz_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Everything one row needs, planned once. */
typedef struct sz_ctx {
    vibopt_problem *p;
    vibopt_system *s;
    vibopt_modal *modal;
    vibopt_static *stat;
    vibopt_shock *shock;
    vibopt_harmonic *harm;
} sz_ctx;

typedef int (*sz_fn)(sz_ctx *c);

static int run_assemble(sz_ctx *c) { return vibopt_system_run(c->s, c->p) == VIBOPT_OK; }
static int run_modal(sz_ctx *c) { return vibopt_modal_run(c->modal, c->s) == VIBOPT_OK; }
static int run_static(sz_ctx *c)
{
    return vibopt_static_run(c->stat, c->p, c->s) == VIBOPT_OK;
}
static int run_shock_plan(sz_ctx *c)
{
    return vibopt_shock_plan(c->shock, c->p, c->s) == VIBOPT_OK &&
           vibopt_shock_run(c->shock, c->p, 0) == VIBOPT_OK;
}
static int run_shock_peaks(sz_ctx *c) { return vibopt_shock_run(c->shock, c->p, 0) == VIBOPT_OK; }
static int run_harmonic(sz_ctx *c)
{
    return vibopt_harmonic_run(c->harm, c->p, c->s, 0) == VIBOPT_OK;
}

/* Median seconds per call of fn: calls batched to last >= 1 ms, at least MIN_SAMPLES
 * samples, more until SECONDS_PER_MEASURE; a negative value when fn failed. */
static double sz_median(sz_ctx *c, sz_fn fn)
{
    double t0 = sz_now();
    if (!fn(c))
        return -1;
    double once = sz_now() - t0;
    size_t batch = once > 1e-3 ? 1 : (size_t)(1e-3 / (once > 1e-9 ? once : 1e-9)) + 1;
    double samples[MAX_SAMPLES], start = sz_now();
    size_t n = 0, nmin = once > 1.0 ? 1 : MIN_SAMPLES;   /* slow calls: bench stays short */
    while (n < MAX_SAMPLES && (n < nmin || sz_now() - start < SECONDS_PER_MEASURE)) {
        double a = sz_now();
        for (size_t k = 0; k < batch; k++)
            fn(c);
        samples[n++] = (sz_now() - a) / (double)batch;
    }
    qsort(samples, n, sizeof samples[0], sz_cmp);
    return samples[n / 2];
}

/* Point k of an additive-recurrence sequence inside the variables' bounds. */
static void sz_point(const vibopt_problem *p, size_t k, double *x)
{
    for (size_t i = 0; i < p->design.nvars; i++) {
        const vo_variable *v = &p->design.vars[i];
        double u = (double)k * 0.6180339887498949 * (double)(i + 1);
        u -= (double)(long long)u;
        x[i] = v->min + u * (v->max - v->min);
    }
}

/* Objective evaluations per second (at least 3 and 0.4 s); 0 without a design. */
static double sz_evals_per_second(const vibopt_problem *p)
{
    if (!p->design.present)
        return 0;
    vibopt_objective *o = vibopt_objective_create(p);
    double *x = calloc(p->design.nvars ? p->design.nvars : 1, sizeof *x), rate = 0;
    if (o && x) {
        size_t n = 0;
        double t0 = sz_now();
        while (n < 3 || sz_now() - t0 < SECONDS_PER_MEASURE) {
            sz_point(p, ++n, x);
            vibopt_objective_run(o, x);
        }
        rate = (double)n / (sz_now() - t0);
    }
    free(x);
    vibopt_objective_free(o);
    return rate;
}

static void sz_print_time(double t)
{
    if (t < 0)
        printf(" %10s", "fail");
    else if (t < 1e-3)
        printf(" %8.1f us", 1e6 * t);
    else if (t < 1)
        printf(" %8.2f ms", 1e3 * t);
    else
        printf(" %8.2f  s", t);
}

/* One row of the table for p (taken over): every time per call, then the optimisation. */
static void sz_row(const char *label, vibopt_problem *p)
{
    sz_ctx c = {p, NULL, NULL, NULL, NULL, NULL};
    c.s = vibopt_system_create(p);
    if (!c.s || vibopt_system_run(c.s, p) != VIBOPT_OK) {
        printf("%-10s cannot assemble\n", label);
        vibopt_system_free(c.s);
        return;
    }
    c.modal = vibopt_modal_create(c.s);
    c.stat = vibopt_static_create(p);
    c.shock = p->nshocks ? vibopt_shock_create(p) : NULL;
    c.harm = p->nharmonics ? vibopt_harmonic_create(p) : NULL;
    printf("%-10s %5zu", label, vibopt_problem_dofs(p));
    sz_fn fns[] = {run_assemble, run_modal, run_static, run_shock_plan, run_shock_peaks,
                   run_harmonic};
    static const char *const names[] = {"assemble", "modal", "static", "shock", "peaks",
                                        "harmonic", "objective", "optimize"};
    /* VIBOPT_BENCH_ONLY=name: only that column (for a profiler), e.g. shock */
    const char *only = getenv("VIBOPT_BENCH_ONLY");
    size_t pick = 99;
    for (size_t i = 0; only && i < sizeof names / sizeof names[0]; i++)
        if (strcmp(only, names[i]) == 0)
            pick = i;
    for (size_t i = 0; i < sizeof fns / sizeof fns[0]; i++) {
        int have = (i < 3 && c.modal && c.stat) || (i >= 3 && i < 5 && c.shock) ||
                   (i == 5 && c.harm);
        if (only && i != pick && !(pick == 4 && i == 3))
            have = 0;
        if (!have) {
            printf(" %10s", "n/a");
            continue;
        }
        /* modal and static need the assembled system; so does the shock plan */
        sz_print_time(sz_median(&c, fns[i]));
        fflush(stdout);
    }
    printf(" %10.0f", only && pick != 6 ? 0.0 : sz_evals_per_second(p));
    fflush(stdout);
    vibopt_optimizer *h =
        p->design.present && (!only || pick == 7) ? vibopt_optimize_create(p, NULL) : NULL;
    if (h) {
        double t0 = sz_now();
        (void)vibopt_optimize_run(h);
        double t = sz_now() - t0;
        printf(" %7.2f s/%5zu", t, vibopt_optimize_get(h)->evaluations);
    } else {
        printf(" %15s", "n/a");
    }
    vibopt_optimize_free(h);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf(" %7.1f MB\n", (double)ru.ru_maxrss / 1024.0);
    vibopt_harmonic_free(c.harm);
    vibopt_shock_free(c.shock);
    vibopt_static_free(c.stat);
    vibopt_modal_free(c.modal);
    vibopt_system_free(c.s);
    vibopt_problem_free(p);
}

/* ---- generated chains -------------------------------------------------------------- */

typedef struct sz_buf {
    char *s;
    size_t len, cap;
} sz_buf;

static void sz_add(sz_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sz_add(sz_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (w < 0)
        return;
    if (b->len + (size_t)w + 1 > b->cap) {
        size_t cap = 2 * (b->len + (size_t)w + 1);
        char *ns = realloc(b->s, cap);
        if (!ns)
            return;
        b->s = ns, b->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
    va_end(ap);
    b->len += (size_t)w;
}

/* A stack of nb 40 kg bodies 0.5 m apart, body i on body i-1 by 4 mounts (body 0 on the
 * ground), with the weight case, a 10 g 10 ms half-sine base shock analysed over 100 ms (the
 * default window, 5 periods of the lowest mode, is ~10 s for 100 bodies), a 100-point unbalance
 * sweep on the top body and a design moving the top body's two mount pairs along x. */
static void sz_chain_text(sz_buf *b, size_t nb, size_t max_evaluations, size_t points)
{
    static const double px[4] = {-0.32, 0.28, -0.32, 0.28}, py[4] = {-0.2, -0.2, 0.2, 0.2};
    sz_add(b, "vibopt: 1\nname: chain-%zu\nbodies:\n", nb);
    for (size_t i = 0; i < nb; i++)
        sz_add(b, "  - {name: b%zu, mass: 40 kg, cog: [0, 0, %.3f], inertia: {Ixx: 1.2, "
                  "Iyy: 2.1, Izz: 2.6, Ixy: 0.05}}\n",
               i, 0.5 * (double)i);
    sz_add(b, "mounts:\n");
    for (size_t i = 0; i < nb; i++)
        for (int k = 0; k < 4; k++) {
            sz_add(b, "  - {name: m%zu-%d, body: b%zu, ", i, k, i);
            if (i)
                sz_add(b, "to: b%zu, ", i - 1);
            sz_add(b, "position: [%.3f, %.3f, %.3f], stiffness: [2e5, 2.4e5, 4e5], "
                      "damping: [150, 150, 300]}\n",
                   px[k], py[k], 0.5 * (double)i - 0.25);
        }
    sz_add(b, "loads:\n  - {name: weight, gravity: true}\n"
              "shocks:\n  - {name: bump, pulse: half-sine, peak: 10 g, duration: 10 ms, "
              "direction: z, input: base, t_end: 100 ms}\n"
              "harmonics:\n  - {name: unbalance, body: b%zu, unbalance: 0.002 kg*m, "
              "direction: z, range: [2 Hz, 60 Hz], points: %zu}\n",
           nb - 1, points);
    sz_add(b, "design:\n  variables:\n"
              "    - {name: front-x, mounts: [m%zu-1, m%zu-3], param: position.x, min: 0.2, "
              "max: 0.45}\n"
              "    - {name: rear-x, mounts: [m%zu-0, m%zu-2], param: position.x, min: -0.45, "
              "max: -0.2}\n"
              "  objective:\n    decoupling: {weight: 1}\n"
              "    center_of_stiffness: {weight: 0.2}\n"
              "  optimizer: {algorithm: auto, max_evaluations: %zu, starts: 1, seed: 1}\n",
           nb - 1, nb - 1, nb - 1, nb - 1, max_evaluations);
}

/* Run one row in a child so that its peak memory is its own (no_fork: in this process). */
static void sz_in_child(const char *label, const char *path, size_t nb, int no_fork)
{
    fflush(stdout);
    pid_t pid = no_fork ? 0 : fork();
    if (pid < 0) {
        perror("bench: fork");
        return;
    }
    if (pid == 0) {
        vibopt_problem *p = vibopt_problem_create();
        vibopt_status st;
        if (path) {
            st = vibopt_problem_load(p, path);
        } else {
            sz_buf b = {NULL, 0, 0};
            sz_chain_text(&b, nb, nb >= 100 ? 40 : 400, 100);
            st = b.s ? vibopt_problem_load_string(p, b.s, b.len, "chain.problem")
                     : VIBOPT_ENOMEM;
            free(b.s);
        }
        if (st != VIBOPT_OK) {
            printf("%-10s %s\n", label, vibopt_errmsg(p));
            vibopt_problem_free(p);
            fflush(stdout);
            if (no_fork)
                return;
            _exit(1);
        }
        sz_row(label, p);
        fflush(stdout);
        if (no_fork)
            return;
        _exit(0);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        printf("%-10s failed (%s %d)\n", label, WIFSIGNALED(status) ? "signal" : "status",
               WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
}

/* Wall time of one sweep of the nb-body chain's harmonic with `points` points. */
static double sz_sweep_seconds(size_t nb, size_t points)
{
    sz_buf b = {NULL, 0, 0};
    sz_chain_text(&b, nb, 40, points);
    vibopt_problem *p = vibopt_problem_create();
    double t = -1;
    if (p && b.s && vibopt_problem_load_string(p, b.s, b.len, "chain.problem") == VIBOPT_OK) {
        vibopt_system *s = vibopt_system_create(p);
        vibopt_harmonic *h = vibopt_harmonic_create(p);
        if (s && h && vibopt_system_run(s, p) == VIBOPT_OK) {
            double t0 = sz_now();
            if (vibopt_harmonic_run(h, p, s, 0) == VIBOPT_OK)
                t = sz_now() - t0;
        }
        vibopt_harmonic_free(h);
        vibopt_system_free(s);
    }
    vibopt_problem_free(p);
    free(b.s);
    return t;
}

void bench_sweep(void)
{
    /* below VO_HMODAL_MIN_POINTS the sweep stays direct: the 100-point figure is the
     * direct path's (a 1000-point direct sweep would take about ten times as long) */
    printf("\nharmonic sweep of chain-100 (600 DOFs):");
    fflush(stdout);
    /* VIBOPT_BENCH_SWEEP=modal: the modal superposition's row only (for a profiler) */
    const char *only = getenv("VIBOPT_BENCH_SWEEP");
    if (!only || strcmp(only, "modal") != 0) {
        double td = sz_sweep_seconds(100, 100);
        printf(" direct, 100 points: %.2f s (%.1f ms per point; no target);", td,
               1e3 * td / 100);
        fflush(stdout);
    }
    double tm = sz_sweep_seconds(100, 1000);
    printf(" modal superposition, 1000 points: %.2f s (target < 5 s: %s)\n", tm,
           tm < 5 ? "met" : "NOT met");
}

void bench_sizes(const char *problem_path)
{
    printf("\ncost per call by model size (median; optimisation: wall time / evaluations;"
           " peak RSS of the row's process; no targets: how the cost grows)\n");
    printf("%-10s %5s %11s %11s %11s %11s %11s %11s %10s %15s %10s\n", "model", "DOFs",
           "assemble", "modal", "static", "shock", "shock peaks", "harmonic", "evals/s",
           "optimisation", "peak RSS");
    /* VIBOPT_BENCH_CHAIN=N: only the chain of N bodies, in this process (for a profiler) */
    const char *only = getenv("VIBOPT_BENCH_CHAIN");
    if (only) {
        sz_in_child("chain", NULL, (size_t)strtoul(only, NULL, 10), 1);
        return;
    }
    sz_in_child("engine", problem_path, 0, 0);
    static const size_t sizes[] = {1, 10, 100};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        char label[32];
        snprintf(label, sizeof label, "chain-%zu", sizes[i]);
        sz_in_child(label, NULL, sizes[i], 0);
    }
    printf("(shock: complex modal plan + peaks of a new design; shock peaks: peaks only, "
           "plan reused; harmonic: 100-point sweep, 300 for engine)\n");
}
