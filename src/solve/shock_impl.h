/* solve/shock_impl.h: the shock workspace's insides, shared by the exact modal path
 * (shock.c), the pulse segments (shock_pulse.c), the operating point and laws (shock_op.c)
 * and the time integration of nonlinear mounts (shock_nl.c) (internal). */
#ifndef VO_SHOCK_IMPL_H
#define VO_SHOCK_IMPL_H

#include <complex.h>
#include "vibopt/shock.h"
#include "model/problem_impl.h"
#include "solve/cmodes.h"

/* An axis whose series pair (mount + attachment, contract 10.6) has damping or a dynamic
 * rate on either side: the massless node between mount and attachment is an internal
 * coordinate x (the mount's own dynamic deflection; the pair's is d). Mount side:
 *   f_m = F(x_op + x) + kd x + cm x',
 * attachment side: f_b = f_op + kb (d - x) + cb (d' - x'), F the mount's law at its current
 * rate, kd its dynamic increment (Re g(f1) - 1) k_t(x_op), kb and cm, cb the planned
 * (storage) rates and dampings, f_op = F(x_op). With cm + cb > 0 (an ODE node) f_m = f_b is
 * the first-order ODE (cm + cb) x' = f_op + kb (d - x) + cb d' - F(x_op + x) - kd x, a state
 * of the integration; without damping (a dynamic rate only: an algebraic node) x solves
 * F(x_op + x) + kd x = f_op + kb (d - x) (solve/shock_node.c). */
typedef struct vo_node {
    size_t m;               /* mount */
    int a;                  /* its local axis */
    int ode;                /* 1: damped: x is the state's entry 2 n + ix */
    size_t ix;              /* its index among the ODE nodes */
    double cm, cb;          /* planned damping of the mount's and the attachment's side */
    double kb;              /* planned attachment rate (kb Re gb(f1) with a dynamic form) */
    double kd;              /* the mount's dynamic increment (per run) */
    double xop, fop;        /* per run: the mount's own deflection and force at the
                             * operating point */
} vo_node;

/* What a node gives for the pair's dynamic deflection d, its rate dv and (ODE) the node's
 * x: the pair's force f (a restoring force along the axis, as a law's), the static pair's
 * force fs and tangent ts at the same total deflection (what vo_internal_force counts for
 * the axis), and the partial derivatives of f and (ODE) x' = g. */
typedef struct vo_node_eval {
    double f, fs, ts;
    double dfd, dfv, dfx;   /* df / dd, df / dd', df / dx */
    double g, gd, gv, gx;   /* x', dx' / dd, dx' / dd', dx' / dx (ODE nodes) */
} vo_node_eval;

typedef struct vo_seg {
    double t0, t1;          /* s: span of the segment */
    double h;               /* s: its uniform scan step */
    size_t nsteps;          /* scan steps over the span */
    int sine;               /* 1: a(t) is a sine, 0: a(t) is linear */
    int zero;               /* 1: a(t) = 0 (free vibration, no forced term) */
    double a0, a1;          /* linear: a = a0 + a1 (t - t0) */
    double P;               /* sine: amplitude of a = P sin(W t + ph) */
    double W;               /* sine: angular frequency, rad/s */
    double ph;              /* sine: phase, rad */
    size_t coef;            /* index of its step coefficients (shared when equal) */
} vo_seg;

/* The per-shock arrays (segments, segment-start states, output coefficients) are kept for
 * every shock, not only the last one run, so that the exact response of any shock can be
 * sampled after the analysis (the CSV time histories) without running it again; the
 * pointers seg, hseg, cr and ci view the slices of the shock being run. */
