/* fuzz_path.h: the fuzzed path, bytes -> validated problem -> one full analysis (assembly,
 * static, modal, centres of stiffness, shock peaks, harmonic sweeps), shared by the
 * libFuzzer target and the regression replay test (tests/test_fuzz_regressions.c). */
#ifndef VO_FUZZ_PATH_H
#define VO_FUZZ_PATH_H

#include <stddef.h>
#include <stdint.h>
#include "vibopt.h"
#include "model/problem_impl.h"

#define VO_FUZZ_MAX_DOFS 60            /* keeps one input well under a second */
#define VO_FUZZ_MAX_POINTS 500         /* harmonic grid points per case */
#define VO_FUZZ_MAX_SHOCK_WORK 2e8     /* scan steps x modes x outputs: ~1 s under ASan */

/* Estimated work of the shock scans: the step resolves the fastest mode (24 points per
 * period, up to 4x more for overdamped modes), the window is t_end or the pulse plus 5
 * periods of the slowest mode, and each step updates 2n modal states into n + 3 nmounts
 * outputs. A stiff outlier in a long window is legitimately slow (linear in this), so the
 * fuzzer skips such inputs instead of reporting them as hangs. */
static inline double vo_fuzz_shock_work(const vibopt_problem *p, const vibopt_modes *m)
{
    if (m->n == 0)
        return 0;
    double fmin = m->freq_hz[0] > 1e-3 ? m->freq_hz[0] : 1e-3, fmax = m->freq_hz[m->n - 1];
    double work = 0, n = (double)m->n, outputs = n + 3.0 * (double)p->nmounts;
    for (size_t i = 0; i < p->nshocks; i++) {
        double t = p->shocks[i].t_end > 0 ? p->shocks[i].t_end : p->shocks[i].duration + 5 / fmin;
        work += t * fmax * 96.0 * 2.0 * n * outputs;
    }
    return work;
}

/* 1 when the dynamics of p would take the fuzzer too long (see above). */
static inline int vo_fuzz_too_slow(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nharmonics; i++)
        if (p->harmonics[i].points > VO_FUZZ_MAX_POINTS)
            return 1;
    if (p->nshocks == 0)
        return 0;
    int slow = 1;
    vibopt_system *s = vibopt_system_create(p);
    vibopt_modal *m = s && vibopt_system_run(s, p) == VIBOPT_OK ? vibopt_modal_create(s)
                                                                      : NULL;
    if (m && vibopt_modal_run(m, s) == VIBOPT_OK)
        slow = !(vo_fuzz_shock_work(p, vibopt_modal_get(m)) <= VO_FUZZ_MAX_SHOCK_WORK);
    else
        slow = 0;   /* the analysis fails early the same way: cheap */
    vibopt_modal_free(m);
    vibopt_system_free(s);
    return slow;
}

/* LeakSanitizer suppressions of the fuzzer and the replay test: libfyaml 0.7.12 loses the
 * text buffer of a single-quoted scalar with a run of escaped quotes ('''''''''''': 512 B
 * to a few KiB per such scalar, once per load; regression leak-libfyaml-single-quote-
 * escapes reproduces it with libfyaml alone). Not vibopt's memory; remove when libfyaml
 * is upgraded. Other test programs keep full leak checking. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfyaml.so\n"; }

/* Load data as a problem file and run one full analysis of it; returns the load status
 * (the analysis' own status is ignored: only crashes, hangs and leaks matter). */
static inline vibopt_status vo_fuzz_run(const uint8_t *data, size_t size)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p)
        return VIBOPT_ENOMEM;
    vibopt_status st = vibopt_problem_load_string(p, (const char *)data, size, "fuzz.problem");
    if (st == VIBOPT_OK && vibopt_problem_dofs(p) <= VO_FUZZ_MAX_DOFS && !vo_fuzz_too_slow(p)) {
        vibopt_analysis *a = vibopt_analysis_create(p);
        if (a)
            (void)vibopt_analysis_run(a, p);
        vibopt_analysis_free(a);
    }
    vibopt_problem_free(p);
    return st;
}

#endif
