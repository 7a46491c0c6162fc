/* bench_newton.h: nonlinear statics and operating-point evaluations (tests/bench/bench_newton.c). */
#ifndef VO_BENCH_NEWTON_H
#define VO_BENCH_NEWTON_H

/* bench_newton: problem_path's mounts given snubbers (w: gap -1.5 / +3 mm, u and v: +-7 mm,
 * rate 1500 N/mm), then: the nonlinear static per load case warm-started from a converged
 * point and from the neighbouring design's solution; one design evaluation with the
 * weight case as the operating point against today's linear evaluation of the file (the
 * same design sequence), both as single evaluations along a slow walk and as gradients. */
void bench_newton(const char *problem_path);

#endif
