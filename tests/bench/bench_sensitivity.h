/* bench_sensitivity.h: the sensitivity table of engine.problem (contract 12.1; make bench). */
#ifndef VO_BENCH_SENSITIVITY_H
#define VO_BENCH_SENSITIVITY_H

/* bench_sensitivity: load problem_path (problems/engine.problem) and print the median wall
 * time of its sensitivity table (8 design variables, every metric), of one analysis of the
 * design (every analysis, as the outputs report it) and of one objective evaluation, and
 * the ratios (target: table < 10 x one evaluation). */
void bench_sensitivity(const char *problem_path);

#endif
