/* model/tolerance.h: the tolerance sample (README 'Robust design'): quasi-random
 * perturbations of a problem's mounts and bodies, and the perturbed problems (internal). */
#ifndef VO_TOLERANCE_H
#define VO_TOLERANCE_H

#include <stddef.h>
#include "model/problem_impl.h"

/* Per sample point, VO_TOL_MOUNT doubles per mount, then VO_TOL_BODY per body:
 * mount [dk_u dk_v dk_w (relative), dx dy dz (m), da db dc (rad)],
 * body [dmass (relative), dinertia (relative, scales the tensor), dcog x y z (m)]. */
#define VO_TOL_MOUNT 9
#define VO_TOL_BODY 5

/* n points of width doubles each (zeros where a parameter has no tolerance). */
typedef struct vo_sample {
    size_t n;             /* points */
    size_t width;         /* VO_TOL_MOUNT nmounts + VO_TOL_BODY nbodies */
    size_t dims;          /* toleranced parameters (the sequence's dimension) */
    const char *sequence; /* "sobol", "sobol+mt19937" or "none" (nothing toleranced) */
    double *delta;        /* n x width, row-major */
} vo_sample;

/* vo_sample_make: points skip .. skip + n - 1 of the quasi-random sequence (core/qmc.h)
 * for p's tolerances, seeded with p->robust.seed, rotation block stream, mapped through the normal quantile (the
 * tolerance is 3 sigma; u kept within 6 sigma) or linearly (uniform: the half-width).
 * VIBOPT_ENOMEM when out of memory (s then holds nothing). */
vibopt_status vo_sample_make(const vibopt_problem *p, size_t n, size_t skip, size_t stream,
                             vo_sample *s);
void vo_sample_free(vo_sample *s);

/* Point i of s (width doubles, owned by s). */
const double *vo_sample_point(const vo_sample *s, size_t i);

/* vo_tol_perturb_mounts: apply the mount part of a sample point to nm mounts in place
 * (rates scaled by 1 + dk, coordinates and angles shifted; a link's bushings are its ends:
 * their axes are set along the rod between the shifted ends, then their angles shifted). */
void vo_tol_perturb_mounts(vo_mount *m, size_t nm, const double *point);

/* vo_tol_sample_problem: a view of q (sharing its names, loads and design) with its own
 * bodies, perturbed by the body part of point (NULL: as q; a link's body first placed
 * between its bushings' shifted ends, as the reader places it), robust and tolerances off (so
 * an objective on it is a plain one) and, when frozen, no design variables (its mounts
 * are the design). Free with vo_tol_sample_problem_free. NULL when out of memory. */
vibopt_problem *vo_tol_sample_problem(const vibopt_problem *q, const double *point, int frozen);
void vo_tol_sample_problem_free(vibopt_problem *v);

#endif
