/* bench_optimize.h: objective and optimiser benchmarks (tests/bench/bench_optimize.c). */
#ifndef VO_BENCH_OPTIMIZE_H
#define VO_BENCH_OPTIMIZE_H

/* bench_optimize: load problem_path (a problem with a design section, e.g.
 * problems/engine.problem) and print on stdout: objective evaluations per second with the
 * modal and static terms only, the same with the shock term and constraint, gradient
 * evaluations per second, and the wall time of the whole optimisation. */
void bench_optimize(const char *problem_path);

#endif
