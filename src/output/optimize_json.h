/* optimize_json.h: the results.json "optimization" object (internal). */
#ifndef VO_OPTIMIZE_JSON_H
#define VO_OPTIMIZE_JSON_H

#include "core/json.h"
#include "vibopt/optimize.h"

/* vo_optimize_json: write "optimization": {...} (spec section 5) as a member of the
 * object j is in: algorithm, evaluations, objective_initial/final, terms (final) and
 * terms_initial, constraints (final; constraints_initial too), variables, stop_reason,
 * interrupted, feasible, time_s, seed, starts, tra, history, and "continuous" when a
 * catalogue was used. All values SI. */
void vo_optimize_json(vo_json *j, const vibopt_problem *p, const vibopt_optimize_result *r);

#endif
