/* design/robust.h: the tolerance Monte Carlo of a design (README 'Robust design'), for the
 * run pipeline and the tests (internal). */
#ifndef VO_DESIGN_ROBUST_H
#define VO_DESIGN_ROBUST_H

#include "vibopt/robust.h"
#include "core/parallel.h"
#include "vibopt/objective.h"
#include "model/problem_impl.h"

/* vo_robust_analyse: the Monte Carlo of design q (p: the problem as loaded: its tolerances,
 * robust.samples and robust.seed, design section and isolation reference apply; q has p's
 * bodies, mounts and loads, e.g. p itself or an optimiser's design) on the sample's points in
 * order, spread by ex (NULL: serial). *out is a new result (vibopt_robustness_free).
 * A failing sample point fails the whole (message in msg, VO_ERRMSG_MAX bytes). */
vibopt_status vo_robust_analyse(const vibopt_problem *p, const vibopt_problem *q,
                                const vo_exec *ex, vibopt_robustness **out, char *msg);

/* vo_robust_yields: each constraint check's yield of design q on n points from point skip
 * of stream (vo_sample_make) into yields (r->nyields of them, the checks' order) and the
 * robust objective on them into *objective (may be NULL). */
vibopt_status vo_robust_yields(const vibopt_problem *p, const vibopt_problem *q, size_t n,
                               size_t skip, size_t stream, const vo_exec *ex, double *yields,
                               double *objective, char *msg);

/* vo_robust_compare: after a robust optimisation of p to design fin (r from
 * vo_robust_analyse of fin): the yields on the fresh sample (ten times the points, from
 * point samples on, the generator's second block of shifts) and, when det (the
 * deterministic optimum of the same file) is not NULL, its yields on both samples and its
 * robust objective. */
vibopt_status vo_robust_compare(const vibopt_problem *p, const vibopt_problem *fin,
                                const vibopt_problem *det, int det_feasible, const vo_exec *ex,
                                vibopt_robustness *r, char *msg);

/* vo_robust_short_text: after vo_robust_compare, the constraints whose fresh-sample yield
 * is below robust.yield ("yield short on the fresh sample of 80 (target 90%): bands max
 * 72.5%") into buf ("" when none); returns how many. */
size_t vo_robust_short_text(const vibopt_robustness *r, char *buf, size_t len);

/* vo_robust_deterministic: a deep copy of p without robust: (its optimum is the
 * deterministic one); NULL when out of memory. Free with vibopt_problem_free. */
vibopt_problem *vo_robust_deterministic(const vibopt_problem *p);

/* vo_robust_metric_plan: the metrics of contract 8 (and each check's value, named
 * constraint.NAME[.SUBJECT].BOUND) of designs evaluated by o (created on q), in the
 * robustness block's order, into meta (names, quantities, limits; NULL: count only);
 * returns the count (0 when out of memory with meta). One rule with the Monte Carlo. */
size_t vo_robust_metric_plan(const vibopt_problem *q, const vibopt_objective *o,
                             vibopt_robust_metric *meta);

/* vo_robust_metric_row: the values of those metrics after vibopt_objective_run(o, ..) into
 * vals (the plan's count): the shocks are run again when o's terms ran none. */
vibopt_status vo_robust_metric_row(const vibopt_problem *q, vibopt_objective *o, double *vals,
                                   char *msg);

/* vo_robust_form_text: "mean", "worst", "mean + 2 sd" into buf. */
void vo_robust_form_text(const vo_robust *r, char *buf, size_t len);

#endif
