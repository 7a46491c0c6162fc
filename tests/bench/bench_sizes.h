/* bench_sizes.h: cost by model size (tests/bench/bench_sizes.c). */
#ifndef VO_BENCH_SIZES_H
#define VO_BENCH_SIZES_H

/* bench_sizes: print one row for problem_path and one for each generated chain of 1, 10
 * and 100 bodies (4 mounts per body): assembly, modal, static, shock (plan + peaks and
 * peaks alone) and harmonic sweep times per call (medians), objective evaluations per
 * second, the whole optimisation's wall time and evaluations, and the peak RSS of the
 * process that ran the row. */
void bench_sizes(const char *problem_path);

/* bench_sweep: wall time of the 100-body chain's harmonic sweep, 100 points on the direct
 * path and 1000 points by complex modal superposition. */
void bench_sweep(void);

#endif
