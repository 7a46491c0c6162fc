/* output/results_impl.h: the parts of results.json written by results_responses.c and results_opt.c
 * (internal; only results.c and the tests call them). */
#ifndef VO_OUTPUT_RESULTS_IMPL_H
#define VO_OUTPUT_RESULTS_IMPL_H

#include <stddef.h>
#include "core/json.h"
#include "vibopt/problem.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "vibopt/optimize.h"
#include "vibopt/robust.h"
#include "vibopt/doe.h"
#include "vibopt/correlate.h"

/* vo_results_state_json: key: the name of load case load of p, null for none (VO_NONE):
 * the operating point an analysis ran at (contract 11.1). */
void vo_results_state_json(vo_json *j, const char *key, const vibopt_problem *p, size_t load);

/* One element of the "shock" array for shock shock_index (after vibopt_shock_run):
 * {"name", "operating_point", "csv", "t_end", "mounts": [{"name", "peak_deflection", "time_of_peak",
 * "max_deflection", "time_of_max", "min_deflection", "time_of_min", "utilisation" and
 * "peak_travel_used" (signed, on the side reached; both null where no travel)}], "bodies":
 * [{"name", "peak_translation", "peak_rotation"}]}. */
void vo_results_shock_json(vo_json *j, const vibopt_problem *p, const vibopt_shock *w,
                           size_t shock_index);

/* One element of the "harmonic" array (after vibopt_harmonic_run for idx):
 * {"name", "operating_point", "csv", "peaks": [{"dof", "frequency_hz", "amplitude"}], "mounts": [{"name",
 * "peak_deflection", "frequency_of_peak", "peak_force", "peak_transmissibility"}],
 * "peak_transmissibility", "frequency_of_peak_transmissibility"}. */
void vo_results_harmonic_json(vo_json *j, const vibopt_problem *p, const vibopt_harmonic *w,
                              size_t idx);

/* vo_results_optimize_json: write "optimization": {...} (README, "results.json") as a member of
 * the object j is in: algorithm, evaluations, objective_initial/final, terms (final) and
 * terms_initial, constraints (final; constraints_initial too), variables, stop_reason,
 * interrupted, feasible, seed, starts, runs, tra, history, and "parts" and "continuous"
 * when a catalogue was used. All values SI. feasible: the run's verdict (r->feasible, and
 * after a robust optimisation no fresh yield short). */
void vo_results_optimize_json(vo_json *j, const vibopt_problem *p,
                              const vibopt_optimize_result *r, int feasible);

/* vo_results_robust_json: "robustness": {samples, seed, distribution, sequence, parameters,
 * metrics: [{name, mean, sd, min, max, p01, p99, limit and bound when constrained}],
 * constraints: [{name, yield, and after a robust optimisation yield_fresh, yield_short,
 * deterministic_yield, deterministic_yield_fresh}], optimization (robust optimisation
 * only)} (output/results_robust.c). */
void vo_results_robust_json(vo_json *j, const vibopt_robustness *r);

/* vo_results_doe_json: "doe": {method, points, seed or levels, csv, variables [{name, min,
 * max}], metrics [names], feasible_points, has_objective, best (null or {point, objective,
 * variables, metrics}), main_effects [{variable, bins, counts, metrics [{name, mean}]}]};
 * vo_results_correlation_json: "correlation": {paired_by, pairs [{measured, mode,
 * measured_hz, computed_hz, frequency_error_percent, mac}], mac (rows: measured; null
 * without shapes)} (output/results_doe.c). */
void vo_results_doe_json(vo_json *j, const vibopt_doe_result *r);
void vo_results_correlation_json(vo_json *j, const vibopt_correlation *c);

#endif
