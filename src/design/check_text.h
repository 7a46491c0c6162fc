/* design/check_text.h: a constraint check as a person reads it, in the file's units
 * (shared by the optimiser's messages and the console; internal). */
#ifndef VO_CHECK_TEXT_H
#define VO_CHECK_TEXT_H

#include <stddef.h>
#include "vibopt/objective.h"
#include "model/problem_impl.h"

/* vo_check_quantity: the quantity of a check of kind cons: VO_Q_FREQUENCY (frequency,
 * bands: always shown in Hz), VO_Q_LENGTH (static_deflection), VO_Q_ANGLE (tilt) or
 * VO_Q_PERCENT (decoupling, shock_deflection, travel). */
vo_quantity vo_check_quantity(int cons);

/* vo_check_show: an SI check value or limit in its display unit (no -0); vo_check_unit:
 * that unit's symbol ("Hz", "mm", "deg", "%"; static or p's text). */
double vo_check_show(const vibopt_problem *p, int cons, double si);
const char *vo_check_unit(const vibopt_problem *p, int cons);

/* vo_check_label: "static_deflection (weight)", the name and its subject when it has one. */
void vo_check_label(const vibopt_check *c, char *buf, size_t len);

/* vo_check_text: "static_deflection (weight) max: 22.2 mm (limit 8 mm)" into buf. */
void vo_check_text(const vibopt_problem *p, const vibopt_check *c, char *buf, size_t len);

#endif
