/* design/term_transmissibility.c: the transmissibility objective term: the largest peak over
 * the term's harmonics (all by default) of |force passed to ground| / |applied force|, and the
 * frequency of that peak. */
#include <math.h>
#include "design/term_impl.h"

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    (void)m;
    const vo_term *t = &o->p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY];
    double v = 0;
    if (!o->need_harm || !t->enabled)
        return 0;
    for (size_t h = 0; h < o->p->nharmonics; h++)
        if ((t->harmonic == VO_NONE || t->harmonic == h) && o->tpeak[h] > v) {
            v = o->tpeak[h];
            o->res.transmissibility_hz = o->tpeak_hz[h];
        }
    return v;
}

const vo_term_impl vo_term_impl_transmissibility = {
    VO_NEEDS_SWEEP, "the applied force's magnitude", eval};
