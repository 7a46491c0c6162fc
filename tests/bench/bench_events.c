/* bench_events.c: the pendulum example's drive events and an optimisation held to its
 * tip-in travel (no main). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/analysis.h"
#include "vibopt/optimize.h"
#include "solve/analysis_impl.h"
#include "solve/event.h"
#include "bench_events.h"

#define PENDULUM "problems/fwd-pendulum.problem"
#define EV_SAMPLES 15

static double ev_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int ev_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median time of event name alone, on the system the analysis a planned for its shocks and
 * events (the dynamic-rate view of fwd-pendulum). */
static void time_event(vibopt_analysis *a, const vibopt_problem *p, const char *name,
                       const char *target)
{
    size_t idx = p->nevents;
    for (size_t i = 0; i < p->nevents; i++)
        if (strcmp(p->events[i].name, name) == 0)
            idx = i;
    const vo_slot *sl = &a->slots[a->top];   /* the event's own state's slot */
    for (size_t i = 0; idx < p->nevents && i < a->nslots; i++)
        if (a->slots[i].load == p->events[idx].op)
            sl = &a->slots[i];
    const vibopt_problem *plan = sl->shock_view ? sl->shock_view : sl->lin;
    const vibopt_system *sys = sl->shock_view ? sl->shock_sys : sl->sys;
    char err[1024];
    double t[EV_SAMPLES];
    if (idx == p->nevents || vo_events_plan(a->events, p, sl->load, plan, sys, err) != VIBOPT_OK) {
        printf("event %s: not available\n", name);
        return;
    }
    for (size_t k = 0; k < EV_SAMPLES; k++) {
        double t0 = ev_now();
        if (vo_events_run_one(a->events, sl->lin, plan, a->stat, idx, err) != VIBOPT_OK) {
            printf("event %s: %s\n", name, err);
            return;
        }
        t[k] = ev_now() - t0;
    }
    qsort(t, EV_SAMPLES, sizeof t[0], ev_cmp);
    const vo_event_result *r = vo_events_get(a->events, idx);
    printf("pendulum event %-9s (%.3g s, %zu steps): %8.2f ms   (min %.2f, target %s)\n",
           name, r->t_end, r->steps, 1e3 * t[EV_SAMPLES / 2], 1e3 * t[0], target);
}

/* The optimisation with the travel constraint holding the tip-in as well. */
static void time_optimisation(void)
{
    FILE *f = fopen(PENDULUM, "rb");
    char *text = f ? malloc(1 << 20) : NULL;
    size_t n = text ? fread(text, 1, (1 << 20) - 1, f) : 0;
    if (f)
        fclose(f);
    const char *from = "travel: {loads: [weight, wot-1st, wot-reverse], max: 100%}";
    char *at = text ? (text[n] = '\0', strstr(text, from)) : NULL;
    if (!at) {
        printf("pendulum optimisation with the tip-in: constraint line not found\n");
        free(text);
        return;
    }
    const char *to = "travel: {loads: [weight, wot-1st, wot-reverse], events: [tip-in], "
                     "max: 100%}";
    size_t head = (size_t)(at - text), lt = strlen(to);
    char *mod = malloc(n + lt + 1);
    memcpy(mod, text, head);
    memcpy(mod + head, to, lt);
    strcpy(mod + head + lt, at + strlen(from));
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load_string(p, mod, strlen(mod), PENDULUM) != VIBOPT_OK) {
        printf("pendulum optimisation with the tip-in: %s\n", vibopt_errmsg(p));
    } else {
        vibopt_optimize_cfg cfg = {0};
        cfg.jobs = 2;
        double t0 = ev_now();
        vibopt_optimizer *h = vibopt_optimize_create(p, &cfg);
        vibopt_status st = h ? vibopt_optimize_run(h) : VIBOPT_ENOMEM;
        double t = ev_now() - t0;
        const vibopt_optimize_result *r = h ? vibopt_optimize_get(h) : NULL;
        if (r)
            printf("pendulum optimisation held to its tip-in travel (--jobs 2, %zu runs): "
                   "%.3f s, %zu evaluations, objective %.4g -> %.4g, %s (target < 30 s)\n",
                   r->runs, t, r->evaluations, r->initial.objective, r->final.objective,
                   st == VIBOPT_OK ? "feasible" : vibopt_strerror(st));
        vibopt_optimize_free(h);
    }
    vibopt_problem_free(p);
    free(mod);
    free(text);
}

void bench_events(const char *unused)
{
    (void)unused;
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load(p, PENDULUM) != VIBOPT_OK) {
        printf("bench_events: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return;
    }
    vibopt_analysis *a = vibopt_analysis_create(p);
    if (!a || vibopt_analysis_run(a, p) != VIBOPT_OK) {
        printf("bench_events: %s\n", a ? vibopt_analysis_errmsg(a) : "out of memory");
    } else {
        time_event(a, p, "tip-in", "< 100 ms");
        time_event(a, p, "key-start", "< 300 ms");
    }
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    time_optimisation();
}
