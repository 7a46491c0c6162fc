/* bench_robust.h: the tolerance Monte Carlo and the robust optimisation (make bench). */
#ifndef VO_BENCH_ROBUST_H
#define VO_BENCH_ROBUST_H

/* bench_robust: load problem_path (problems/engine.problem), give it engine-robust.problem's
 * tolerances and a 64-point sample, and print the wall time of its Monte Carlo and of a
 * robust optimisation (16 starts, the shock term included, 800 robust evaluations). */
void bench_robust(const char *problem_path);

#endif
