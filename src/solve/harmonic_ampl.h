/* solve/harmonic_ampl.h: the harmonic responses of amplitude-dependent rates (contract 10.2,
 * internal). At every grid point each amplitude axis' rate belongs to its own response
 * amplitude |d|: the fixed point A = |d(A)|, from the first entries, to 1e-8 relative. */
#ifndef VO_HARMONIC_AMPL_H
#define VO_HARMONIC_AMPL_H

#include <stddef.h>
#include "vibopt/status.h"

struct vibopt_problem;
typedef struct vo_hampl vo_hampl;

#define VO_HAMPL_TOL 1e-8     /* relative agreement of every amplitude with its |d| */
#define VO_HAMPL_MAXIT 100    /* solves per grid point before it is a numerical failure */

/* One solve at the amplitudes A (one per amplitude axis, m; lnA their logs): the rates of
 * those axes at A, the point solved, d[q] = |local deflection| of axis q (m). */
typedef vibopt_status (*vo_hampl_solve_fn)(void *ctx, const double *A, const double *lnA,
                                           double *d);

/* The Jacobian at the last solve on the m axes S (indices into the amplitude axes):
 * J[i m + j] = d log|d_{S_i}| / d lnA_{S_j} at the amplitudes lnA (an axis with d = 0 a row of
 * zeros). An approximation only slows Newton's steps down: the fixed point's check is the
 * solve's own. */
typedef void (*vo_hampl_jac_fn)(void *ctx, const size_t *S, size_t m, const double *lnA,
                                double *J);

/* vo_hampl_create: the amplitude axes of p (VO_DYN_AMPL, mount-major, u v w) and the
 * iteration's storage; NULL when out of memory or when p has none. */
vo_hampl *vo_hampl_create(const struct vibopt_problem *p);
void vo_hampl_free(vo_hampl *h);
/* vo_hampl_matches: 1 when h (NULL: none) holds exactly p's amplitude axes, their entries
 * and amplitudes (a catalogue part the optimiser gives a mount may bring, change or take
 * away an amplitude list after h was made). */
int vo_hampl_matches(const vo_hampl *h, const struct vibopt_problem *p);
/* vo_hampl_inherit: h takes from's settings (vo_hampl_set_maxit, vo_hampl_set_newton) and
 * totals; either may be NULL (nothing then). */
void vo_hampl_inherit(vo_hampl *h, const vo_hampl *from);

/* vo_hampl_response: axis q's |d| at the last solve (after a converged point: the amplitude
 * its rate belongs to, to the tolerance) */
double vo_hampl_response(const vo_hampl *h, size_t q);

/* the number of amplitude axes and axis q's index 3 mount + axis */
size_t vo_hampl_count(const vo_hampl *h);
size_t vo_hampl_axis(const vo_hampl *h, size_t q);

/* vo_hampl_rate: k_t g(f, A) of amplitude axis q (re, im) at lnA = log A and the frequency
 * of the current vo_hampl_solve, from its entries' rates computed once at the point's start
 * (the solve callback's rates; the interpolation of vo_dyn_ampl_weight in log A). */
void vo_hampl_rate(const vo_hampl *h, size_t q, double lnA, double *re, double *im);

/* vo_hampl_slope: d(k_t g(f, A)) / d(log A) of axis q at lnA (re, im): the slope of the
 * interval vo_hampl_rate interpolates in (the last one at and above the last entry, the
 * first at and below the first; 0 with one entry). */
void vo_hampl_slope(const vo_hampl *h, size_t q, double lnA, double *re, double *im);

/* vo_hampl_set_maxit: at most maxit solves per point (>= 1; VO_HAMPL_MAXIT by default; for
 * the tests of the failure). */
void vo_hampl_set_maxit(vo_hampl *h, int maxit);

/* vo_hampl_solve: the fixed point at frequency f (Hz) of harmonic `name`: solve calls
 * until every amplitude agrees with its axis' |d| (clamped to the entries' range, beyond
 * which the rate holds) to VO_HAMPL_TOL relative; the last call's solution is the answer.
 * Plain first step, then Anderson mixing in log amplitude (see the source's head comment).
 * VIBOPT_ENUMERIC with msg ("the amplitude-dependent rates of harmonic NAME do not
 * converge at F Hz: mount M, axis a: ...") when maxit solves do not converge; solve's own
 * failure is passed on (msg untouched). */
vibopt_status vo_hampl_solve(vo_hampl *h, const struct vibopt_problem *p, const char *name,
                             double f, vo_hampl_solve_fn solve, void *ctx, char *msg,
                             size_t len);

/* The solves from here on as vo_hampl_solve's own (the caller's updates of earlier solves
 * forgotten: the plain iteration after Newton's gives its own bits and messages). */
typedef void (*vo_hampl_reset_fn)(void *ctx);

/* vo_hampl_solve_newton: vo_hampl_solve's fixed point, also from the first entries and to
 * the same check, by Newton's steps with jac's Jacobian (a step after which the residual
 * did not fall halved, at most 3 times running); where that does not converge within 12
 * solves (and maxit), I - J is singular or a solve is VIBOPT_ESINGULAR, reset (NULL: none)
 * and vo_hampl_solve from the first entries (whose messages and failures these are);
 * where that does not converge either, reset and the continuation in the load from zero
 * (the source's head comment; at most 2 maxit more solves; not converging, VIBOPT_ENUMERIC
 * with vo_hampl_solve's message). Nothing is kept from earlier points. With Newton off
 * (vo_hampl_set_newton), vo_hampl_solve alone. */
vibopt_status vo_hampl_solve_newton(vo_hampl *h, const struct vibopt_problem *p,
                                    const char *name, double f, vo_hampl_solve_fn solve,
                                    vo_hampl_jac_fn jac, vo_hampl_reset_fn reset, void *ctx,
                                    char *msg, size_t len);

/* vo_hampl_set_newton: off, vo_hampl_solve_newton is vo_hampl_solve (the plain iteration
 * from the first entries, for the tests); on by default. NULL: nothing. */
void vo_hampl_set_newton(vo_hampl *h, int on);

/* vo_hampl_iterations: solves used at the last point (for the tests and the bench). */
int vo_hampl_iterations(const vo_hampl *h);
/* vo_hampl_totals: solves and grid points since create (0 and 0 for NULL). */
void vo_hampl_totals(const vo_hampl *h, size_t *solves, size_t *points);

#endif
