/* output/results_sensitivity.h: the sensitivity table (contract 12.1) in results.json and
 * sensitivity.csv (output/results_sensitivity.c; internal). */
#ifndef VO_OUTPUT_RESULTS_SENSITIVITY_H
#define VO_OUTPUT_RESULTS_SENSITIVITY_H

#include "core/json.h"
#include "vibopt/sensitivity.h"

/* "sensitivity": {parameters: [...], metrics: [...], derivative: [[...]], elasticity:
 * [[...]]} as a member of the object j is in: one row per metric, one column per
 * parameter, SI; elasticity null where the metric is 0. */
void vo_results_sensitivity_json(vo_json *j, const vibopt_sensitivity_result *r);

/* DIR/sensitivity.csv: a header "metric,value,P.derivative,P.elasticity,..." (P each
 * parameter, in the table's order), then one row per metric: its name, its value and per
 * parameter the derivative and the elasticity (SI, %.9g; an empty elasticity where the
 * metric is 0). */
vibopt_status vo_csv_write_sensitivity(const vibopt_sensitivity_result *r, const char *dir,
                                       char *err);

#endif
