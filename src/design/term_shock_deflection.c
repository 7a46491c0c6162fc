/* design/term_shock_deflection.c: the shock_deflection objective term: the largest peak local
 * deflection / travel over the mount axes and the term's shocks (all by default), from the
 * shock analyses of the evaluation. */
#include <math.h>
#include "design/term_impl.h"

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    (void)m;
    const vo_term *t = &o->p->design.terms[VIBOPT_TERM_SHOCK_DEFLECTION];
    double v = 0;
    if (!o->need_shock || !t->enabled)
        return 0;
    for (size_t s = 0; s < o->p->nshocks; s++) {
        if (t->shock != VO_NONE && t->shock != s)
            continue;
        const double *ratio = o->shock_ratio + 3 * o->nm * s;
        for (size_t i = 0; i < 3 * o->nm; i++)
            v = fmax(v, ratio[i]);
    }
    return v;
}

const vo_term_impl vo_term_impl_shock_deflection = {
    VO_NEEDS_SHOCK, "the mount axis' travel (10 mm without one)", eval};
