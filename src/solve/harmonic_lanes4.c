/* solve/harmonic_lanes4.c: four grid points of a small harmonic sweep side by side on AVX2
 * (the lanes' code written once in solve/harmonic_lanes_source.c) under GCC's avx2 target
 * without FMA, so the same IEEE operations; called only where the processor has AVX2
 * (solve/harmonic.c, lanes_here). */
#include "solve/harmonic_work.h"

#if VO_QUAD

#include <immintrin.h>

#pragma GCC push_options
#pragma GCC target("avx2")
#define VO_QUAD_INTRINSICS 1
#define VO_L 4
#define VO_LN(name) vo_lanes4_##name
#include "solve/harmonic_lanes_source.c"
#undef VO_QUAD_INTRINSICS
#pragma GCC pop_options

#else
typedef int vo_harmonic_lanes4_none;   /* no AVX2 lanes in this build */
#endif
