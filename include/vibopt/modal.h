/* vibopt/modal.h: natural frequencies, mode shapes and kinetic energy distribution. */
#ifndef VIBOPT_MODAL_H
#define VIBOPT_MODAL_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/assemble.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Modes of K phi = w^2 M phi, ascending. Matrices are n x n column-major, column r is
 * mode r: entry [r*n + k] is DOF k of mode r. */
typedef struct vibopt_modes {
    int valid;           /* 0 before a solve and after a failed one; 1 after solve_fast
                          * (omega2, freq_hz, phi); 2 after solve or finish (everything) */
    size_t n;
    double *omega2;      /* eigenvalues w^2 (rad/s)^2 */
    double *freq_hz;     /* sqrt(max(w^2,0)) / 2 pi */
    double *phi;         /* mass-normalised: phi^T M phi = I */
    double *shape;       /* scaled so the largest |component| is +1 */
    double *ked;         /* E[k][r] = phi_k (M phi)_k / (phi^T M phi) */
    size_t *dominant;    /* DOF of largest E[k][r] per mode */
    double *decoupling;  /* that largest fraction */
    size_t *cluster;     /* per mode: index of the first mode of its degenerate group
                          * (== r when the mode is not degenerate with a lower one) */
    int any_degenerate;  /* 1 when some frequencies coincide to the tolerance below */
    int dynamic;         /* 1: the modes are at frequency-consistent storage rates (mounts
                          * with dynamic rates); static_rate_hz is then filled */
    double *static_rate_hz; /* n: mode r's frequency on the static rates (Hz) when dynamic;
                             * NaN otherwise */
} vibopt_modes;

/* Relative gap in w^2 below which two modes count as degenerate. */
#define VIBOPT_DEGENERATE_RTOL 1e-6

/* Modal workspace: M's Cholesky factor and LAPACK work sizes, planned once. Threads: a handle
 * is used by one thread at a time; distinct handles, also over the same problem, may run in
 * parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_modal vibopt_modal;

/* vibopt_modal_create: plan for system s (M is factored now; s borrowed). NULL on
 * out-of-memory or when M is not positive definite (the problem reader rejects such
 * inertia, so for a system of a loaded problem NULL means out of memory). */
VIBOPT_API vibopt_modal *vibopt_modal_create(const vibopt_system *s);

/* vibopt_modal_free: NULL allowed. */
VIBOPT_API void vibopt_modal_free(vibopt_modal *w);

/* vibopt_modal_run: eigen-solve s->K with the factored M. Allocates nothing. */
VIBOPT_API vibopt_status vibopt_modal_run(vibopt_modal *w, const vibopt_system *s);

/* The modes of the last solve (owned by w, valid until the next solve; check ->valid). */
VIBOPT_API const vibopt_modes *vibopt_modal_get(const vibopt_modal *w);

/* Last error message (owned by w). */
VIBOPT_API const char *vibopt_modal_errmsg(const vibopt_modal *w);

#ifdef __cplusplus
}
#endif

#endif
