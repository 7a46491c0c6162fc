/* bench.c: timings of the analyses the optimiser repeats (make bench; not a test). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "model/problem_impl.h"
#include "solve/harmonic_impl.h"
#include "solve/modal_dynamic.h"
#include "../fixture.h"
#include "bench_optimize.h"
#include "bench_orders.h"
#include "bench_attach.h"
#include "bench_sizes.h"
#include "bench_robust.h"
#include "bench_sensitivity.h"
#include "bench_doe.h"
#include "bench_newton.h"
#include "bench_study.h"
#include "bench_events.h"
#include "bench_ampl.h"

#define SAMPLES 301

/* What every benchmark gets: the problem and its assembled system. */
typedef struct bench_ctx {
    vibopt_problem *p;
    vibopt_system *s;
} bench_ctx;

/* A benchmark: setup (may be NULL) returns a state, run is timed, teardown frees it. */
typedef struct bench_case {
    const char *name;
    const char *budget;   /* the target, for the report */
    void *(*setup)(bench_ctx *c);
    int (*run)(bench_ctx *c, void *state);
    void (*teardown)(void *state);
} bench_case;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* "target < 100 us: met" (or "NOT met") for a median of t seconds against a target "< X us"
 * (us, ms or s); "no target" when there is none. Static text, overwritten by the next call. */
static const char *verdict(const char *target, double t)
{
    static char buf[64];
    double v;
    char unit[3] = "";
    if (!target[0])
        return "no target";
    if (sscanf(target, "< %lf %2s", &v, unit) != 2)
        return target;
    double scale = !strcmp(unit, "us") ? 1e-6 : !strcmp(unit, "ms") ? 1e-3 : 1;
    snprintf(buf, sizeof buf, "target %s: %s", target, t < v * scale ? "met" : "NOT met");
    return buf;
}

/* ---- shock ------------------------------------------------------------------------- */

static void *shock_setup(bench_ctx *c)
{
    if (c->p->nshocks == 0)
        return NULL;
    vibopt_shock *w = vibopt_shock_create(c->p);
    if (w && vibopt_shock_plan(w, c->p, c->s) != VIBOPT_OK) {
        fprintf(stderr, "bench: shock plan: %s\n", vibopt_shock_errmsg(w));
        vibopt_shock_free(w);
        return NULL;
    }
    return w;
}

static int shock_peaks_run(bench_ctx *c, void *st)
{
    return vibopt_shock_run(st, c->p, 0) == VIBOPT_OK;
}

static int shock_plan_peaks_run(bench_ctx *c, void *st)
{
    return vibopt_shock_plan(st, c->p, c->s) == VIBOPT_OK &&
           vibopt_shock_run(st, c->p, 0) == VIBOPT_OK;
}

static void shock_teardown(void *st) { vibopt_shock_free(st); }

/* The same shock with a snubber on every mount axis (gap -5/+5 mm, 4 times the rate beyond
 * it): integrated in time by CVODE (solve/shock_nl.c). */
typedef struct nl_state {
    vibopt_problem *v;
    vibopt_shock *w;
} nl_state;

static void shock_nl_teardown(void *st)
{
    nl_state *s = st;
    if (!s)
        return;
    vibopt_shock_free(s->w);
    vibopt_problem_free(s->v);
    free(s);
}

static void *shock_nl_setup(bench_ctx *c)
{
    nl_state *s = c->p->nshocks ? calloc(1, sizeof *s) : NULL;
    if (!s || !(s->v = vo_problem_view(c->p)) || !(s->w = vibopt_shock_create(s->v)) ||
        vibopt_shock_plan(s->w, s->v, c->s) != VIBOPT_OK) {
        shock_nl_teardown(s);
        return NULL;
    }
    for (size_t m = 0; m < s->v->nmounts; m++) {
        vo_mount *mt = &s->v->mounts[m];
        mt->nonlinear = 1;
        for (int a = 0; a < 3; a++) {
            vo_law *L = &mt->law[a];
            memset(L, 0, sizeof *L);
            L->kind = VO_LAW_SNUBBER;
            L->k_ref = mt->k[a];
            L->gap_lo = -0.005;
            L->gap_hi = 0.005;
            L->rate = 4 * mt->k[a];
        }
    }
    return s;
}

static int shock_nl_run(bench_ctx *c, void *st)
{
    (void)c;
    nl_state *s = st;
    return vibopt_shock_run(s->w, s->v, 0) == VIBOPT_OK &&
           vibopt_shock_get(s->w, 0)->integrated;
}

/* ---- harmonic ------------------------------------------------------------------------ */

static void *harmonic_setup(bench_ctx *c)
{
    return c->p->nharmonics ? vibopt_harmonic_create(c->p) : NULL;
}

