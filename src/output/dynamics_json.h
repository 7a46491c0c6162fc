/* dynamics_json.h: results.json fragments of the shock and harmonic analyses (internal). */
#ifndef VO_DYNAMICS_JSON_H
#define VO_DYNAMICS_JSON_H

#include <stddef.h>
#include "core/json.h"
#include "vibopt/problem.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"

/* One element of the "shock" array for shock shock_index (after vibopt_shock_peaks):
 * {"name", "csv", "t_end", "mounts": [{"name", "peak_deflection", "time_of_peak",
 * "utilisation" (null where no travel)}], "bodies": [{"name", "peak_translation",
 * "peak_rotation"}]}. */
void vo_shock_json(vo_json *j, const vibopt_problem *p, const vibopt_shock *w,
                   size_t shock_index);

/* One element of the "harmonic" array (after vibopt_harmonic_run for idx):
 * {"name", "csv", "peaks": [{"dof", "frequency_hz", "amplitude"}], "mounts": [{"name",
 * "peak_deflection", "frequency_of_peak", "peak_force", "peak_transmissibility"}],
 * "peak_transmissibility", "frequency_of_peak_transmissibility"}. */
void vo_harmonic_json(vo_json *j, const vibopt_problem *p, const vibopt_harmonic *w,
                      size_t idx);

#endif
