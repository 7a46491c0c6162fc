/* bench_ampl.h: the harmonic sweep with amplitude-dependent rates (tests/bench/bench_ampl.c). */
#ifndef VO_BENCH_AMPL_H
#define VO_BENCH_AMPL_H

/* bench_ampl: the problem file's first harmonic (engine.problem: 300 points) with every axis
 * of every mount at a plain dynamic rate (w: the inertia track ft 11 Hz, zeta 0.3, fn 7 Hz,
 * r 2.2; u, v: ratio 1.3, loss factor 0.1), and the same with each of those axes an
 * amplitude list {0.05 mm: ratio 1.05, loss factor 0.04; 1 mm: the plain form} (contract
 * 10.2: the decoupler open at small amplitude). Prints both sweeps' median time, their ratio
 * (target < 3) and the fixed point's solves per point. */
void bench_ampl(const char *path);

#endif
