/* fuzz_path.h: the fuzzed path, bytes -> problem -> analysis -> shock peaks -> harmonic
 * sweep, shared by the libFuzzer target and the regression replay test. */
#ifndef VO_FUZZ_PATH_H
#define VO_FUZZ_PATH_H

#include <stddef.h>
#include <stdint.h>
#include "vibopt.h"
#include "vibopt/harmonic.h"
#include "vibopt/shock.h"
#include "problem_impl.h"

#define VO_FUZZ_MAX_DOFS 60      /* keeps one input well under a second */
#define VO_FUZZ_MAX_POINTS 500   /* harmonic grid points per case */

/* Shock peaks of every shock of p on the analysed system s. */
static inline void vo_fuzz_shocks(const vibopt_problem *p, const vibopt_system *s)
{
    if (p->nshocks == 0)
        return;
    vibopt_shock *w = vibopt_shock_create(p);
    if (w && vibopt_shock_plan(w, p, s) == VIBOPT_OK)
        for (size_t i = 0; i < p->nshocks; i++)
            (void)vibopt_shock_peaks(w, p, i);
    vibopt_shock_free(w);
}

/* A short sweep of every harmonic case (skipped when a case has too many points). */
static inline void vo_fuzz_harmonics(const vibopt_problem *p, const vibopt_system *s)
{
    if (p->nharmonics == 0)
        return;
    for (size_t i = 0; i < p->nharmonics; i++)
        if (p->harmonics[i].points > VO_FUZZ_MAX_POINTS)
            return;
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    if (w)
        for (size_t i = 0; i < p->nharmonics; i++)
            (void)vibopt_harmonic_run(w, p, s, i);
    vibopt_harmonic_free(w);
}

/* Load data as a problem file and run one full analysis of it; returns the load status
 * (the analyses' own statuses are ignored: only crashes, hangs and leaks matter). */
static inline vibopt_status vo_fuzz_run(const uint8_t *data, size_t size)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p)
        return VIBOPT_ENOMEM;
    vibopt_status st = vibopt_problem_load_string(p, (const char *)data, size, "fuzz.problem");
    if (st == VIBOPT_OK && vibopt_problem_dofs(p) <= VO_FUZZ_MAX_DOFS) {
        vibopt_analysis *a = vibopt_analysis_create(p);
        if (a && vibopt_analysis_run(a, p) == VIBOPT_OK) {
            vo_fuzz_shocks(p, vibopt_analysis_system(a));
            vo_fuzz_harmonics(p, vibopt_analysis_system(a));
        }
        vibopt_analysis_free(a);
    }
    vibopt_problem_free(p);
    return st;
}

#endif
