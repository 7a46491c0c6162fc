/* bench_doe.h: the design of experiments (make bench). */
#ifndef VO_BENCH_DOE_H
#define VO_BENCH_DOE_H

/* bench_doe: load problem_path (problems/engine.problem), keep its modal and static metrics
 * (its shocks, harmonics and the terms and constraints on them set aside), and print the
 * wall time of a 10000-point Latin hypercube on 2 threads, doe.csv written (budget 2 s). */
void bench_doe(const char *problem_path);

#endif
