/* solve/shock_pulse.c: a shock's acceleration pulse as piecewise sine or linear segments,
 * shared by the exact modal path and the time integration. */
#include <math.h>
#include <string.h>
#include "solve/shock_impl.h"

void vo_shock_add_seg(vibopt_shock *w, double t0, double t1, int sine, double a0, double a1,
                      double P, double W, double ph)
{
    if (!(t1 > t0) || w->nseg >= w->segcap)
        return;
    vo_seg *s = &w->seg[w->nseg++];
    memset(s, 0, sizeof *s);
    s->t0 = t0;
    s->t1 = t1;
    s->sine = sine;
    s->a0 = a0;
    s->a1 = a1;
    s->P = P;
    s->W = W;
    s->ph = ph;
    s->zero = !sine && a0 == 0 && a1 == 0;
}

/* The pulse as segments over [0, duration]; returns the end of the pulse. */
double vo_shock_pulse_segments(vibopt_shock *w, const vo_shock *sh)
{
    double T = sh->duration, P = sh->peak;
    switch (sh->pulse) {
    case VO_PULSE_HALF_SINE:
        vo_shock_add_seg(w, 0, T, 1, 0, 0, P, VO_PI / T, 0);
        return T;
    case VO_PULSE_RECTANGULAR:
        vo_shock_add_seg(w, 0, T, 0, P, 0, 0, 0, 0);
        return T;
    case VO_PULSE_TRIANGULAR:
        vo_shock_add_seg(w, 0, T / 2, 0, 0, 2 * P / T, 0, 0, 0);
        vo_shock_add_seg(w, T / 2, T, 0, P, -2 * P / T, 0, 0, 0);
        return T;
    case VO_PULSE_SAWTOOTH:
        vo_shock_add_seg(w, 0, T, 0, 0, P / T, 0, 0, 0);
        return T;
    case VO_PULSE_TABLE:
        break;
    }
    /* measured record: zero before the first sample, linear between, zero after */
    size_t nt = sh->ntable;
    if (nt == 0)
        return 0;
    const double *tt = sh->table_t, *aa = sh->table_a;
    if (tt[0] > 0)
        vo_shock_add_seg(w, 0, tt[0], 0, 0, 0, 0, 0, 0);
    for (size_t i = 0; i + 1 < nt; i++) {
        double t0 = tt[i], t1 = tt[i + 1];
        double a0 = aa[i], a1 = (aa[i + 1] - aa[i]) / (t1 - t0);
        if (t1 <= 0)
            continue;
        if (t0 < 0) {   /* clip a record that starts before t = 0 */
            a0 += a1 * (0 - t0);
            t0 = 0;
        }
        vo_shock_add_seg(w, t0, t1, 0, a0, a1, 0, 0, 0);
    }
    return tt[nt - 1] > 0 ? tt[nt - 1] : 0;
}

double vo_shock_seg_accel(const vo_seg *s, double t)
{
    if (s->sine)
        return s->P * sin(s->W * t + s->ph);
    return s->a0 + s->a1 * (t - s->t0);
}

