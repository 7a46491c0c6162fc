/* vibopt/assemble.h: the mass, stiffness and damping matrices of a problem's design. */
#ifndef VIBOPT_ASSEMBLE_H
#define VIBOPT_ASSEMBLE_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The assembled system, n = 6 * bodies; matrices n x n, column-major, symmetric.
 * M is mass and inertia; K stiffness; C viscous damping; Kh the stiffness of the mounts
 * weighted by their loss factor (sum of eta_p * K_p), so K(1 + i eta) = K + i Kh. Threads:
 * a system is filled by one thread at a time and then read by any number (libvibopt(3),
 * THREAD SAFETY). */
typedef struct vibopt_system {
    size_t n;
    double *M, *K, *C, *Kh;
    struct vibopt_system_maps *maps; /* internal: the mounts' maps of the last run */
} vibopt_system;

/* vibopt_system_create: allocate for p's size (p borrowed); NULL when out of memory or p
 * has no bodies (never loaded). */
VIBOPT_API vibopt_system *vibopt_system_create(const vibopt_problem *p);

/* vibopt_system_free: NULL allowed. */
VIBOPT_API void vibopt_system_free(vibopt_system *s);

/* vibopt_system_run: fill M, K, C, Kh from p's current design. Allocates nothing.
 * VIBOPT_EARG when p is not of s's size; VIBOPT_ENUMERIC when an entry is not finite (which
 * the reader's plausibility limits rule out for a loaded problem). */
VIBOPT_API vibopt_status vibopt_system_run(vibopt_system *s, const vibopt_problem *p);

/* vibopt_center_of_stiffness: the point c of body b minimising
 * || sum_p K_p R(p - c) ||_F over its mounts (README 'What the results mean'). Writes c; returns
 * VIBOPT_ESINGULAR when the body's translational stiffness is singular. */
VIBOPT_API vibopt_status vibopt_center_of_stiffness(const vibopt_problem *p, size_t body,
                                                    double c[3]);

#ifdef __cplusplus
}
#endif

#endif
