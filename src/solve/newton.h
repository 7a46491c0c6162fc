/* solve/newton.h: the nonlinear static equilibrium fint(q) = F of a problem's mounts
 * (contract 6.2) by Newton's method with a backtracking line search on the residual norm,
 * falling back to load stepping when Newton stalls (internal; README 'Static load cases'). */
#ifndef VO_NEWTON_H
#define VO_NEWTON_H

#include <stddef.h>
#include "model/problem_impl.h"

/* Convergence: ||fint(q) - F|| <= VO_NEWTON_TOL * scale, with the load scale
 * scale = max(||F||, the largest mount force magnitude |f_p| at q) (2-norms; N and N m
 * together, as the generalised load vector holds them). */
#define VO_NEWTON_TOL 1e-10
/* Newton steps of one solve (one load step) before it counts as stalled. */
#define VO_NEWTON_MAX_ITER 60

typedef struct vo_newton vo_newton;

/* vo_newton_create: workspace for p's size (nbodies, nmounts); NULL when out of memory.
 * Everything a solve needs is allocated here (the optimiser solves without allocating). */
vo_newton *vo_newton_create(const vibopt_problem *p);
void vo_newton_free(vo_newton *w);

/* vo_newton_solve: the equilibrium fint(q) = F of p's mounts (fint of vo_internal_force).
 * q (6 nbodies) holds the start on entry (zeros, or a warm start) and the equilibrium on
 * return; *iters receives the Newton steps taken (0 when the start already satisfies the
 * criterion). When the full load stalls (no descent of the residual), the load is applied
 * in 4, 16 then 64 equal steps from q = 0. VIBOPT_ENUMERIC when none converges: the
 * reason (residual reached, load scale) is written into msg (len bytes) and q is back at
 * the start; VIBOPT_ESINGULAR when a tangent stiffness is not positive definite. */
vibopt_status vo_newton_solve(vo_newton *w, const vibopt_problem *p, const double *F, double *q,
                              size_t *iters, char *msg, size_t len);

/* vo_newton_set_max_iter: Newton steps allowed per load step (tests: provoke the failure);
 * 0 restores VO_NEWTON_MAX_ITER. */
void vo_newton_set_max_iter(vo_newton *w, size_t max_iter);

#endif
