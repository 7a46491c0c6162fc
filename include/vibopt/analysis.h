/* vibopt/analysis.h: every analysis a problem asks for, for one design, in one call. */
#ifndef VIBOPT_ANALYSIS_H
#define VIBOPT_ANALYSIS_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/modal.h"
#include "vibopt/static.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "vibopt/tra.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Centre of stiffness of one body. */
typedef struct vibopt_stiffness_centre {
    double position[3];  /* NaN when ok is 0 */
    double distance;     /* |c - cog|; NaN when ok is 0 */
    int ok;              /* 0 when the body's translational stiffness is singular */
} vibopt_stiffness_centre;

/* Threads: a handle is used by one thread at a time; distinct handles, also over the same
 * problem, may run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_analysis vibopt_analysis;

/* vibopt_analysis_create: workspaces for p (borrowed; must outlive the analysis). NULL when
 * out of memory, for a problem without bodies (never loaded), when the system cannot be
 * assembled or M is not positive definite. */
VIBOPT_API vibopt_analysis *vibopt_analysis_create(const vibopt_problem *p);
/* vibopt_analysis_free: releases a and every result it owns; NULL allowed. */
VIBOPT_API void vibopt_analysis_free(vibopt_analysis *a);

/* vibopt_analysis_run: assemble, modes, static load cases, centres of stiffness, shocks
 * and harmonics of p's current design (p may be a moved design of the same problem). */
VIBOPT_API vibopt_status vibopt_analysis_run(vibopt_analysis *a, const vibopt_problem *p);

/* The parts of the last run, all owned by a and valid until its next run or free (check
 * vibopt_analysis_valid for which belong to the last run): the assembled system, the
 * modes, the static workspace (vibopt_static_get(w, i) per load case) and the centre of
 * stiffness of a body (NULL when body is out of range). */
VIBOPT_API const vibopt_system *vibopt_analysis_system(const vibopt_analysis *a);
VIBOPT_API const vibopt_modes *vibopt_analysis_modes(const vibopt_analysis *a);
VIBOPT_API const vibopt_static *vibopt_analysis_static(const vibopt_analysis *a);
VIBOPT_API const vibopt_stiffness_centre *vibopt_analysis_stiffness_centre(const vibopt_analysis *a,
                                                                         size_t body);
/* The message of the last failure (owned by a; "" when none). */
VIBOPT_API const char *vibopt_analysis_errmsg(const vibopt_analysis *a);

/* The torque roll axis of the last run (owned by a); NULL when the problem has no engine
 * block (README, "Torque roll axis"). */
VIBOPT_API const vibopt_tra *vibopt_analysis_tra(const vibopt_analysis *a);

/* Shock peaks (vibopt_shock_get(.., i)) and harmonic sweeps of the last run. */
VIBOPT_API const vibopt_shock *vibopt_analysis_shock(const vibopt_analysis *a);
VIBOPT_API const vibopt_harmonic *vibopt_analysis_harmonic(const vibopt_analysis *a);

/* Warnings of the last run (e.g. a nearly unrestrained DOF); owned by a. */
VIBOPT_API size_t vibopt_analysis_warning_count(const vibopt_analysis *a);
VIBOPT_API const char *vibopt_analysis_warning(const vibopt_analysis *a, size_t i);

/* vibopt_analysis_mount_rate: axis `axis` (0 u, 1 v, 2 w) of mount m at frequency f_hz (>= 0
 * Hz, within a frequency's limits) as mounts.csv's storage_rate_AXIS_FHz and
 * loss_angle_AXIS_FHz and the report's mount sheet give it at the spec_frequencies
 * (contract 10.7): k* = k_t g(f) about the mount's own tangent rate k_t at the operating
 * point (mounts.csv's tangent_AXIS; the attachment left out; an amplitude list at the
 * modes' amplitude: its first entry, or dynamic_amplitude.modes), k_t (1 + i eta) on an
 * axis without a dynamic form; viscous damping is not in it. Writes the storage rate Re k*
 * (N/m) to *storage and the loss angle arg k* (rad; NaN when k* = 0) to *loss_angle.
 * VIBOPT_EARG (message in vibopt_analysis_errmsg) when the last run did not include the
 * shock analysis (it sets the operating point's tangents: vibopt_analysis_valid's
 * VIBOPT_ANALYSIS_SHOCK bit), and for m, axis or f_hz out of range. */
VIBOPT_API vibopt_status vibopt_analysis_mount_rate(const vibopt_analysis *a, size_t m, int axis,
                                                    double f_hz, double *storage,
                                                    double *loss_angle);

/* --- choosing the analyses ------------------------------------------------------------- */

/* The analyses of a run, as bits. The centres of stiffness come with every run. */
enum {
    VIBOPT_ANALYSIS_MODES = 1,     /* natural frequencies, shapes, KED, decoupling */
    VIBOPT_ANALYSIS_STATIC = 2,    /* every load case */
    VIBOPT_ANALYSIS_SHOCK = 4,     /* every shock (needs and implies the modes) */
    VIBOPT_ANALYSIS_HARMONIC = 8,  /* every harmonic sweep (needs and implies the modes) */
    VIBOPT_ANALYSIS_ALL = 15
};

/* vibopt_analysis_select: the analyses later runs compute (bits above; the default, and 0,
 * mean VIBOPT_ANALYSIS_ALL), so e.g. a modal sweep pays for no shock or harmonic. Returns
 * VIBOPT_EARG (message in vibopt_analysis_errmsg) for unknown bits. */
VIBOPT_API vibopt_status vibopt_analysis_select(vibopt_analysis *a, unsigned analyses);

/* vibopt_analysis_valid: the analyses whose results belong to the last run (bits above):
 * 0 before any run and after a failed one, except the analyses that finished before the
 * failure. A getter's result is meaningful only when its bit is set here (the centres of
 * stiffness: when any bit is set). */
VIBOPT_API unsigned vibopt_analysis_valid(const vibopt_analysis *a);

#ifdef __cplusplus
}
#endif

#endif
