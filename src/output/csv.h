/* output/csv.h: the CSV writer: shock time histories and harmonic sweeps (internal). */
#ifndef VO_OUTPUT_CSV_H
#define VO_OUTPUT_CSV_H

#include "vibopt/results.h"

/* vo_csv_write: every CSV file of run's final design into dir (created when missing):
 * shock-NAME.csv per shock, harmonic-NAME.csv per harmonic case, mounts.csv. VIBOPT_EIO (message in
 * err, VO_ERRMSG_MAX bytes) when a file cannot be written; VIBOPT_EARG when a shock or
 * harmonic case has not been run. */
vibopt_status vo_csv_write(const vibopt_run *run, const char *dir, char *err);

/* vo_csv_write_doe: DIR/doe.csv of a design of experiments (output/csv_doe.c): point (1-based),
 * each variable in p's units ("NAME [mm]"), each metric by name (SI), feasible (0/1) and
 * objective (empty without design.objective terms). */
vibopt_status vo_csv_write_doe(const vibopt_problem *p, const vibopt_doe_result *r,
                               const char *dir, char *err);

/* vo_csv_write_shock: DIR/shock-NAME.csv of shock idx of p (after vibopt_shock_run for
 * it): column t, every body DOF (engine.x ...), every mount's u v w (front-left.u ...),
 * every mount's elastic force (front-left.force_u ...: minus the law at the total
 * deflection), rows every dt_output up to t_end, with t_end itself as the last row. */
vibopt_status vo_csv_write_shock(const vibopt_problem *p, const vibopt_shock *w, size_t idx,
                                 const char *dir, char *err);

/* vo_csv_write_harmonic: DIR/harmonic-NAME.csv of case idx of p (after vibopt_harmonic_run
 * for it): frequency_hz, per DOF amplitude and phase (engine.x.amplitude, engine.x.phase),
 * per mount deflection amplitude (front-left.u ...), transmitted force
 * (front-left.force_u ...) and transmissibility, and the total transmissibility; the
 * transmissibility cells are empty for a case that applies no force (a pure moment). */
vibopt_status vo_csv_write_harmonic(const vibopt_problem *p, const vibopt_harmonic *w,
                                    size_t idx, const char *dir, char *err);

/* One mount's specification sheet over every load case and shock of an analysis (README
 * "Output files", mounts.csv; the report's sheet shows the same). */
typedef struct vo_mount_spec {
    double k[3];            /* N/m: the rates as designed (the law's rate at 0) */
    double kt[3];           /* N/m: the law's slope at the operating point (k without one) */
    double peak_force[3];   /* N: largest |force| over the load cases and shocks (0: none) */
    double used_pos[3];     /* largest share of the positive side's travel used, >= 0; NAN
                             * where that side has no limit */
    double used_neg[3];     /* the same on the negative side */
} vo_mount_spec;

/* vo_mount_spec_get: mount m's sheet from analysis a of p (its statics, when valid, and
 * every valid shock: total deflections, law forces). */
void vo_mount_spec_get(const vibopt_problem *p, const vibopt_analysis *a, size_t m,
                       vo_mount_spec *sp);

/* vo_csv_write_mounts: DIR/mounts.csv, one row per mount: name, body, to, position,
 * orientation, rates, tangent rates, preload (mount force) per load case, peak force,
 * the travel limit and the snubber gap of each side (travel_neg_u ... gap_pos_w, empty
 * where there is none), the storage rate and loss angle at each spec frequency
 * (storage_rate_u_25Hz ..., loss_angle_w_100Hz: k* = kt g(f), model/spec.h), travel used on the negative and the positive side (empty where a side has no limit),
 * the compressing side per axis (negative, positive or empty), catalogue part; SI, each
 * header cell names its unit. */
vibopt_status vo_csv_write_mounts(const vibopt_problem *p, const vibopt_analysis *a,
                                  const char *dir, char *err);

/* vo_csv_time_header: the header of a time history (output/csv_time.c): t, every DOF,
 * every mount's deflections u v w, then its forces. */
void vo_csv_time_header(FILE *f, const vibopt_problem *p);

#endif