struct vibopt_shock {
    size_t n;               /* DOFs: 6 per body */
    size_t nb;              /* bodies */
    size_t nmt;             /* mounts */
    size_t nout;            /* outputs: n body DOFs, then 3 local deflections per mount */
    size_t nshocks;         /* shocks of the problem the workspace was made for */
    size_t N;               /* size of the first-order (state) form: 2 n */
    vo_cmodes *cm;          /* complex modes of the planned design */
    double *G;              /* nmt x 36: Gb then Gt (row-major 3x6 each) */
    size_t *ends;           /* nmt x 2: each mount's body and to (VO_GROUND) */
    int planned;            /* 1 after a successful vibopt_shock_plan */
    /* per-shock setup (filled by peaks) */
    double *g;              /* n: load pattern per unit a(t) */
    double complex *beta;   /* N: modal participation of g */
    double complex *c;      /* nm x nout: c[j * nout + k], output k's share of mode j */
    double *cr, *ci;        /* nm x nout: real and imaginary parts of c (view of cr_all, ci_all) */
    double *dr, *di;        /* nm x nout: real and imaginary parts of c lambda (for y') */
    double *cab;            /* nm x nout: |c| (for the free-vibration envelope) */
    double *habs;           /* nm: |h| at an envelope check */
    double *sa;             /* nout: sum over modes of Re c (the a(t) term of y') */
    vo_seg *seg;            /* segcap: segments of the shock being run (view of seg_all) */
    size_t segcap;          /* segments one shock may need */
    size_t nseg;            /* segments of the shock being run */
    double complex *E, *F1, *F2;   /* segcap x N step coefficients */
    double complex *hseg;          /* segcap x N: h at each segment start (view of hseg_all) */
    double complex *hb[3];         /* rolling modal states */
    double *yb[3];                 /* rolling outputs */
    double *mx, *tmx;              /* nout: running largest y (>= 0) and its time */
    double *mn, *tmn;              /* nout: running most negative y (<= 0) and its time */
    double tb[3];                  /* s: times of the three rolling samples */
    double ab[3];                  /* a(t) at the three rolling samples */
    size_t cur;                    /* shock being run or run last (VO_NONE: none) */
    vo_seg *seg_all;               /* nshocks x segcap: every shock's segments */
    double complex *hseg_all;      /* nshocks x segcap x N: every shock's segment states */
    double *cr_all, *ci_all;       /* nshocks x N x nout: every shock's output coefficients */
    size_t *nreached;              /* nshocks: segments each shock's scan entered (0: none) */
    vibopt_shock_result *res;      /* nshocks */
    /* the integrated path (shock_nl.c) and the operating point (vo_shock_set_operating) */
    double *M, *C;                 /* n x n: the planned system's mass and damping */
    unsigned long plan_id;         /* counts the plans: M^-1 of the integrator follows it */
    const vibopt_problem *full;    /* the problem whose laws a shock obeys (NULL: the one
                                    * run); borrowed */
    double *qop;                   /* n: the operating point (zero when none) */
    double *dop;                   /* 3 nmt: each mount's local deflection at qop */
    int has_op;                    /* 1: qop was set (travel and forces on the total) */
    double *kplan;                 /* 3 nmt: the planned system's rate of each axis with a
                                    * dynamic form (k_t Re g(f1) in the analyses' shock view),
                                    * NAN on the others */
    double *kdyn;                  /* 3 nmt: each axis' dynamic increment (Re g(f1) - 1) k_t
                                    * of the shock being run (vo_shock_dynamic_rates) */
    int force_integration;         /* 1: integrate even a linear model (tests) */
    vo_node *node;                 /* 3 nmt: the attached axes with an internal node */
    size_t nnode;                  /* of them in use (vo_shock_nodes_plan) */
    size_t nxode;                  /* of them ODE nodes: the integration's extra states */
    struct vo_shock_nl *nl;        /* CVODE and the stored histories, made when first needed */
    vibopt_shock *const *route;    /* nshocks: the workspace that runs and holds shock i at
                                    * its own operating point (NULL entries, or route NULL:
                                    * w itself); borrowed (vo_shock_set_route) */
    char errmsg[VO_ERRMSG_MAX];    /* last error message */
};


/* ---- pulse segments (shock_pulse.c) ------------------------------------------------- */

/* vo_shock_add_seg: append a segment [t0, t1] to w->seg (ignored when empty or full). */
void vo_shock_add_seg(vibopt_shock *w, double t0, double t1, int sine, double a0, double a1,
                      double P, double W, double ph);

/* vo_shock_pulse_segments: sh's pulse as segments of w->seg over [0, duration]; returns
 * the end of the pulse. */
double vo_shock_pulse_segments(vibopt_shock *w, const vo_shock *sh);

/* vo_shock_seg_accel: a(t) of segment s (its formula, also just outside its span). */
double vo_shock_seg_accel(const vo_seg *s, double t);

/* ---- time integration (shock_nl.c) -------------------------------------------------- */

typedef struct vo_shock_nl vo_shock_nl;

/* vo_shock_nl_run: integrate shock idx (segments and times set up in w) with CVODE from
 * rest at the operating point; fills w->mx, tmx, mn, tmn (dynamic deflections) and keeps
 * the states at the output times for vo_shock_nl_response. Creates w->nl when needed. */
vibopt_status vo_shock_nl_run(vibopt_shock *w, const vibopt_problem *p, size_t idx);

/* What a drive event (solve/event.c) puts in place of a shock's pulse: its forcing a(t)
 * (times the load pattern w->g; NULL: the segments' own a(t)), the response scale x (m) the
 * absolute tolerances are taken from (NL_ATOL x on translations, x / L on rotations), a
 * restart of the integrator at every segment boundary (where a(t) has a kink), a hook
 * called after every internal step [t0, t1] (the dense output is then valid over it) and
 * the relative tolerance. */
