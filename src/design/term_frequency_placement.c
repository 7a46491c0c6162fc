/* design/term_frequency_placement.c: the frequency_placement objective term: the sum over the
 * modes inside a forbidden band of (depth into the band / the mode's frequency)^2. */
#include <math.h>
#include "design/term_impl.h"

double vo_term_frequency_placement(const vibopt_modes *m, const vo_band *bands, size_t nbands)
{
    double sum = 0;
    for (size_t r = 0; r < m->n; r++) {
        double f = m->freq_hz[r];
        if (!(f > 0))
            continue;
        for (size_t b = 0; b < nbands; b++) {
            double a = bands[b].flo, e = bands[b].fhi;
            if (f > a && f < e) {
                double d = fmin(f - a, e - f) / f;
                sum += d * d;
            }
        }
    }
    return sum;
}

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    return vo_term_frequency_placement(m, o->bands, o->nbands);
}

const vo_term_impl vo_term_impl_frequency_placement = {
    VO_NEEDS_MODES, "each mode's own frequency", eval};
