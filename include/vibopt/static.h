/* vibopt/static.h: static deflection under the load cases. */
#ifndef VIBOPT_STATIC_H
#define VIBOPT_STATIC_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/assemble.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vibopt_static_body {
    double translation[3];        /* m */
    double rotation[3];           /* rad, about global axes */
    double tilt;                  /* rad: rotation's norm perpendicular to gravity */
    double center_of_rotation[3]; /* cog + (alpha x x) / |alpha|^2; NaN when there is none */
    int has_center_of_rotation;   /* 0 when there is none: alpha = 0, or the point lies
                                   * beyond 1000 L (a pure translation) */
} vibopt_static_body;

typedef struct vibopt_static_mount {
    double deflection[3];         /* local u v w, m */
    double force[3];              /* local, N: minus the law's restoring force f(deflection)
                                   * (-k * deflection for a linear axis) */
    double tangent_stiffness[3];  /* N/m: each axis' law's slope df/dd at the equilibrium
                                   * (k for a linear axis) */
    double travel_used[3];        /* signed share of the travel on the deflected side (README,
                                   * "Travel"): > 0 jounce, < 0 rebound; NaN where the axis
                                   * has no travel limit */
    int has_travel;               /* 1 when the mount has travel limits */
    double moment[3];             /* local a b c, N m: -k_r * (rotation difference of the ends)
                                   * (contract 10.4; 0 without rotational_stiffness) */
} vibopt_static_mount;

typedef struct vibopt_static_case {
    double *q;                    /* n DOFs */
    double *f;                    /* n generalised loads */
    vibopt_static_body *bodies;
    vibopt_static_mount *mounts;
    size_t iterations;            /* Newton steps of the nonlinear equilibrium; 0 when every
                                   * mount is linear (one direct solve) */
} vibopt_static_case;

/* Threads: a handle is used by one thread at a time; distinct handles, also over the same
 * problem, may run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_static vibopt_static;

/* vibopt_static_create: workspace for all of p's load cases; NULL when out of memory or p
 * has no bodies (never loaded). */
VIBOPT_API vibopt_static *vibopt_static_create(const vibopt_problem *p);
VIBOPT_API void vibopt_static_free(vibopt_static *w);

/* vibopt_static_run: every load case of p. With linear mounts s->K is factored once and
 * each case is K q = F; when a mount has a force-deflection curve each case is the
 * nonlinear equilibrium sum_p G_p^T f_p(G_p q) = F, by Newton's method from q = 0 (README,
 * 'Static load cases'; s is then used for its size only). A singular K (the stiffness at
 * zero deflection) gives VIBOPT_ESINGULAR with the free DOFs named in
 * vibopt_static_errmsg; a load case whose equilibrium does not converge VIBOPT_ENUMERIC
 * naming it. */
VIBOPT_API vibopt_status vibopt_static_run(vibopt_static *w, const vibopt_problem *p,
                                             const vibopt_system *s);

/* Result of load case i of the last solve (owned by w). */
VIBOPT_API const vibopt_static_case *vibopt_static_get(const vibopt_static *w, size_t i);
VIBOPT_API const char *vibopt_static_errmsg(const vibopt_static *w);

#ifdef __cplusplus
}
#endif

#endif
