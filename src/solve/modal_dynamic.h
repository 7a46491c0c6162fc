/* solve/modal_dynamic.h: modes at frequency-consistent storage rates (README 'Dynamic
 * rates'; contract 6.4), for the analysis and the objective (internal). */
#ifndef VO_MODAL_DYNAMIC_H
#define VO_MODAL_DYNAMIC_H

#include "vibopt/modal.h"
#include "model/problem_impl.h"

/* Relative tolerance of each mode's fixed point f_r = r-th eigenfrequency of (K'(f_r), M). */
#define VO_MODAL_DYN_RTOL 1e-10
/* Most iterations one mode may take before it is a numerical failure. */
#define VO_MODAL_DYN_MAXIT 100

/* Most steps one mode may take on the fast path before the reference path takes over. */
#define VO_MODAL_DYN_FAST_MAXIT 25
/* The fast path's margin: a mode certifies only when no other eigenvalue of its A(f_r) lies
 * within this fraction of its own (a near-degenerate pair goes to the reference path). */
#define VO_MODAL_DYN_GAP 1e-4

typedef struct vo_modal_dyn vo_modal_dyn;

/* vo_modal_dyn_create: plan for p's dynamic mount axes and the mass matrix of s (both
 * borrowed; M is factored now). NULL when out of memory or M is not positive definite. */
vo_modal_dyn *vo_modal_dyn_create(const vibopt_problem *p, const vibopt_system *s);

/* vo_modal_dyn_free: NULL allowed. */
void vo_modal_dyn_free(vo_modal_dyn *d);

/* vo_modal_dyn_run: the static-rate modes of s (assembled from p) into w, their frequencies
 * kept in static_rate_hz, then every mode replaced by its own fixed point: mode r (by index
 * in frequency order) at K'(f_r), the stiffness with each dynamic axis at its storage rate
 * k_t Re g(f_r), k_t the rate p holds (contract part three: at an operating point p must
 * be its linearised view, whose rates are the tangents; a p with curves and an operating
 * point is VIBOPT_EARG); shapes, KED and labels from those problems (modes->dynamic = 1).
 * Allocates nothing. VIBOPT_ENUMERIC (message in vo_modal_dyn_errmsg) when an eigen-solve
 * fails or a mode does not converge in VO_MODAL_DYN_MAXIT steps. */
vibopt_status vo_modal_dyn_run(vo_modal_dyn *d, vibopt_modal *w, const vibopt_problem *p,
                               const vibopt_system *s);

/* vo_modal_dyn_set_exact: exact != 0 makes every run take the reference path (each step a
 * full eigen-solve), which the fast path is tested against. */
void vo_modal_dyn_set_exact(vo_modal_dyn *d, int exact);

/* vo_modal_dyn_fallbacks: how many runs since create took the reference path (set_exact,
 * or a mode the fast path did not certify). */
size_t vo_modal_dyn_fallbacks(const vo_modal_dyn *d);

/* Last error message (owned by d). */
const char *vo_modal_dyn_errmsg(const vo_modal_dyn *d);

#endif
