/* solve/static_impl.h: the static workspace's internal controls, for the objective and the
 * operating point (internal). */
#ifndef VO_STATIC_IMPL_H
#define VO_STATIC_IMPL_H

#include "vibopt/static.h"
#include "model/problem_impl.h"

/* vo_static_load_vector: the generalised load F (6 nbodies) of load case L of p. */
void vo_static_load_vector(const vibopt_problem *p, const vo_load *L, double *F);

/* vo_static_set_warm: with on = 1 each nonlinear load case starts Newton from its last
 * converged solution in w (q = 0 until it has one) instead of from q = 0: the optimiser's
 * designs follow each other closely. The default is 0 (every run from q = 0). */
void vo_static_set_warm(vibopt_static *w, int on);

/* vo_static_forget: the next run starts every case from q = 0 again (warm or not), so that a
 * sequence of runs does not depend on what ran before it. */
void vo_static_forget(vibopt_static *w);

/* vo_static_set_max_iter: Newton steps per load step (vo_newton_set_max_iter; tests). */
void vo_static_set_max_iter(vibopt_static *w, size_t max_iter);

#endif
