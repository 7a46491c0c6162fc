/* model/spec.c: the idle firing frequency, the spec_frequencies and an axis' complex rate
 * at a frequency (contract 10.7). */
#include <math.h>
#include "model/spec.h"

#define SPEC_DEFAULT_HZ 100.0   /* the default's second frequency (contract 10.7) */

int vo_idle_firing_hz(const vibopt_problem *p, double *f)
{
    const vo_engine *e = &p->engine;
    if (!e->present || !e->has_idle || !e->strokes)
        return 0;
    *f = e->idle[0] * (double)e->cylinders * 2.0 / (double)e->strokes;
    return 1;
}

size_t vo_spec_frequencies(const vibopt_problem *p, double out[VO_SPEC_MAX])
{
    if (p->nspec) {
        for (size_t i = 0; i < p->nspec; i++)
            out[i] = p->spec[i];
        return p->nspec;
    }
    double fi;
    size_t n = 0;
    /* an idle firing frequency within 1e-6 of 100 Hz would name the same columns */
    int idle = vo_idle_firing_hz(p, &fi) && fabs(fi - SPEC_DEFAULT_HZ) > 1e-6 * SPEC_DEFAULT_HZ;
    if (idle && fi < SPEC_DEFAULT_HZ)
        out[n++] = fi;
    out[n++] = SPEC_DEFAULT_HZ;
    if (idle && fi > SPEC_DEFAULT_HZ)
        out[n++] = fi;
    return n;
}

void vo_axis_rate_at(const vo_mount *m, int a, double kt, double f, vo_axis_rate *out)
{
    double gr = 1, gi = m->eta;
    if (m->dyn[a].kind != VO_DYN_NONE)
        vo_dyn_g(&m->dyn[a], f, &gr, &gi);
    out->re = kt * gr;
    out->im = kt * gi;
    out->storage = out->re;
    out->mag = hypot(out->re, out->im);
    out->angle = out->mag > 0 ? atan2(out->im, out->re) : NAN;
}
