/* bench_ampl.c: a sweep with amplitude-dependent rates against plain dynamic rates (no main). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/harmonic.h"
#include "model/problem_impl.h"
#include "solve/harmonic_impl.h"
#include "bench_ampl.h"

#define AMPL_REPS 101

static double ampl_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int ampl_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* axis a's plain form into d */
static void plain_form(vo_dyn *d, int a)
{
    if (a == 2) {
        vo_dyn_track_set(d, 11, 0.3, 7, 2.2);
        return;
    }
    d->kind = VO_DYN_CONST;
    d->ratio = 1.3;
    d->eta = 0.1;
}

/* every axis of p's mounts plain, or (ampl) an amplitude list ending in the plain form */
static int set_rates(vibopt_problem *p, int ampl)
{
    for (size_t i = 0; i < p->nmounts; i++) {
        vo_mount *m = &p->mounts[i];
        m->dynamic = 1;
        m->eta = 0;
        for (int a = 0; a < 3; a++) {
            vo_dyn *d = &m->dyn[a];
            if (!ampl) {
                plain_form(d, a);
                continue;
            }
            d->kind = VO_DYN_AMPL;
            d->nampl = 2;
            d->ampl = malloc(2 * sizeof *d->ampl);
            d->entry = calloc(2, sizeof *d->entry);
            if (!d->ampl || !d->entry)
                return 0;
            d->ampl[0] = 0.05e-3;
            d->ampl[1] = 1e-3;
            d->entry[0].kind = VO_DYN_CONST;
            d->entry[0].ratio = 1.05;
            d->entry[0].eta = 0.04;
            plain_form(&d->entry[1], a);
            d->a_modes = d->ampl[0];
            d->a_shock = d->ampl[1];
        }
    }
    return 1;
}

/* the median sweep time (us) of p's first harmonic; -1 when it fails */
static double sweep_us(vibopt_problem *p, double *solves_per_point, size_t lanes)
{
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = s ? vibopt_harmonic_create(p) : NULL;
    if (w)
        vo_harmonic_set_lanes(w, lanes);
    double t[AMPL_REPS], med = -1;
    if (w && vibopt_system_run(s, p) == VIBOPT_OK && vibopt_harmonic_run(w, p, s, 0) == VIBOPT_OK) {
        for (int k = 0; k < AMPL_REPS; k++) {
            double t0 = ampl_now();
            vibopt_harmonic_run(w, p, s, 0);
            t[k] = 1e6 * (ampl_now() - t0);
        }
        qsort(t, AMPL_REPS, sizeof t[0], ampl_cmp);
        med = t[AMPL_REPS / 2];
        size_t so, pt;
        vo_harmonic_ampl_totals(w, &so, &pt);
        *solves_per_point = pt ? (double)so / (double)pt : 0;
    } else if (w) {
        printf("bench_ampl: %s\n", vibopt_harmonic_errmsg(w));
    }
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    return med;
}

void bench_ampl(const char *path)
{
    vibopt_problem *p = vibopt_problem_create(), *q = vibopt_problem_create();
    if (!p || !q || vibopt_problem_load(p, path) != VIBOPT_OK ||
        vibopt_problem_load(q, path) != VIBOPT_OK || !p->nharmonics) {
        printf("bench_ampl: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        vibopt_problem_free(q);
        return;
    }
    double spp = 0, unused = 0;
    if (set_rates(p, 0) && set_rates(q, 1)) {
        double plain = sweep_us(p, &unused, 4), alone = sweep_us(p, &unused, 1);
        double ampl = sweep_us(q, &spp, 4);
        printf("harmonic sweep, amplitude-dependent rates on every axis (%zu points): %.0f us "
               "against %.0f us with plain dynamic rates: %.2fx (target < 3x; %.0f us for the "
               "plain rates a point at a time), %.2f solves a point\n",
               p->harmonics[0].points, ampl, plain, ampl / plain, alone, spp);
    } else {
        printf("bench_ampl: out of memory\n");
    }
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}