static int harmonic_run(bench_ctx *c, void *st)
{
    return vibopt_harmonic_run(st, c->p, c->s, 0) == VIBOPT_OK;
}

static int harmonic_tr_run(bench_ctx *c, void *st)
{
    double peak, f;
    return vo_harmonic_peak_transmissibility(st, c->p, c->s, 0, &peak, &f) == VIBOPT_OK;
}

static void harmonic_teardown(void *st) { vibopt_harmonic_free(st); }

/* ---- dynamic rates: the file's model with a hydromount on the front mounts' w axes and
 * rubber (ratio 1.3, loss factor 0.1) on every other axis ----------------------------------- */

typedef struct dyn_state {
    vibopt_problem *p;
    vibopt_system *s;
    vibopt_modal *modal;
    vo_modal_dyn *md;
    vibopt_harmonic *h;
} dyn_state;

static void dyn_teardown(void *st)
{
    dyn_state *d = st;
    if (!d)
        return;
    vibopt_harmonic_free(d->h);
    vo_modal_dyn_free(d->md);
    vibopt_modal_free(d->modal);
    vibopt_system_free(d->s);
    vibopt_problem_free(d->p);
    free(d);
}

static void *dyn_setup(bench_ctx *c)
{
    dyn_state *d = calloc(1, sizeof *d);
    if (!d || !(d->p = vibopt_problem_copy(c->p))) {
        free(d);
        return NULL;
    }
    for (size_t i = 0; i < d->p->nmounts; i++) {
        vo_mount *m = &d->p->mounts[i];
        m->dynamic = 1;
        m->eta = 0;
        for (int a = 0; a < 3; a++) {
            m->dyn[a].kind = VO_DYN_CONST;
            m->dyn[a].ratio = 1.3;
            m->dyn[a].eta = 0.1;
        }
        if (m->pos[0] > 0)
            vo_dyn_hydro_set(&m->dyn[2], 11, 40 * VO_PI / 180);
    }
    d->s = vibopt_system_create(d->p);
    if (!d->s || vibopt_system_run(d->s, d->p) != VIBOPT_OK ||
        !(d->modal = vibopt_modal_create(d->s)) || !(d->md = vo_modal_dyn_create(d->p, d->s)) ||
        (d->p->nharmonics && !(d->h = vibopt_harmonic_create(d->p)))) {
        dyn_teardown(d);
        return NULL;
    }
    return d;
}

static int dyn_modes_run(bench_ctx *c, void *st)
{
    dyn_state *d = st;
    (void)c;
    return vo_modal_dyn_run(d->md, d->modal, d->p, d->s) == VIBOPT_OK;
}

static int dyn_harmonic_run(bench_ctx *c, void *st)
{
    dyn_state *d = st;
    (void)c;
    return d->h && vo_harmonic_run_nat(d->h, d->p, d->s, 0, vibopt_modal_get(d->modal)->freq_hz) ==
                       VIBOPT_OK;
}

static void *dyn_harmonic_setup(bench_ctx *c)
{
    dyn_state *d = dyn_setup(c);
    if (d && (!d->h || !dyn_modes_run(c, d))) {
        dyn_teardown(d);
        return NULL;
    }
    return d;
}

/* ---- the table: add new cases here ---------------------------------------------------- */

static const bench_case cases[] = {
    {"shock peaks (planned design)", "< 100 us", shock_setup, shock_peaks_run, shock_teardown},
    {"shock plan + peaks (new design)", "", shock_setup, shock_plan_peaks_run, shock_teardown},
    {"shock, snubbers (integrated)", "< 20 ms", shock_nl_setup, shock_nl_run,
     shock_nl_teardown},
    {"harmonic sweep (stored)", "< 300 us", harmonic_setup, harmonic_run, harmonic_teardown},
    {"harmonic peak transmissibility", "< 300 us", harmonic_setup, harmonic_tr_run,
     harmonic_teardown},
    {"modes, dynamic rates (fixed points)", "< 30 us", dyn_setup, dyn_modes_run, dyn_teardown},
    {"harmonic sweep, dynamic rates", "< 300 us", dyn_harmonic_setup, dyn_harmonic_run,
     dyn_teardown},
};

/* Benchmarks that load the problem file themselves (run only when it loaded). */
static void (*const file_cases[])(const char *path) = {bench_optimize, bench_robust, bench_sizes,
                                                       bench_newton, bench_orders, bench_study,
                                                       bench_links, bench_events, bench_attach, bench_ampl,
                                                       bench_sensitivity, bench_doe};

