/* design/objective_impl.h: the objective's workspace, its term kernels and the dynamic
 * adapters (internal; shared by design/objective*.c and, through design/optimize_impl.h, the
 * optimiser). */
#ifndef VO_OBJECTIVE_IMPL_H
#define VO_OBJECTIVE_IMPL_H

#include "model/problem_impl.h"
#include "vibopt/objective.h"
#include "vibopt/assemble.h"
#include "vibopt/modal.h"
#include "vibopt/static.h"
#include "solve/operating.h"

/* Shock and harmonic analyses as the objective needs them (objective_responses.c): planned
 * once, evaluated per design without allocating. */
typedef struct vo_responses vo_responses;

/* vo_resp_create: plan the shocks (when need_shock) and harmonics (when need_harm) of p.
 * NULL when out of memory. */
vo_responses *vo_resp_create(const vibopt_problem *p, int need_shock, int need_harm);
void vo_resp_free(vo_responses *d);

/* vo_resp_share_sweep: harmonic i's transmissibility and ground forces are both needed for
 * each design, transmissibility first: one sweep gives both (the second call reads it). */
void vo_resp_share_sweep(vo_responses *d, size_t i);

/* vo_resp_new_design: the design changed (the next shock call re-plans its modes). */
void vo_resp_new_design(vo_responses *d);

/* vo_resp_has_shock: 1 when d was created with a shock workspace. */
int vo_resp_has_shock(const vo_responses *d);

/* vo_resp_shock: peak |local deflection| / travel of every mount axis under shock i of the
 * design view, into ratio[3 * mount + axis] (travel 10 mm where the mount has none; the
 * shock_deflection term and constraint), and the size of the travel used on the side
 * reached, |peak_travel_used|, into travel[3 * mount + axis] (0 where the axis has no
 * limit; the travel constraint). */
vibopt_status vo_resp_shock(vo_responses *d, const vibopt_problem *view, const vibopt_system *s,
                           size_t i, double *ratio, double *travel);

/* vo_resp_transmissibility: max over harmonic i's grid of |total force to ground| /
 * |applied force| (peak) and the frequency of that maximum (peak_hz). */
vibopt_status vo_resp_transmissibility(vo_responses *d, const vibopt_problem *view,
                                      const vibopt_system *s, const vibopt_modes *modes,
                                      size_t i, double *peak, double *peak_hz);

/* vo_resp_ground_forces: over harmonic i's grid, rms = sqrt(mean of the sum over ground
 * mounts and axes of |force|^2) in N (the isolation term before division by the design as
 * written) and, when peak != NULL, each ground mount axis' largest |force| into
 * peak[3 * mount + axis] (transmitted_force). rms may be NULL. */
vibopt_status vo_resp_ground_forces(vo_responses *d, const vibopt_problem *view,
                                   const vibopt_system *s, const vibopt_modes *modes, size_t i,
                                   double *rms, double *peak);

/* vo_resp_set_operating: the shocks obey full's laws (the moving design, borrowed) from the
 * operating point q_op (borrowed, refreshed by each evaluation): travel and forces of the
 * total deflection (contract 6.3). NULL, NULL: none. */
void vo_resp_set_operating(vo_responses *d, const vibopt_problem *full, const double *q_op);

/* Last error message of d (owned by d). */
const char *vo_resp_errmsg(const vo_responses *d);

/* Travel used for shock ratios when a mount has none: 10 mm (README, 'Objective terms'). */
#define VO_DEFAULT_TRAVEL 0.01

/* One operating state the objective's shocks, sweeps or drive events run at (contract
 * 11.1; design/objective_states.c), linearised once per evaluated design as
 * vibopt_analysis_run linearises its slots. */
typedef struct vo_ostate {
    size_t load;                /* its load case; VO_NONE: none */
    int own;                    /* 1: the workspaces are its own; 0: the modes' state, whose
                                 * are the objective's (sys, modal, responses, ...) */
    vo_operating *op;           /* its equilibrium (NULL: none on a design without any) */
    const vibopt_problem *lin;  /* after a run: the design linearised there */
    const double *q;            /* its equilibrium, NULL for none */
    vibopt_system *sys;         /* assembled from lin */
    vibopt_modal *modal;        /* its modes (frequency-consistent with dynamic rates) */
    struct vo_modal_dyn *mdyn;
    vibopt_problem *shock_view; /* lin's mounts at f1's storage rates (dynamic rates only) */
    vibopt_system *shock_sys;
    vo_responses *resp;         /* its shocks and sweeps the terms and constraints name */
    vo_responses *mc;           /* made on first use by the Monte Carlo's shock rows */
    unsigned long epoch;        /* the design it was run for (the objective's epoch) */
    unsigned long sp_epoch;     /* the design its shock view was made for */
    vibopt_status st;           /* of that run */
    size_t runs;                /* runs since creation (one per design at most) */
} vo_ostate;