typedef struct vo_shock_forcing {
    double (*accel)(const void *ctx, double t);
    const void *ctx;
    double scale;
    int restart;
    void (*step)(void *ctx, double t0, double t1);
    void *step_ctx;
    double rtol;           /* relative tolerance (0: the shock's 1e-8) */
} vo_shock_forcing;

/* vo_shock_nl_integrate: vo_shock_nl_run for slot idx of w, named name in messages, with
 * the forcing fc (NULL: the shock's pulse, as vo_shock_nl_run). */
vibopt_status vo_shock_nl_integrate(vibopt_shock *w, const vibopt_problem *p, size_t idx,
                                    const char *name, const vo_shock_forcing *fc);

/* vo_shock_nl_dense: the k-th derivative (0: the state [q; v; x], 1: [v; v'; x']) of the
 * state at t inside the last internal step (N + nxode values into y: x the ODE nodes'); vo_shock_nl_state: the state at
 * the end of the last step. Only from a vo_shock_forcing step hook. */
void vo_shock_nl_dense(const vibopt_shock *w, double t, int k, double *y);
const double *vo_shock_nl_state(const vibopt_shock *w);

/* vo_shock_nl_rows: the stored rows [t, y (N + nxode)] of integrated slot idx (*nrows of them, at
 * every output step from 0 and at t_end); NULL when it has none. */
const double *vo_shock_nl_rows(const vibopt_shock *w, size_t idx, size_t *nrows);

/* vo_shock_create_slots: a workspace for p's bodies and mounts with nslots result slots
 * and room for segcap segments each (drive events; vibopt_shock_create is this with p's
 * shocks). */
vibopt_shock *vo_shock_create_slots(const vibopt_problem *p, size_t nslots, size_t segcap);

/* vo_shock_store_result: slot idx's peaks (w->mx ...) into w->res[idx] (after a run). */
void vo_shock_store_result(vibopt_shock *w, const vibopt_problem *p, size_t idx);

/* vo_shock_nl_has: 1 when shock idx's stored response is the integrated one. */
int vo_shock_nl_has(const vo_shock_nl *nl, size_t idx);

/* vo_shock_nl_forget: the stored responses belong to an older design (plan) or shock idx
 * (VO_NONE: all) is run again by the exact path. */
void vo_shock_nl_forget(vo_shock_nl *nl, size_t idx);

/* vo_shock_nl_response: q (n) at time t of integrated shock idx: cubic Hermite between
 * the stored states at the output steps (exact at those times). */
void vo_shock_nl_response(const vibopt_shock *w, size_t idx, double t, double *q);

void vo_shock_nl_free(vo_shock_nl *nl);

/* vo_shock_nl_width: the integrator's state size, 2 n + the ODE nodes it was made for. */
size_t vo_shock_nl_width(const vo_shock_nl *nl);

/* ---- operating point and laws (shock_op.c) --------------------------------------------- */

/* vo_shock_set_operating: shocks run after this obey the laws of full (borrowed: it must
 * outlive the runs, with the same mounts and geometry as the problem run; NULL: the run
 * problem's own laws) and start from the operating point q_op (n DOFs, copied; NULL: none,
 * q = 0). With q_op, peak_travel_used and peak_force are measured on the total deflection
 * q_op + q. Call it again whenever the design or its operating point changes. */
void vo_shock_set_operating(vibopt_shock *w, const vibopt_problem *full, const double *q_op);

/* vo_shock_set_route: shock i is run (vibopt_shock_run), read (vibopt_shock_get) and
 * sampled (vibopt_shock_response) on route[i] when that is not NULL: a workspace made for
 * the same problem, planned for shock i's own operating point (contract 11.1). route
 * (nshocks entries, or NULL: none) and its workspaces are borrowed and must outlive w's use.
 * The internal readers (operating deflection, law problem, mount forces) stay w's own: call
 * them on vo_shock_of(w, i) for shock i. */
void vo_shock_set_route(vibopt_shock *w, vibopt_shock *const *route);

/* vo_shock_of: the workspace that ran and holds shock idx (w, or its route's). */
const vibopt_shock *vo_shock_of(const vibopt_shock *w, size_t idx);

/* vo_shock_force_integration: on != 0 integrates every shock in time, linear models too
 * (the test that the integrator agrees with the exact modal solution). */
void vo_shock_force_integration(vibopt_shock *w, int on);

/* vo_shock_law_problem: the problem whose mount laws shock runs of p obey: the one given
 * to vo_shock_set_operating, else p. */
