/* bench_optimize.h: objective and optimiser benchmarks (tests/bench/bench_optimize.c). */
#ifndef VO_BENCH_OPTIMIZE_H
#define VO_BENCH_OPTIMIZE_H

#include <stddef.h>

/* bench_optimize: load problem_path (a problem with a design section, e.g.
 * problems/engine.problem) and print on stdout: objective evaluations per second with the
 * modal and static terms only, the same with the shock term and constraint, gradient
 * evaluations per second, and the wall time of the whole optimisation. */
void bench_optimize(const char *problem_path);

/* bench_objective_count: exactly count modal + static objective evaluations of
 * problem_path's design (shock term and constraints off; kept with VIBOPT_BENCH_WITH_SHOCK set), for an
 * instruction counter
 * (VIBOPT_BENCH_EVALS=N ./build/bench FILE under valgrind --tool=callgrind); prints the sum
 * of the objectives (a check that the work was done). Returns 0 on success. */
int bench_objective_count(const char *problem_path, size_t count);

#endif
