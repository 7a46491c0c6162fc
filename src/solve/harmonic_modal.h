/* solve/harmonic_modal.h: harmonic response by complex modal superposition (internal). */
#ifndef VO_HARMONIC_MODAL_H
#define VO_HARMONIC_MODAL_H

#include <complex.h>
#include <stddef.h>
#include "vibopt/assemble.h"

/* Fewest grid points for which the one eigendecomposition (about 200 n^3 flops for the 2n
 * first-order form) beats a dense complex LU per point (about 8/3 n^3 each, faster per flop). */
#define VO_HMODAL_MIN_POINTS 200

/* Fewest DOFs it is planned for (up to 12 the direct path's in-line LU is cheaper). */
#define VO_HMODAL_MIN_DOFS 13

typedef struct vo_hmodal vo_hmodal;

/* Workspace for n DOFs, LAPACK's workspace included; NULL when out of memory. */
vo_hmodal *vo_hmodal_create(size_t n);
void vo_hmodal_free(vo_hmodal *h);

/* A new sweep over [om0, om1] (rad/s) will follow: the next vo_hmodal_point plans (or
 * reuses the plan of a bitwise equal system) for the load pattern F0 (length n, borrowed
 * until the sweep ends; NULL: every point of the sweep is refused). */
void vo_hmodal_new_sweep(vo_hmodal *h, const double *F0, double om0, double om1);

/* The sweep's points will be asked for in this order: freq_hz (Hz, np of them, borrowed
 * until the sweep ends), so that they can be superposed in blocks (one matrix product for
 * many points). A point asked for out of this order is superposed alone. Call after
 * vo_hmodal_new_sweep, which forgets the points. */
void vo_hmodal_expect(vo_hmodal *h, const double *freq_hz, size_t np);

/* X = scale (K - om^2 M + i om C)^-1 F0 for s's matrices by modal superposition. Returns 1
 * when X was written, 0 when the caller must solve this point directly: s has hysteretic
 * damping (Kh != 0: i Kh is frequency-dependent in the first-order form), K or M is not
 * positive definite, the eigen-solve failed, a mode is near-defective (e.g. near-critical
 * damping), the superposition disagrees with a direct solve at the sweep's first, middle or
 * last frequency (harmonic_modal.c), or om lies within 1e-8 |lambda| of a mode (an undamped
 * resonance, which the direct path judges). After a
 * refusal at planning every point of the sweep is refused at once. Allocates nothing. */
int vo_hmodal_point(vo_hmodal *h, const vibopt_system *s, double om, double scale,
                    double complex *X);

#endif