static void run_case(bench_ctx *c, const bench_case *bc)
{
    void *st = bc->setup ? bc->setup(c) : NULL;
    if (bc->setup && !st) {
        printf("%-36s %12s\n", bc->name, "n/a");
        return;
    }
    if (getenv("VIBOPT_BENCH_REPS")) {   /* N untimed runs, for callgrind */
        size_t reps = (size_t)strtoul(getenv("VIBOPT_BENCH_REPS"), NULL, 10);
        for (size_t k = 0; k < reps; k++)
            bc->run(c, st);
        if (bc->teardown)
            bc->teardown(st);
        return;
    }
    if (!bc->run(c, st)) {   /* warm-up, and a check that it works at all */
        printf("%-36s %12s\n", bc->name, "FAILED");
        if (bc->teardown)
            bc->teardown(st);
        return;
    }
    /* batch calls so one sample lasts well above the clock's resolution */
    double t0 = now();
    size_t batch = 1;
    while (now() - t0 < 1e-3 && batch < 100000) {
        bc->run(c, st);
        batch++;
    }
    double samples[SAMPLES];
    for (size_t i = 0; i < SAMPLES; i++) {
        double a = now();
        for (size_t k = 0; k < batch; k++)
            bc->run(c, st);
        samples[i] = (now() - a) / (double)batch;
    }
    qsort(samples, SAMPLES, sizeof samples[0], cmp_double);
    printf("%-36s %9.2f us   (min %.2f; %s)\n", bc->name, 1e6 * samples[SAMPLES / 2],
           1e6 * samples[0], verdict(bc->budget, samples[SAMPLES / 2]));
    if (bc->teardown)
        bc->teardown(st);
}

int main(int argc, char **argv)
{
    bench_ctx c = {NULL, NULL};
    if (getenv("VIBOPT_BENCH_EVALS"))   /* N objective evaluations only, for callgrind */
        return bench_objective_count(argc > 1 ? argv[1] : "",
                                     (size_t)strtoul(getenv("VIBOPT_BENCH_EVALS"), NULL, 10));
    if (getenv("VIBOPT_BENCH_SWEEP")) {   /* the chain-100 sweep only */
        bench_sweep();
        return 0;
    }
    if (getenv("VIBOPT_BENCH_ROBUST")) {   /* the Monte Carlo and robust rows only */
        bench_robust(argc > 1 ? argv[1] : "");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_DOE")) {   /* the 10000-point DOE only */
        bench_doe(argc > 1 ? argv[1] : "");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_STUDY")) {   /* the 10000-variant study's reading only */
        bench_study("");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_SENSITIVITY")) {   /* the sensitivity row only */
        bench_sensitivity(argc > 1 ? argv[1] : "");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_LINKS")) {   /* the link-vs-mount pendulum row only */
        bench_links("");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_AMPL")) {   /* the amplitude-dependent sweep row only */
        bench_ampl(argc > 1 ? argv[1] : "");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_EVENTS")) {   /* the pendulum's drive events only */
        bench_events("");
        return 0;
    }
    if (getenv("VIBOPT_BENCH_CHAIN")) {   /* one generated chain only, for a profiler */
        bench_sizes(argc > 1 ? argv[1] : "");
        return 0;
    }
    c.p = vibopt_problem_create();
    const char *src = argc > 1 ? argv[1] : "(none)";
    if (!c.p || argc < 2 || vibopt_problem_load(c.p, argv[1]) != VIBOPT_OK) {
        if (c.p && argc > 1)
            fprintf(stderr, "bench: %s: %s; using the built-in engine\n", argv[1],
                    vibopt_errmsg(c.p));
        vibopt_problem_free(c.p);
        c.p = fx_engine(1);
        src = "built-in engine (1 body, 4 mounts, as problems/engine.problem)";
    }
    c.s = vibopt_system_create(c.p);
    if (!c.s || vibopt_system_run(c.s, c.p) != VIBOPT_OK) {
        fprintf(stderr, "bench: cannot assemble\n");
        return 1;
    }
    printf("vibopt bench: %s; median of %d samples\n", src, SAMPLES);
    /* VIBOPT_BENCH_ONLY=TEXT: only the table rows whose name contains TEXT, nothing else */
    const char *only = getenv("VIBOPT_BENCH_ONLY");
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (!only || strstr(cases[i].name, only))
            run_case(&c, &cases[i]);
    if (only) {
        vibopt_system_free(c.s);
        vibopt_problem_free(c.p);
        return 0;
    }
    if (argc > 1 && strcmp(src, argv[1]) == 0)
        for (size_t i = 0; i < sizeof file_cases / sizeof file_cases[0]; i++)
            file_cases[i](argv[1]);
    bench_sweep();
    vibopt_system_free(c.s);
    vibopt_problem_free(c.p);
    return 0;
}
