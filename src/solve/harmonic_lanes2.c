/* solve/harmonic_lanes2.c: two grid points of a small harmonic sweep side by side on SSE2's
 * pairs (the lanes' code written once in solve/harmonic_lanes_source.c), and the lanes' plan
 * of the sweep's matrices. */
#include "solve/harmonic_work.h"

#if VO_PAIRS

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* Planned once per sweep: entry e of K, M, Kh and C (Kd, Khd with dynamic rates), each
 * VO_DUP times over, at w->basep + 4 VO_DUP e (the lanes load the first VO_L copies). */
void vo_lanes_plan(vibopt_harmonic *w, const vibopt_system *s)
{
    const double *K = w->dynamic ? w->Kd : s->K, *Kh = w->dynamic ? w->Khd : s->Kh;
    for (size_t e = 0; e < w->n * w->n; e++) {
        const double part[4] = {K[e], s->M[e], Kh[e], s->C[e]};
        for (size_t c = 0; c < 4 * VO_DUP; c++)
            w->basep[4 * VO_DUP * e + c] = part[c / VO_DUP];
    }
}

#define VO_L 2
#define VO_LN(name) vo_lanes2_##name
#include "solve/harmonic_lanes_source.c"

#else
typedef int vo_harmonic_lanes2_none;   /* -DVO_NO_PAIRS: one point at a time */
#endif
