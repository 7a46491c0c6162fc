/* design/term_decoupling.c: the decoupling objective term: 1 - the mean over the chosen DOFs
 * (all by default) of each DOF's largest modal energy fraction (0: every DOF in a mode of its
 * own). */
#include <math.h>
#include "design/term_impl.h"

/* vo_best_fraction over n modes (inlined with n = 6, one body, unrolled). */
static inline double best_fraction_n(const double *ked, size_t n, size_t dof)
{
    double best = 0;
#pragma GCC unroll 6
    for (size_t r = 0; r < n; r++)
        if (ked[r * n + dof] > best)
            best = ked[r * n + dof];
    return best;
}

/* Largest energy fraction of DOF k over the modes: E[k][r(k)]. */
double vo_best_fraction(const vibopt_modes *m, size_t dof)
{
    return m->n == 6 ? best_fraction_n(m->ked, 6, dof) : best_fraction_n(m->ked, m->n, dof);
}

double vo_term_decoupling(const vibopt_modes *m, const size_t *dofs, size_t ndofs)
{
    size_t cnt = ndofs ? ndofs : m->n;
    double sum = 0;
    for (size_t i = 0; i < cnt; i++)
        sum += vo_best_fraction(m, ndofs ? dofs[i] : i);
    return cnt ? 1.0 - sum / (double)cnt : 0.0;
}

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    const vo_term *dec = &o->p->design.terms[VIBOPT_TERM_DECOUPLING];
    return vo_term_decoupling(m, dec->dofs, dec->ndofs);
}

const vo_term_impl vo_term_impl_decoupling = {
    VO_NEEDS_MODES, "a DOF alone in its mode (energy fraction 1)", eval};
