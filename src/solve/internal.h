/* solve/internal.h: the mounts' internal force and tangent stiffness for a DOF vector q
 * (contract 6.2: the kinematics stay linear in q, only the mount laws are not). Shared by
 * the nonlinear statics and the nonlinear shock (internal). */
#ifndef VO_INTERNAL_H
#define VO_INTERNAL_H

#include "model/problem_impl.h"

/* vo_internal_force: fint = sum_p G_p^T f_p(G_p q) (length n = 6 nbodies), the mounts'
 * restoring generalised force, with f_p the per-axis laws at the mounts' current rates.
 * When Kt != NULL it also receives the tangent stiffness d fint / d q (n x n column-major,
 * exactly symmetric); when d != NULL, d (3 nmounts) the local deflections and kt (3
 * nmounts, may be NULL) the axes' tangent rates. With linear laws fint = K q and Kt = K of
 * vibopt_system_run. */
void vo_internal_force(const vibopt_problem *p, const double *q, double *fint, double *Kt,
                       double *d, double *kt);

#endif