const vibopt_problem *vo_shock_law_problem(const vibopt_shock *w, const vibopt_problem *p);

/* vo_shock_needs_integration: 1 when some mount axis of the law problem is not LINEAR (or
 * the integration is forced), so the shock is integrated in time. */
int vo_shock_needs_integration(const vibopt_shock *w, const vibopt_problem *p);

/* vo_shock_operating_deflection: mount m's local deflection at the operating point (3;
 * zeros without one). */
const double *vo_shock_operating_deflection(const vibopt_shock *w, size_t m);

/* vo_shock_mount_force: the elastic force (N) of mount m's axis a at the dynamic deflection
 * d (m) of a shock: the law problem's law at the total deflection d_op + d plus the
 * dynamic increment kdyn d (contract part three). */
double vo_shock_mount_force(const vibopt_shock *w, const vibopt_problem *p, size_t m, int a,
                            double d);

/* vo_shock_plan_rates: note the rates of p (the problem the system being planned was
 * assembled from) on its axes with a dynamic form, in w->kplan. */
void vo_shock_plan_rates(vibopt_shock *w, const vibopt_problem *p);

/* vo_shock_dynamic_rates: w->kdyn for a run of p. Shock on curved axes with dynamic rates
 * (contract part three): the axis force is the curve f(d) plus (Re g(f1) - 1) k_t (d - d_op)
 * plus the viscous Im g(f1) k_t / (2 pi f1) that the planned system's C holds. The planned
 * rate of a dynamic axis is k_t Re g(f1) (the analyses' shock view) and k_t is the law's
 * tangent at d_op, so the increment is their difference; zero on axes without a dynamic
 * form, and where the law problem is the planned one (its laws hold the rates themselves).
 * p itself does not enter: a run of the design problem (the report's) gives the same. */
void vo_shock_dynamic_rates(vibopt_shock *w, const vibopt_problem *p);

/* vo_shock_dynamic_force: f += G^T (kdyn . G q) for the dynamic DOF vector q (n), and
 * K += G^T diag(kdyn) G (n x n column-major) when K != NULL. */
void vo_shock_dynamic_force(const vibopt_shock *w, const double *q, double *f, double *K);

/* ---- series pairs with an internal node (shock_node.c) ------------------------------- */

/* vo_shock_nodes_plan: the node axes of the planned problem p (an attachment and, on that
 * axis, damping or a dynamic form on either side) with their planned rates, and w->C without
 * the mounts' damping of the ODE nodes (the assembly puts it across the whole pair; the node
 * carries it). Called by vibopt_shock_plan after w->C is copied, before the complex modes. */
void vo_shock_nodes_plan(vibopt_shock *w, const vibopt_problem *p);

/* vo_shock_nodes_run: each node's operating point (x_op, f_op) on the law problem lp and
 * its dynamic increment kd = kplan - k_t(x_op) (kplan the planned mount rate of a dynamic
 * axis); w->kdyn is set to 0 on the node axes (the node holds their increments). */
void vo_shock_nodes_run(vibopt_shock *w, const vibopt_problem *lp);

/* vo_shock_node_eval: node nd of w on the law problem lp at the pair's dynamic deflection
 * d, its rate dv and the node's state x (ODE nodes; ignored by algebraic ones). f is NaN
 * when an algebraic node's balance has no root (a dynamic increment that makes the mount's
 * law decrease). */
void vo_shock_node_eval(const vibopt_shock *w, const vibopt_problem *lp, const vo_node *nd,
                        double d, double dv, double x, vo_node_eval *e);

/* vo_shock_node_static: the pair's elastic force of node nd at the dynamic deflection d
 * with the dashpots left out: the algebraic balance F(x_op + x) + kd x = f_op + kb (d - x)
 * (the force of the outputs; NaN when it has no root); *tangent (may be NULL) its slope. */
double vo_shock_node_static(const vibopt_shock *w, const vibopt_problem *lp, const vo_node *nd,
                            double d, double *tangent);

/* vo_shock_node_of: the node of mount m's axis a (NULL: the axis has none). */
const vo_node *vo_shock_node_of(const vibopt_shock *w, size_t m, int a);

/* vo_shock_axis: mount m's axis a of the DOF vector x (the local deflection G x). */
double vo_shock_axis(const vibopt_shock *w, const double *x, size_t m, int a);

/* vo_shock_axis_add: f += s G^T e_a of mount m's axis a (both ends). */
void vo_shock_axis_add(const vibopt_shock *w, size_t m, int a, double s, double *f);

/* vo_shock_axis_outer: K += s G_a^T G_a (n x n column-major) of mount m's axis a. */
void vo_shock_axis_outer(const vibopt_shock *w, size_t m, int a, double s, double *K);

#endif
