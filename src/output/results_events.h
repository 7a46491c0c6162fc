/* output/results_events.h: drive events in results.json and event-NAME.csv (internal). */
#ifndef VO_OUTPUT_RESULTS_EVENTS_H
#define VO_OUTPUT_RESULTS_EVENTS_H

#include "core/json.h"
#include "vibopt/analysis.h"
#include "model/problem_impl.h"

/* vo_results_events_json: "events": [{name, kind (torque | order), start and
 * operating_point (load cases or null), body, csv, duration, output_step, steps, max_travel_used, mounts: [{name,
 * start_deflection, peak_force, time_of_peak_force, peak_travel_used (signed, total
 * deflection; null per axis without a limit on the side reached), time_of_peak_travel_used,
 * max_deflection, time_of_max, min_deflection, time_of_min}], bodies: [{name,
 * peak_translation, time_of_translation, peak_rotation, time_of_rotation}]}], SI; nothing
 * when p has no events (files without events keep their bytes). */
void vo_results_events_json(vo_json *j, const vibopt_problem *p, const vibopt_analysis *a);

/* vo_csv_write_events: DIR/event-NAME.csv per event of p (after the analysis a ran them):
 * t, every DOF's motion from the start equilibrium, every mount axis' total local deflection
 * (MOUNT.u ...) and the force on its first end, -(elastic + damping) (MOUNT.force_u ...),
 * rows every output_step from 0 and at the duration. */
vibopt_status vo_csv_write_events(const vibopt_problem *p, const vibopt_analysis *a,
                                  const char *dir, char *err);

#endif
