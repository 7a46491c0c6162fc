/* vibopt/harmonic.h: steady-state frequency response to unbalance and fixed-amplitude loads. */
#ifndef VIBOPT_HARMONIC_H
#define VIBOPT_HARMONIC_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/assemble.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest amplitude of one DOF over the grid. */
typedef struct vibopt_harmonic_dof_peak {
    double frequency_hz;
    double amplitude;              /* m or rad */
} vibopt_harmonic_dof_peak;

/* Peaks of one mount over the grid. */
typedef struct vibopt_harmonic_mount_peak {
    double peak_deflection[3];     /* m: largest local deflection amplitude on u, v, w */
    double frequency_of_peak[3];   /* Hz */
    double peak_force[3];          /* N: largest |(k(1 + i eta) + i w c) d| per local axis
                                    * (k*(f) in place of k(1 + i eta) with dynamic rates) */
    double frequency_of_force[3];  /* Hz */
    double peak_transmissibility;  /* largest |force vector| / |applied force|; NaN (and its
                                    * frequency) when there is no applied force */
    double frequency_of_transmissibility;
} vibopt_harmonic_mount_peak;

/* One sweep; per-point arrays are row-major with npoints rows. Amplitudes are of the
 * complex response X = |X| e^{i phase} to a load of phase 0. */
typedef struct vibopt_harmonic_result {
    int valid;                     /* 1 once vibopt_harmonic_run has run for this case */
    size_t npoints, n, nmounts;
    double *freq_hz;               /* npoints, ascending */
    double *applied;               /* npoints: |applied force| (N); 0 for a pure moment */
    double *amplitude;             /* npoints x n */
    double *phase;                 /* npoints x n, rad in (-pi, pi] */
    double *deflection;            /* npoints x 3 nmounts: local u v w amplitude, m (with an
                                    * attachment across the pair) */
    double *force;                 /* npoints x 3 nmounts: transmitted force per axis, N */
    double *transmissibility;      /* npoints x nmounts: |mount force| / |applied| */
    double *total_transmissibility;/* npoints: |sum of ground-mount forces| / |applied| */
    size_t nnatural;               /* natural frequencies inside the range (on the grid) */
    double *natural_hz;
    vibopt_harmonic_dof_peak *peaks;          /* n */
    vibopt_harmonic_mount_peak *mounts;       /* nmounts */
    double peak_transmissibility;             /* NaN when there is no applied force */
    double frequency_of_peak_transmissibility; /* NaN likewise */
    int is_order;                  /* 1: an engine-order sweep (grid equally spaced in speed) */
    double order;                  /* its order: freq_hz[i] = order * speed[i]; NaN when
                                    * is_order is 0 */
    double *speed;                 /* npoints: engine speed, rev/s (rpm / 60); an order sweep's
                                    * only (NULL otherwise) */
    double *isolation_db;          /* npoints x 3 nmounts: 20 log10 |1 + kb*(f) / km*(f)| per
                                    * local axis of each mount with an attachment (NaN on the
                                    * others); NULL when no mount has one (contract 10.6) */
    double *own_deflection;        /* npoints x 3 nmounts: the amplitude (m) an amplitude-
                                    * dependent axis' rate belongs to (contract 10.2; the CSV's
                                    * MOUNT.amplitude_u|v|w): the mount's own deflection, with
                                    * an attachment its share of the pair's, |kb* / (km* + kb*)|
                                    * times deflection; NaN on other axes; NULL when no axis
                                    * has an amplitude list */
} vibopt_harmonic_result;

/* Threads: a handle is used by one thread at a time; distinct handles, also over the same
 * problem, may run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_harmonic vibopt_harmonic;

/* vibopt_harmonic_create: workspace and result storage for every harmonic case of p
 * (p borrowed; sizes and point counts are read). NULL when out of memory or p has no
 * bodies (never loaded). */
VIBOPT_API vibopt_harmonic *vibopt_harmonic_create(const vibopt_problem *p);

/* vibopt_harmonic_free: NULL allowed. */
VIBOPT_API void vibopt_harmonic_free(vibopt_harmonic *w);

/* vibopt_harmonic_run: sweep case idx of p on system s: solve
 * (K + i Kh - w^2 M + i w C) X = F(w) at every grid point (points equally spaced plus the
 * undamped natural frequencies inside the range), storing all per-point results and
 * peaks. Allocates nothing. VIBOPT_ESINGULAR when the dynamic stiffness at a grid point
 * has a reciprocal condition number (1-norm estimate) below 1e-12: an undamped resonance on
 * the grid, which holds every natural frequency in the range, so any mode that no damping
 * or loss factor reaches; the message (vibopt_harmonic_errmsg) names the frequency, the
 * mode and its mostly-moving DOF, and the case's result stays invalid. */
VIBOPT_API vibopt_status vibopt_harmonic_run(vibopt_harmonic *w, const vibopt_problem *p,
                                             const vibopt_system *s, size_t idx);

/* Result of case idx (owned by w; valid == 0 before it has run); NULL when out of range. */
VIBOPT_API const vibopt_harmonic_result *vibopt_harmonic_get(const vibopt_harmonic *w,
                                                                    size_t idx);

/* Last error message (owned by w; "" when none). */
VIBOPT_API const char *vibopt_harmonic_errmsg(const vibopt_harmonic *w);

#ifdef __cplusplus
}
#endif

#endif
