/* model/bands.c: the forbidden frequency bands of a problem (engine orders and avoid). */
#include <math.h>
#include "model/problem_impl.h"

static size_t put(vo_band *out, size_t max, size_t n, vo_band b)
{
    if (out && n < max)
        out[n] = b;
    return n + 1;
}

size_t vo_bands(const vibopt_problem *p, vo_band *out, size_t max)
{
    const vo_engine *e = &p->engine;
    size_t n = 0;
    for (size_t i = 0; e->present && i < e->norders; i++) {
        double o = e->orders[i];
        const double *rng[2] = {e->has_idle ? e->idle : NULL, e->has_cruise ? e->cruise : NULL};
        for (int k = 0; k < 2; k++)
            if (rng[k])
                n = put(out, max, n,
                        (vo_band){rng[k][0] * o, rng[k][1] * o, rng[k][0] * o * (1 - e->margin),
                                  rng[k][1] * o * (1 + e->margin), k, o});
    }
    for (size_t i = 0; i < e->navoid; i++) {
        double a = e->avoid[2 * i], b = e->avoid[2 * i + 1];
        n = put(out, max, n, (vo_band){a, b, a, b, 2, 0});
    }
    return n;
}

double vo_band_depth(const vo_band *bands, size_t nbands, double f)
{
    double depth = -1e300;
    for (size_t b = 0; b < nbands; b++)
        depth = fmax(depth, fmin(f - bands[b].flo, bands[b].fhi - f));
    return nbands ? depth : -1e300;
}

int vo_band_containing(const vo_band *bands, size_t nbands, double f, size_t *which)
{
    for (size_t b = 0; b < nbands; b++)
        if (f > bands[b].flo && f < bands[b].fhi) {
            if (which)
                *which = b;
            return 1;
        }
    return 0;
}
