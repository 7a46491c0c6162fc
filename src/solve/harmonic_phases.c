/* solve/harmonic_phases.c: the small harmonic sweeps' phases, by glibc's vector atan2 where the
 * build has it (the processor's lane count chosen at run time), else one at a time. */
#include "solve/harmonic_work.h"

#if VO_PAIRS

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(VO_HAVE_MVEC)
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

size_t vo_phase_lanes(void)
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
    atan2_by4(y, x, out);   /* unused: vo_phase_lanes says 1 */
}

size_t vo_phase_lanes(void)
{
    return 1;
}
#endif

/* out[i] = arg(x[i] + i y[i]) for cnt values, `lanes` (vo_phase_lanes) at a time; a short last
 * group is padded with its first value. */
void vo_phases(const double *y, const double *x, size_t cnt, size_t lanes, double *out)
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

#else
typedef int vo_harmonic_phases_none;   /* -DVO_NO_PAIRS: carg in solve/harmonic.c */
#endif
