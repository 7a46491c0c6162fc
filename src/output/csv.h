/* output/csv.h: the CSV writer: shock time histories and harmonic sweeps (internal). */
#ifndef VO_OUTPUT_CSV_H
#define VO_OUTPUT_CSV_H

#include "vibopt/results.h"

/* vo_csv_write: every CSV file of run's final design into dir (created when missing):
 * shock-NAME.csv per shock, harmonic-NAME.csv per harmonic case. VIBOPT_EIO (message in
 * err, VO_ERRMSG_MAX bytes) when a file cannot be written; VIBOPT_EARG when a shock or
 * harmonic case has not been run. */
vibopt_status vo_csv_write(const vibopt_run *run, const char *dir, char *err);

/* vo_csv_write_shock: DIR/shock-NAME.csv of shock idx of p (after vibopt_shock_run for
 * it): column t, every body DOF (engine.x ...), every mount's u v w (front-left.u ...),
 * rows every dt_output up to t_end, with t_end itself as the last row. */
vibopt_status vo_csv_write_shock(const vibopt_problem *p, const vibopt_shock *w, size_t idx,
                                 const char *dir, char *err);

/* vo_csv_write_harmonic: DIR/harmonic-NAME.csv of case idx of p (after vibopt_harmonic_run
 * for it): frequency_hz, per DOF amplitude and phase (engine.x.amplitude, engine.x.phase),
 * per mount deflection amplitude (front-left.u ...), transmitted force
 * (front-left.force_u ...) and transmissibility, and the total transmissibility; the
 * transmissibility cells are empty for a case that applies no force (a pure moment). */
vibopt_status vo_csv_write_harmonic(const vibopt_problem *p, const vibopt_harmonic *w,
                                    size_t idx, const char *dir, char *err);

#endif
