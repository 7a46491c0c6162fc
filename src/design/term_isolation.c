/* design/term_isolation.c: the isolation objective term: the rms over the term's harmonic's
 * grid of the ground-mount forces (all mounts and axes), per the same for the design as written
 * (1 there). */
#include <math.h>
#include "design/term_impl.h"

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    (void)m;
    return o->p->design.terms[VIBOPT_TERM_ISOLATION].enabled ? o->iso_rms / o->iso_ref : 0;
}

const vo_term_impl vo_term_impl_isolation = {
    VO_NEEDS_GROUND_FORCES, "the rms ground force of the design as written", eval};