struct vibopt_objective {
    const vibopt_problem *p;
    vibopt_problem *view;       /* p with mounts = base + variables */
    vo_mount *base;             /* mounts before the variables (catalogue swaps parts in) */
    size_t nvars, n, nm;
    double *x0;                 /* design as written */
    double *xs;                 /* scratch design vector (gradient) */
    vibopt_system *sys;
    vibopt_modal *modal;
    vibopt_static *stat;
    vo_responses *responses;
    struct vo_modal_dyn *mdyn;  /* frequency-consistent modes (NULL without dynamic rates) */
    vibopt_problem *shock_view; /* the view's mounts at f1's storage rates and viscous loss */
    vibopt_system *shock_sys;   /* (both NULL without dynamic rates or shocks) */
    size_t nbands;
    vo_band *bands;             /* the forbidden bands (model/bands.c) */
    int need_static, need_shock, need_harm;
    int robust_sample;          /* 1: one of a robust objective's samples (its own) */
    size_t iso_harm;            /* isolation: the harmonic (VO_NONE when the term is off) */
    double iso_ref;             /* its rms ground force for the design as written, N */
    vibopt_status iso_status;   /* of the reference sweep; its message in iso_msg */
    char iso_msg[VO_ERRMSG_MAX];
    double *hpeak;              /* per harmonic, per mount, per axis: peak ground force, N
                                 * (the harmonics a transmitted_force constraint names) */
    double *tpeak, *tpeak_hz;   /* per harmonic: peak transmissibility and its frequency (Hz)
                                 * (the harmonics the transmissibility term names) */
    double iso_rms;             /* the isolation harmonic's rms ground force, N */
    size_t nshock_ratio;        /* 3 * nm * (number of shocks evaluated) */
    double *shock_ratio;        /* per shock, per mount, per axis */
    double *shock_travel;       /* the same: |travel used| on the side reached (0: no limit) */
    size_t ng, nchecks;
    double *g;
    double *g0, *gp, *gm;       /* gradient scratch (ng each) */
    double *phi_save;           /* modes used by the analytic frequency sensitivities */
    vibopt_check *checks;
    vibopt_objective_result res;
    vo_operating *op;           /* the operating point's equilibrium and linearised view
                                 * (contract 6.2); NULL without operating_point: */
    const vibopt_problem *lin;  /* what the modes and responses run on: view, or op's view */
    size_t nevals;              /* evaluations since creation (gradients count theirs) */
    /* robust design (README 'Robust design') */
    const double *perturb;      /* a tolerance sample point applied after the variables
                                 * (model/tolerance.h), NULL = none */
    struct vo_robust_obj *robust; /* with robust: the sample's problems and rows (owned) */
    struct vibopt_objective **samples; /* and a plain objective on each (owned) */
    int jobs;                   /* threads for the sample's points (0, 1: this one) */
    char errmsg[VO_ERRMSG_MAX];
    /* drive events named by constraints (design/objective_events.c); NULL without */
    struct vo_events *events;
    double *ev_travel, *ev_force; /* per event, mount, axis: |travel used|, peak force */
    /* the operating states (design/objective_states.c): [0] the modes', then the others */
    size_t nstates;
    vo_ostate *states;
    unsigned long epoch;        /* bumped by every design applied for an evaluation */
};

/* The operating states of o (design/objective_states.c). _create: one per distinct state a
 * shock, harmonic or event of p names (0: out of memory); _new_design: a design was
 * applied (every state runs again on first use); _main: the modes' state is o's own
 * linearisation just made (status st); _forget: drop the warm starts. */
int vo_ostates_create(vibopt_objective *o);
void vo_ostates_free(vibopt_objective *o);
void vo_ostates_new_design(vibopt_objective *o);
void vo_ostates_main(vibopt_objective *o, vibopt_status st);
void vo_ostates_forget(vibopt_objective *o);

/* vo_objective_state: state load of the design applied, run on first use for it (its
 * equilibrium warm from the last, view, system, modes; never twice per design) into *x.
 * The message goes to o->errmsg. */
vibopt_status vo_objective_state(vibopt_objective *o, size_t load, vo_ostate **x);
/* vo_objective_harmonic_state: the state harmonic h runs at. */
vibopt_status vo_objective_harmonic_state(vibopt_objective *o, size_t h, vo_ostate **x);

/* vo_ostate_shock_problem: the problem and system the shocks of state x run on: x->lin, or
 * with dynamic rates the storage rates and equivalent viscous loss at x's lowest natural
 * frequency (contract 6.4), made once per design. */
vibopt_status vo_ostate_shock_problem(vibopt_objective *o, vo_ostate *x,
                                      const vibopt_problem **p, const vibopt_system **s);

/* vo_objective_shock_at: shock s of the design applied, at its own state (its ratios and
 * travel as vo_resp_shock gives them): read again when the terms ran it for this design. */
vibopt_status vo_objective_shock_at(vibopt_objective *o, size_t s, double *ratio,
                                    double *travel);

