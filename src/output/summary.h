/* output/summary.h: parts of the console summary (internal; vibopt_summary_fprint prints them all). */
#ifndef VO_OUTPUT_SUMMARY_H
#define VO_OUTPUT_SUMMARY_H

#include <stdio.h>
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "model/problem_impl.h"

/* vo_summary_shock: a few lines on out: each mount's peak deflection against its travel
 * and the body peaks, for shock idx (nothing before vibopt_shock_run has run for it). */
void vo_summary_shock(FILE *out, const vibopt_problem *p, const vibopt_shock *w, size_t idx);

/* The extreme of a mount's total deflection per axis over a shock, and what belongs to the
 * same instant and side (contract part three, "One reference state per line"). */
typedef struct vo_shock_extreme {
    double deflection[3];  /* m: total_max or total_min, the larger in size, signed */
    double force[3];       /* N: the law force at that deflection (signed like it) */
    double used[3];        /* travel used at that deflection (signed share) */
    int has[3];            /* that side has a limit */
    double other_used[3];  /* the other extreme's share of its own side */
    int other_has[3];
    int fail;              /* some side's share beyond 1 */
} vo_shock_extreme;

/* vo_shock_extreme_get: e for mount m of shock idx (after vibopt_shock_run of w on p). */
void vo_shock_extreme_get(const vibopt_problem *p, const vibopt_shock *w, size_t idx, size_t m,
                          vo_shock_extreme *e);

/* vo_summary_harmonic: a few lines on out: DOF peaks, mount peaks and the peak
 * transmissibility of case idx (nothing before vibopt_harmonic_run has run for it). */
void vo_summary_harmonic(FILE *out, const vibopt_problem *p, const vibopt_harmonic *w,
                         size_t idx);

/* vo_summary_robust: the tolerance Monte Carlo r of p's final design: every metric's mean,
 * sd, 1st and 99th percentile (the modes' decoupling only when constrained), the yield
 * table and, after a robust optimisation, the robust objectives (output/summary_robust.c). */
struct vibopt_robustness;
void vo_summary_robust(FILE *out, const vibopt_problem *p, const struct vibopt_robustness *r);

/* vo_robust_quantity: the quantity a Monte Carlo metric of kind q (VIBOPT_RQ_*) is shown as
 * in the file's units (fractions as percent). */
vo_quantity vo_robust_quantity(int q);

/* vo_optimize_summary: vibopt_optimize_summary of a run: its result line says feasible
 * (the run's verdict: the checks and, after a robust optimisation, the fresh yields) and
 * yield_short (NULL or "": none); with robust (the robust objective's name, "mean + 2 sd";
 * NULL: a deterministic optimisation) the objective line leads with the nominal objective. */
struct vibopt_optimize_result;
void vo_optimize_summary(FILE *out, const vibopt_problem *p,
                         const struct vibopt_optimize_result *r, int feasible,
                         const char *robust, const char *yield_short);

/* vo_opt_nominal_objective: the weighted sum of stage s's (nominal) terms, the objective a
 * deterministic optimisation would give it. */
struct vibopt_opt_stage;
double vo_opt_nominal_objective(const struct vibopt_optimize_result *r,
                                const struct vibopt_opt_stage *s);

/* vo_summary_decimals: how many decimals show quantity q in p's display unit to the
 * resolution of 10^-si_decimals SI units (lengths to 1e-6 m: 3 in mm, 6 in m); >= 0. */
int vo_summary_decimals(const vibopt_problem *p, vo_quantity q, int si_decimals);

/* vo_summary_z: v, or 0 when it would print as -0 (or 0) with that many decimals. */
double vo_summary_z(double v, int decimals);

#endif
