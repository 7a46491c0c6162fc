/* solve/operating.h: the operating point (contract 6.2): the equilibrium of one load case
 * and the problem linearised there, a view whose mounts' rates are the laws' tangent rates
 * at that equilibrium and whose laws are all linear, so that the modes, the centres of
 * stiffness, the TRA, the harmonics and the linear shock run on it unchanged (internal). */
#ifndef VO_OPERATING_H
#define VO_OPERATING_H

#include "model/problem_impl.h"
#include "vibopt/shock.h"

typedef struct vo_operating vo_operating;

/* vo_operating_create: workspace for an operating point of p; NULL when out of memory. p is borrowed only for its sizes. */
vo_operating *vo_operating_create(const vibopt_problem *p);
void vo_operating_free(vo_operating *op);

/* vo_operating_run: solve load case p->operating_point of p (p may be a moved design of the
 * same problem) by Newton's method, from q = 0, or with warm = 1 from the last converged
 * operating point of op, and rebuild the linearised view from p's mounts. VIBOPT_ENUMERIC
 * (or VIBOPT_ESINGULAR) when the equilibrium is not found, the message naming the load case
 * in msg (len bytes). Allocates nothing. */
/* vo_operating_forget: the next warm run starts from q = 0 (see vo_static_forget). */
void vo_operating_forget(vo_operating *op);

vibopt_status vo_operating_run(vo_operating *op, const vibopt_problem *p, int warm, char *msg,
                               size_t len);

/* vo_operating_run_at: vo_operating_run at load case lc of p instead of p->operating_point
 * (contract 11.1). lc VO_NONE is no operating point: q = 0 and a view of p's mounts as
 * written (laws kept, rates at zero deflection, contract 6.2) whose operating_point is
 * VO_NONE. The view's operating_point is lc. */
vibopt_status vo_operating_run_at(vo_operating *op, const vibopt_problem *p, size_t lc,
                                  int warm, char *msg, size_t len);

/* The linearised view of the last successful run (owned by op; its k[] are the tangent
 * rates, every law LINEAR), the equilibrium q_op (6 nbodies) and the Newton steps the run
 * took. */
const vibopt_problem *vo_operating_view(const vo_operating *op);
const double *vo_operating_q(const vo_operating *op);
size_t vo_operating_iterations(const vo_operating *op);
/* The load case of the last run (VO_NONE: none). */
size_t vo_operating_load(const vo_operating *op);

#endif
