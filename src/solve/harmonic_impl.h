/* solve/harmonic_impl.h: sweeps that reuse known natural frequencies, and the peak
 * transmissibility and ground forces without stored results, for solve/analysis.c and
 * the objective (internal). */
#ifndef VO_HARMONIC_IMPL_H
#define VO_HARMONIC_IMPL_H

#include "vibopt/harmonic.h"
#include "model/problem_impl.h"

/* Peak over case idx's grid of |sum of ground-mount forces| / |applied force| (the
 * `transmissibility` term) and its frequency (Hz, may be NULL). Stores nothing in the
 * case's result; allocates nothing. VIBOPT_EINPUT when the case applies no force;
 * VIBOPT_ESINGULAR at an ill-conditioned grid point, as vibopt_harmonic_run. */
vibopt_status vo_harmonic_peak_transmissibility(vibopt_harmonic *w, const vibopt_problem *p,
                                                const vibopt_system *s, size_t idx,
                                                double *peak, double *freq_hz);

/* vo_harmonic_fits: 1 when w's amplitude-dependent axes (contract 10.2) are those of p as it
 * stands (vo_hampl_fits), so that w can sweep p; a workspace made for another design must be
 * made again for p (a catalogue part may bring or change an amplitude list). */
int vo_harmonic_fits(const vibopt_harmonic *w, const vibopt_problem *p);

/* vo_harmonic_run_nat: vibopt_harmonic_run with the n undamped natural frequencies of s
 * (Hz, ascending, e.g. vibopt_modes.freq_hz of the same K and M; borrowed) given, so the
 * sweep does not solve them again; nat_hz NULL solves them as vibopt_harmonic_run does. */
vibopt_status vo_harmonic_run_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                  const vibopt_system *s, size_t idx, const double *nat_hz);

/* vo_harmonic_peak_transmissibility_nat: vo_harmonic_peak_transmissibility with the
 * natural frequencies given as for vo_harmonic_run_nat (NULL: solved here). */
vibopt_status vo_harmonic_peak_transmissibility_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                                    const vibopt_system *s, size_t idx,
                                                    const double *nat_hz, double *peak,
                                                    double *freq_hz);

/* vo_harmonic_ground_forces_nat: over case idx's grid, rms = sqrt(mean over the points of
 * the sum over ground mounts and axes of |transmitted force|^2) in N (the `isolation` term
 * before its reference) and, when peak != NULL, peak[3 m + a] = the largest |force| of
 * mount m's local axis a (N; 0 for a mount between bodies: the `transmitted_force`
 * constraint). Natural frequencies as for vo_harmonic_run_nat; any load: force, moment or
 * unbalance. rms may be NULL. Stores nothing in the case's result; allocates nothing.
 * VIBOPT_ESINGULAR at an ill-conditioned grid point, as vibopt_harmonic_run. */
vibopt_status vo_harmonic_ground_forces_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                            const vibopt_system *s, size_t idx,
                                            const double *nat_hz, double *rms, double *peak);

/* vo_harmonic_grid: the grid of case h (README 'Harmonics'): points equally spaced over its
 * range (a frequency sweep) or its speed range (an order sweep), merged with the nn natural
 * frequencies nat (Hz, ascending; those inside the range, or whose exciting speed
 * f_n / order is inside the speed range). f gets the frequencies (Hz), speed (order sweeps
 * only, else unused and may be NULL) the engine speeds (rev/s); both hold at least
 * points + nn. nat_out (may be NULL) gets the *nnat natural frequencies on the grid.
 * Returns the number of grid points. */
size_t vo_harmonic_grid(const vo_harmonic *h, const double *nat, size_t nn, double *f,
                        double *speed, size_t *nnat, double *nat_out);

/* The load of case h at a grid point is scale * P + torque * Pc (all parts in phase):
 * vo_harmonic_patterns fills P (the force and moment as given, or the unbalance direction)
 * and Pc (the generalised force of a unit moment about the crank axis; zero without a crank
 * torque), each 6 nbodies long; vo_harmonic_excitation gives the point's scale (A w^2 for an
 * unbalance, 1 otherwise), crank torque (N m, 0 without one) and |applied force| (N; a crank
 * torque adds none) at frequency f (Hz) and engine speed n (rev/s; unused by a frequency
 * sweep). The one definition of a sweep's load, for every solution path. */
void vo_harmonic_patterns(const vibopt_problem *p, const vo_harmonic *h, double *P,
                          double *Pc);
void vo_harmonic_excitation(const vo_harmonic *h, double f, double n, double *scale,
                            double *torque, double *applied);

/* vo_harmonic_both_nat: one sweep of case idx giving what
 * vo_harmonic_peak_transmissibility_nat and vo_harmonic_ground_forces_nat give (bitwise the
 * same numbers: the same points solved the same way), for an objective that needs both:
 * *tr_peak -1 when no point applies a force (else the peak, at *tr_hz), *rms, and peak
 * (3 nmounts, required). Allocates nothing. */
vibopt_status vo_harmonic_both_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                   const vibopt_system *s, size_t idx, const double *nat_hz,
                                   double *tr_peak, double *tr_hz, double *rms, double *peak);

/* Small systems solve grid points side by side where they can (bitwise the numbers of one
 * point at a time): four on a processor with AVX2, else two. vo_harmonic_set_lanes(w, L)
 * takes at most L at a time (1: every point alone; 2: pairs; 4: the default, as many as the
 * processor takes); vo_harmonic_lane_counts gives how many points w solved alone, in pairs
 * and in fours since it was created; vo_harmonic_lanes_here the most points this build takes
 * together on this processor (1, 2 or 4). For tests and the benchmark. */
/* vo_harmonic_set_ampl_maxit: at most maxit solves per grid point for the amplitude fixed
 * point (solve/harmonic_ampl.h; VO_HAMPL_MAXIT by default); no effect without amplitude-
 * dependent rates. For the tests of the failure. */
void vo_harmonic_set_ampl_maxit(vibopt_harmonic *w, int maxit);

/* vo_harmonic_set_ampl_newton: on (the default) every grid point's fixed point from its
 * first entries by Newton's steps (solve/harmonic_ampl.h, vo_hampl_solve_newton), off by the
 * plain iteration from the first entries alone (vo_hampl_solve). For the tests. */
void vo_harmonic_set_ampl_newton(vibopt_harmonic *w, int on);

/* vo_harmonic_ampl_iterations: solves of the last grid point's fixed point (0 without
 * amplitude-dependent rates). For the tests and the benchmark. */
int vo_harmonic_ampl_iterations(const vibopt_harmonic *w);
/* vo_harmonic_ampl_totals: the fixed points' solves and grid points since create. */
void vo_harmonic_ampl_totals(const vibopt_harmonic *w, size_t *solves, size_t *points);

size_t vo_harmonic_lanes_here(void);
void vo_harmonic_set_lanes(vibopt_harmonic *w, size_t lanes);
void vo_harmonic_lane_counts(const vibopt_harmonic *w, size_t counts[3]);

#endif