/* Drive events of the constraints (design/objective_events.c): vo_objective_uses_event: a
 * travel or transmitted_force constraint of p lists event e; vo_objective_events_needed: some
 * constraint lists one; _create (0: out of memory) and _free o's workspace for them;
 * _run: each listed event of the design just evaluated into ev_travel and ev_force, on the
 * shocks' problem and system of its own operating point (vo_ostate_shock_problem). */
int vo_objective_uses_event(const vibopt_problem *p, size_t e);
int vo_objective_events_needed(const vibopt_problem *p);
int vo_objective_events_create(vibopt_objective *o);
void vo_objective_events_free(vibopt_objective *o);
vibopt_status vo_objective_events_run(vibopt_objective *o);

/* The robust objective's sample and statistics (design/robust_obj.c; the objective
 * evaluates the sample). vo_robust_obj_create: robust.samples perturbed problems of p (bodies
 * scattered; the mounts' scatter is each objective's perturb hook), rows for ng g values and
 * nchecks checks; NULL when out of memory. */
typedef struct vo_robust_obj vo_robust_obj;
vo_robust_obj *vo_robust_obj_create(const vibopt_problem *p, size_t ng, size_t nchecks);
void vo_robust_obj_free(vo_robust_obj *r);
size_t vo_robust_obj_n(const vo_robust_obj *r);
size_t vo_robust_obj_width(const vo_robust_obj *r);
double *vo_robust_obj_rows(vo_robust_obj *r);   /* n x width, owned by r */
const vibopt_problem *vo_robust_obj_problem(const vo_robust_obj *r, size_t i);
const double *vo_robust_obj_point(const vo_robust_obj *r, size_t i);
/* vo_robust_obj_row: one sample's evaluation into its row (width doubles). */
void vo_robust_obj_row(const vo_robust_obj *r, const vibopt_objective_result *res, double *row);
/* vo_robust_obj_finish: from the rows, the robust objective (mean, mean + K sd or worst over
 * the sample) into res, each g as mean + z sd, each check's value as mean + z sd (max) or
 * mean - z sd (min) with its satisfied flag; z = Phi^-1(robust.yield). */
void vo_robust_obj_finish(const vo_robust_obj *r, const vo_robust *rb,
                          vibopt_objective_result *res, double *g, vibopt_check *checks);

/* Apply x (length nvars) to o->view: mounts = base, then positions, orientations and
 * direct stiffnesses, then stiffness.scale factors. */
void vo_objective_apply(vibopt_objective *o, const double *x);

/* vo_objective_forget: drop the warm starts (the nonlinear load cases' and the operating
 * point's last equilibria, the robust samples' too): each local run of the optimiser starts
 * cold, so its evaluations are the same whichever thread or rank ran the runs before it. */
void vo_objective_forget(vibopt_objective *o);

/* vo_objective_q_op: the equilibrium o's modes and responses start from (owned by o,
 * refreshed by each evaluation): that of modes.operating_point (contract 11.1), NULL when
 * that state is none. */
const double *vo_objective_q_op(const vibopt_objective *o);

/* Terms and constraints of an evaluated design (objective_terms.c). */
double vo_term_decoupling(const vibopt_modes *m, const size_t *dofs, size_t ndofs);
double vo_best_fraction(const vibopt_modes *m, size_t dof);
double vo_term_center_of_stiffness(const vibopt_problem *p, const vibopt_system *s);
int vo_center_of_stiffness_fast(const vibopt_problem *p, size_t body, double c[3]);
/* vo_center_of_stiffness_fast with the mount axes of s, assembled from p (s may be NULL). */
int vo_center_of_stiffness_sys(const vibopt_problem *p, const vibopt_system *s, size_t body,
                               double c[3]);
double vo_term_frequency_placement(const vibopt_modes *m, const vo_band *bands, size_t nbands);
/* vo_term_tra_alignment: the TRA of p's engine body into *t (solve/tra.c) and the term
 * roll_mode_angle / 10 deg + axis_offset / L (L the body's RMS mount distance). */
double vo_term_tra_alignment(const vibopt_problem *p, const vibopt_modes *m, vibopt_tra *t);
double vo_max_tilt(const vibopt_problem *p, const vibopt_static_case *c);
double vo_mount_deflection(const vibopt_static_case *c, size_t mount);

/* Count the scaled constraint values and checks the design section asks for. */
void vo_constraints_count(const vibopt_objective *o, size_t *ng, size_t *nchecks);

/* 1 when a constraint of d needs shock s (a shock_deflection or travel constraint). */
int vo_constraints_use_shock(const vo_design *d, size_t s);

/* 1 when a transmitted_force constraint of d names harmonic h. */
int vo_constraints_use_harmonic(const vo_design *d, size_t h);

/* Fill o->g and o->checks from the evaluated design. */
void vo_constraints_eval(vibopt_objective *o);


#endif
