/* output/finite.h: every computed output of a run checked finite before any file is written
 * (internal; issue 21 item 4). */
#ifndef VO_OUTPUT_FINITE_H
#define VO_OUTPUT_FINITE_H

#include <stddef.h>
#include "vibopt/results.h"

/* vo_finite_check_run: walk every result struct the writers read (statics, modes and KED,
 * centres of stiffness, TRA, shocks, harmonic and order sweeps, the optimiser's objective,
 * terms and constraint values, the tolerance Monte Carlo), the shocks' time histories at
 * the CSV's output steps too, and refuse a value that is not
 * finite, except the documented absences (NaN: a centre of stiffness of a singular body, a
 * transmissibility without an applied force, a travel side without a limit, a term the
 * objective does not use). VIBOPT_OK, or VIBOPT_ENUMERIC with "ANALYSIS: WHAT is not
 * finite (...)" in err (len bytes), naming the analysis and, where it can, the input that
 * drives it (VIBOPT_ENOMEM when a shock's row cannot be allocated). Reads only. */
vibopt_status vo_finite_check_run(const vibopt_run *run, char *err, size_t len);

#endif
