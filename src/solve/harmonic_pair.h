/* solve/harmonic_pair.h: grid points of a small sweep solved side by side, each double of
 * the scalar per-point path (assembly, the in-line LU with its load, the certified condition
 * bound, the back substitution, the outputs) one lane of a vector: two points on SSE2's
 * pairs, four on AVX2's vectors where the build and the processor have them (the lanes'
 * code, solve/harmonic_lanes.h, included once per lane count). Included once by
 * solve/harmonic.c after the scalar path, whose names it uses (as solve/harmonic_lu.h, kept
 * apart for length's sake).
 *
 * Why: a 6 x 6 complex LU is a chain of dependent steps (pivot search, two divisions,
 * scaling, update) that leaves most of the core idle, and its arithmetic is scalar;
 * independent points fill both the chain's gaps and the vectors' other lanes. The lanes run
 * exactly the scalar code's IEEE operations on their own numbers (no FMA in either target),
 * so every output is the scalar path's bit for bit. Where the scalar path would branch
 * differently for two of the points (another pivot row, an exact zero multiplier in some
 * lanes only, a zero pivot, a bound that does not clear the threshold so the condition
 * estimate or the resonance error is needed) the lanes give up and the caller tries fewer
 * points, down to one alone, as before. No include guard: included once, on purpose. */

#if VO_PAIRS

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if VO_QUAD || defined(VO_HAVE_MVEC)
#include <immintrin.h>
#endif

/* Phases by glibc's vector math library where the build found it (VO_HAVE_MVEC, the
 * Makefile's probe): the x86-64 vector ABI's four-lane AVX2 variant of atan2 where the
 * processor has AVX2, else its two-lane SSE one; within 2 ulp of atan2 at a fraction of its
 * time (the polynomial's chain of dependent steps serves four values at once). Every phase
 * of a small sweep goes through vo_phases with the workspace's lane count, so a value's
 * phase is the same number whichever path solved its point. */
#if defined(VO_HAVE_MVEC) && defined(__SSE2__)
__m128d _ZGVbN2vv_atan2(__m128d y, __m128d x);
__attribute__((target("avx2"))) __m256d _ZGVdN4vv_atan2(__m256d y, __m256d x);

__attribute__((target("avx2"))) static void atan2_by4(const double *y, const double *x,
                                                      double *out)
{
    _mm256_storeu_pd(out, _ZGVdN4vv_atan2(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
}

static void atan2_by2(const double *y, const double *x, double *out)
{
    _mm_storeu_pd(out, _ZGVbN2vv_atan2(_mm_loadu_pd(y), _mm_loadu_pd(x)));
}

static size_t phase_lanes(void)
{
    return __builtin_cpu_supports("avx2") ? 4 : 2;
}
#else
static void atan2_by4(const double *y, const double *x, double *out)
{
    for (size_t j = 0; j < 4; j++)
        out[j] = atan2(y[j], x[j]);
}

static void atan2_by2(const double *y, const double *x, double *out)
{
    atan2_by4(y, x, out);   /* unused: phase_lanes says 1 */
}

static size_t phase_lanes(void)
{
    return 1;
}
#endif

/* out[i] = arg(x[i] + i y[i]) for cnt values, `lanes` (phase_lanes) at a time; a short last
 * group is padded with its first value. */
static void vo_phases(const double *y, const double *x, size_t cnt, size_t lanes, double *out)
{
    size_t i = 0;
    for (; lanes == 4 && i + 4 <= cnt; i += 4)   /* whole groups in place */
        atan2_by4(y + i, x + i, out + i);
    for (; lanes == 2 && i + 2 <= cnt; i += 2)
        atan2_by2(y + i, x + i, out + i);
    for (; i < cnt; i += lanes) {
        size_t m = cnt - i < lanes ? cnt - i : lanes;
        double yy[4], xx[4], oo[4];
        for (size_t j = 0; j < lanes; j++) {
            yy[j] = y[i + (j < m ? j : 0)];
            xx[j] = x[i + (j < m ? j : 0)];
        }
        if (lanes == 4)
            atan2_by4(yy, xx, oo);
        else if (lanes == 2)
            atan2_by2(yy, xx, oo);
        else
            oo[0] = atan2(yy[0], xx[0]);
        memcpy(out + i, oo, m * sizeof *out);
    }
}

/* Planned once per sweep: entry e of K, M, Kh and C (Kd, Khd with dynamic rates), each
 * VO_DUP times over, at w->basep + 4 VO_DUP e (the lanes load the first VO_L copies). */
static void lanes_plan(vibopt_harmonic *w, const vibopt_system *s)
{
    const double *K = w->dynamic ? w->Kd : s->K, *Kh = w->dynamic ? w->Khd : s->Kh;
    for (size_t e = 0; e < w->n * w->n; e++) {
        const double part[4] = {K[e], s->M[e], Kh[e], s->C[e]};
        for (size_t c = 0; c < 4 * VO_DUP; c++)
            w->basep[4 * VO_DUP * e + c] = part[c / VO_DUP];
    }
}

#define VO_L 2
#define VO_LN(name) lanes2_##name
#include "solve/harmonic_lanes.h"

#if VO_QUAD
#pragma GCC push_options
#pragma GCC target("avx2")
#define VO_QUAD_INTRINSICS 1
#define VO_L 4
#define VO_LN(name) lanes4_##name
#include "solve/harmonic_lanes.h"
#undef VO_QUAD_INTRINSICS
#pragma GCC pop_options
#endif

#endif
