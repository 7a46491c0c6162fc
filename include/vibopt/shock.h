/* vibopt/shock.h: exact transient response to shock pulses, for any viscous damping. */
#ifndef VIBOPT_SHOCK_H
#define VIBOPT_SHOCK_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/assemble.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Peaks of one mount over [0, t_end]. */
typedef struct vibopt_shock_mount_peak {
    double peak_deflection[3];   /* m: max |local deflection| along u, v, w */
    double time_of_peak[3];      /* s */
    double max_deflection[3];    /* m: largest signed deflection (>= 0; jounce side) */
    double time_of_max[3];       /* s */
    double min_deflection[3];    /* m: most negative signed deflection (<= 0; rebound side) */
    double time_of_min[3];       /* s */
    double utilisation[3];       /* peak / min(-rebound, jounce) limit (the shock_deflection
                                  * term's ratio); NaN where the axis has no travel */
    double peak_travel_used[3];  /* max / jounce or min / |rebound|, the larger in size,
                                  * signed (negative: rebound); NaN where the axis has no
                                  * limit */
    int has_travel;              /* 1 when the mount has a travel: entry */
    double peak_force[3];        /* N: largest |law force| over the shock, at the total
                                  * deflection (operating point + dynamic) */
    double total_max[3];         /* m: largest signed total deflection (operating point +
                                  * max_deflection; equal to it without an operating point) */
    double total_min[3];         /* m: most negative total deflection */
} vibopt_shock_mount_peak;

/* Peaks of one body's COG motion over [0, t_end], each axis on its own. */
typedef struct vibopt_shock_body_peak {
    double peak_translation[3];  /* m: max |x|, |y|, |z| */
    double time_of_translation[3];   /* s */
    double peak_rotation[3];     /* rad: max |rx|, |ry|, |rz| */
    double time_of_rotation[3];  /* s */
} vibopt_shock_body_peak;

typedef struct vibopt_shock_result {
    int valid;                   /* 1 once vibopt_shock_run has run for this shock */
    double t_end;                /* s: end of the analysed interval */
    double dt_output;            /* s: step of the CSV time history */
    double step;                 /* s: internal scan step (peaks are refined between) */
    int integrated;              /* 1: integrated in time (nonlinear mounts), 0: exact modal */
    size_t steps;                /* integrated: the integrator's steps (0 for the exact path) */
    double max_utilisation;      /* max over mounts with travel and axes; NaN when none */
    double max_travel_used;      /* max |peak_travel_used| over mounts and axes; NaN when
                                  * none */
    size_t nmounts, nbodies;
    vibopt_shock_mount_peak *mounts;   /* nmounts, in problem order */
    vibopt_shock_body_peak *bodies;    /* nbodies */
} vibopt_shock_result;

/* Shock workspace for p's size and shocks: complex modes, pulse segments and results. Threads:
 * a handle is used by one thread at a time; distinct handles, also over the same problem, may
 * run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_shock vibopt_shock;

/* vibopt_shock_create: allocate everything the shocks of p need (p borrowed; only its
 * sizes and shock definitions are read). NULL when out of memory or p has no bodies (never
 * loaded). */
VIBOPT_API vibopt_shock *vibopt_shock_create(const vibopt_problem *p);

/* vibopt_shock_free: NULL allowed. */
VIBOPT_API void vibopt_shock_free(vibopt_shock *w);

/* vibopt_shock_plan: complex eigen-decomposition of the first-order form of s (M, K, C)
 * and the mount maps of p's current design. Call again whenever the design changes.
 * VIBOPT_ESINGULAR when K is singular, VIBOPT_ENUMERIC when the state matrix is
 * defective (message in vibopt_shock_errmsg). Allocates nothing. */
VIBOPT_API vibopt_status vibopt_shock_plan(vibopt_shock *w, const vibopt_problem *p,
                                           const vibopt_system *s);

/* vibopt_shock_run: peaks of every mount deflection and body DOF under shock
 * shock_index of p, exact to the closed-form modal response (peaks between scan points
 * are located from the exact derivative). Allocates nothing; the optimiser's fast path.
 * When a mount axis has a force-deflection curve (README "Shocks") the shock is
 * integrated in time instead (SUNDIALS CVODE; the first such run allocates the
 * integrator and the stored history); VIBOPT_ENUMERIC, naming the shock, when the
 * integration fails. */
VIBOPT_API vibopt_status vibopt_shock_run(vibopt_shock *w, const vibopt_problem *p,
                                            size_t shock_index);

/* The peaks of shock shock_index from the last vibopt_shock_run for it (owned by w;
 * valid == 0 when it has not run). NULL when the index is out of range. */
VIBOPT_API const vibopt_shock_result *vibopt_shock_get(const vibopt_shock *w,
                                                              size_t shock_index);

/* vibopt_shock_response: the exact response at time t (0 <= t <= t_end) of shock
 * shock_index as last run by vibopt_shock_run (each shock keeps its own): q (n DOFs)
 * and/or d (3 per mount, local u v w, dynamic: from the operating point); either may be
 * NULL. Allocates nothing (the CSV time histories and plots sample it). An integrated
 * shock gives the integrator's dense output at the output steps (dt_output, t_end) and a
 * cubic Hermite interpolation between them. VIBOPT_EARG when that shock has not been run since
 * the last vibopt_shock_plan, and when t is not finite or negative. */
VIBOPT_API vibopt_status vibopt_shock_response(const vibopt_shock *w, size_t shock_index,
                                               double t, double *q, double *d);

/* Last error message (owned by w; "" when none). */
VIBOPT_API const char *vibopt_shock_errmsg(const vibopt_shock *w);

#ifdef __cplusplus
}
#endif

#endif
