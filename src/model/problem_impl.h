/* model/problem_impl.h: the validated problem, as every library module sees it (all SI).
 * Each struct is one part of the file format; the README's section is named beside it. */
#ifndef VO_PROBLEM_IMPL_H
#define VO_PROBLEM_IMPL_H

#include <stddef.h>
#include <stdarg.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/terms.h"
#include "core/error.h"
#include "model/units.h"
#include "model/law.h"
#include "model/dynamic.h"
#include "model/attach.h"

#define VO_GROUND ((size_t)-1)   /* mount.to of a body-to-ground mount; "no index" elsewhere */
#define VO_NONE ((size_t)-1)     /* an index that is not set (a default to be resolved) */
#define VO_SPEC_MAX 16           /* most spec_frequencies (contract 10.7) */

/* Where a value came from in the problem file (1-based; 0 = unknown). */
typedef struct vo_loc {
    int line, col;        /* of the value's first character */
} vo_loc;

/* Travel limits of a mount, per local axis u v w: lo < 0 and hi > 0 (m), the negative and
 * positive deflection's (which side compresses: vo_mount_compression);
 * 0 on both sides where the axis has none. The symmetric form `travel: [t, t, t]` is
 * lo = -t, hi = t (README, "Mounts"). */
typedef struct vo_travel {
    double lo[3];         /* m, negative side's limit, 0 = none */
    double hi[3];         /* m, positive side's limit, 0 = none */
} vo_travel;

/* A rigid body (README 'Bodies'). */
typedef struct vo_body {
    char *name;           /* unique among the bodies */
    double mass;          /* kg */
    double cog[3];        /* m, global */
    double J[9];          /* inertia tensor about the COG, global axes, row-major, kg m^2 */
    vo_loc loc;           /* the body's list item */
    int link_rod;         /* 1: a link's body with the slender rod's default inertia (contract
                           * 10.5), which vo_link_place recomputes when an end moves */
} vo_body;

/* A zero-length mount between two ends (README 'Mounts'). */
typedef struct vo_mount {
    char *name;           /* unique among the mounts */
    size_t body;          /* index of the first end */
    size_t to;            /* index of the second end or VO_GROUND */
    double pos[3];        /* m, global */
    double orient[3];     /* rad: T = Rz(c) Ry(b) Rx(a) */
    double k[3];          /* N/m along u v w */
    double c[3];          /* N s/m along u v w */
    double eta;           /* hysteretic loss factor */
    double travel[3];     /* m: min(-lo, hi) per axis, for peak |deflection| ratios; 0 = none */
    vo_travel limits;     /* negative- and positive-side limits per axis */
    int has_travel;       /* 1: travel was given (by the mount or its part) */
    signed char compression[3]; /* compression: per axis: -1 negative, +1 positive, 0 the
                           * default (negative for w, none for u, v): vo_mount_compression */
    vo_law law[3];        /* force-deflection law per axis u v w (README 'Force-deflection
                           * curves'); LINEAR when no curve was given */
    int nonlinear;        /* 1: some axis' law is not LINEAR */
    vo_dyn dyn[3];        /* frequency-dependent rate per axis u v w (README 'Dynamic
                           * rates'); NONE when no dynamic: was given */
    int dynamic;          /* 1: the mount has a dynamic: block (then eta is 0) */
    const char *part;     /* catalogue part name, NULL if none (points into vo_design) */
    vo_loc loc;           /* the mount's list item */
    /* contract 10.4: torsional springs and dampers on the rotation difference of the two
     * ends, about the local axes u v w; frequency-independent, no dynamic form, no loss
     * factor (solve/assemble.c) */
    double kr[3];         /* N m/rad about u v w */
    double cr[3];         /* N m s/rad about u v w */
    int rotational;       /* 1: some kr or cr is not 0 */
    int link_end;         /* contract 10.5: 0 a mount as written; 1, 2 the from, to bushing
                           * of a link (then body is the link's body, to the body it holds) */
    vo_attach att;        /* attachment: the body-side structure in series (contract 10.6);
                           * att.present 0 when absent (model/attach.h) */
} vo_mount;

/* A static load case (README 'Static load cases'). */
typedef struct vo_load {
    char *name;           /* unique among the load cases */
    int gravity;          /* m g on every body */
    size_t body;          /* VO_NONE when only gravity */
    double force[3];      /* N */
    double moment[3];     /* N m, crank_torque included */
    double moment_written[3]; /* N m, the moment: key alone (vibopt_problem_get / _set) */
    double crank_torque;  /* N m about the engine's crank axis as written (0 = none); the
                           * reader has added it to moment already */
    double at[3];         /* m, global point of the force */
    int has_at;           /* 0: at the body's COG */
    vo_loc loc;           /* the load's list item */
} vo_load;

/* Pulse shapes of a shock (README 'Shocks'). */
typedef enum vo_pulse {
    VO_PULSE_HALF_SINE,
    VO_PULSE_RECTANGULAR,
    VO_PULSE_TRIANGULAR,
    VO_PULSE_SAWTOOTH,
    VO_PULSE_TABLE
} vo_pulse;

/* An analysis' own operating_point: (contract 11.1). Not written (given 0, as calloc
 * leaves it): the top-level operating_point, resolved when used (vo_state_of), so that a
 * program changing p->operating_point moves it too. */
typedef struct vo_state_ref {
    int given;            /* 1: operating_point: was written for this analysis */
    size_t load;          /* then: its load case, VO_NONE for none */
    vo_loc loc;           /* where it was written */
} vo_state_ref;

/* A shock pulse (README 'Shocks', 'Shock tables'). */
typedef struct vo_shock {
    char *name;           /* unique among the shocks */
    vo_pulse pulse;       /* the pulse's shape */
    double peak;          /* m/s^2 (table: ignored, see table) */
    double duration;      /* s (table: last time) */
    double dir[3];        /* unit vector */
    int input_force;      /* 0 base, 1 force (acceleration * mass at each COG) */
    double t_end;         /* s; 0 = default (duration + 5 periods of the lowest mode) */
    double dt;            /* output step, s; 0 = default */
    char *file;           /* table: path as resolved relative to the problem file */
    size_t ntable;        /* table: number of samples (>= 2) */
    double *table_t;      /* s, strictly increasing */
    double *table_a;      /* m/s^2 */
    vo_loc loc;           /* the shock's list item */
    vo_state_ref op;      /* its own operating_point: (contract 11.1) */
} vo_shock;

/* A harmonic's excitation: a rotating unbalance (force A w^2) or a fixed force/moment. */
typedef enum vo_harm_kind { VO_HARM_UNBALANCE, VO_HARM_FORCE } vo_harm_kind;

/* A sweep's grid (solve/harmonic.c merge_grid): abscissae closer than this share of the
 * largest one are one point. The parser refuses a sweep whose equally spaced points would
 * not stay at least twice this far apart, or whose frequencies reach beyond
 * VO_HARMONIC_FREQ_MAX, a limit far above any rigid-body mount model's reach that keeps
 * w^2 M and every grid point finite (model/parse_orders.c). */
#define VO_HARMONIC_GRID_RTOL 1e-9
#define VO_HARMONIC_FREQ_MAX 1e6   /* Hz */

/* A frequency sweep (README 'Harmonics'). */
typedef struct vo_harmonic {
    char *name;           /* unique among the harmonics */
    size_t body;          /* the excited body */
    vo_harm_kind kind;    /* which of unbalance or force/moment is used */
    double unbalance[2];  /* kg m at range start and end (equal when constant) */
    double dir[3];        /* unit direction of the unbalance force */
    double force[3];      /* N, fixed amplitude (kind FORCE) */
    double moment[3];     /* N m, fixed amplitude (kind FORCE) */
    double at[3];         /* m, global point of the force */
    int has_at;           /* 0: at the body's COG */
    double range[2];      /* Hz; an order sweep's is order * speed */
    size_t points;        /* equally spaced grid points (natural frequencies are added) */
    vo_loc loc;           /* the harmonic's list item */
    vo_state_ref op;      /* its own operating_point: (contract 11.1) */
    /* Engine-order sweep (model/parse_orders.c, README 'Harmonics'): the grid is equally
     * spaced in engine speed and every frequency is order * speed. */
    int is_order;         /* 1: order + speed were given instead of range */
    double order;         /* > 0, multiple of the crank speed */
    double speed[2];      /* engine speed, revolutions per second (rpm / 60), lo < hi */
    /* crank_torque: a moment about the engine's crank_axis (default x), in phase with the
     * rest of the excitation; ncrank rows, 1 for a constant (crank_speed unused then). */
    size_t ncrank;        /* 0: no crank torque */
    double *crank_speed;  /* rev/s, strictly increasing */
    double *crank_torque; /* N m at each crank_speed; linear between, constant outside */
} vo_harmonic;

/* Crank torque (N m) of h at engine speed n (rev/s); 0 without one. */
double vo_harmonic_crank_torque(const vo_harmonic *h, double n);

/* The engine block (README 'Engine and forbidden bands'). */
typedef struct vo_engine {
    int present;          /* 1: the file has engine: */
    size_t body;          /* the powertrain body (body:, default the first), for the TRA */
    int cylinders, strokes; /* strokes 2 or 4 */
    double crank_axis[3]; /* unit; default x */
    double idle[2], cruise[2];   /* Hz (rpm/60); has_* says which were given */
    int has_idle, has_cruise;
    vo_loc idle_loc, cruise_loc; /* where they were written (plausibility warnings) */
    size_t norders;       /* >= 1 when present */
    double *orders;       /* multiples of crank speed; "firing" resolves to cylinders*2/strokes */
    double margin;        /* fraction, e.g. 0.15 */
    size_t navoid;        /* avoid bands, from engine: or frequency_placement: */
    double *avoid;        /* navoid pairs [a, b] in Hz */
} vo_engine;

/* What a design variable moves (README 'Design variables'); the order of each group is
 * x y z, a b c, u v w, so that param - first of group indexes the mount's array. */
typedef enum vo_param {
    VO_PARAM_POS_X, VO_PARAM_POS_Y, VO_PARAM_POS_Z,
    VO_PARAM_ORI_A, VO_PARAM_ORI_B, VO_PARAM_ORI_C,
    VO_PARAM_K_U, VO_PARAM_K_V, VO_PARAM_K_W,
    VO_PARAM_K_SCALE,     /* dimensionless factor on all three stiffnesses, initial 1 */
    VO_NPARAMS
} vo_param;

/* A design variable (README 'Design variables'). */
typedef struct vo_variable {
    char *name;           /* unique among the variables */
    vo_param param;       /* the mount parameter it drives */
    size_t nmounts;       /* linked mounts, >= 1 */
    size_t *mounts;       /* their indices */
    double *signs;        /* per mount: mount value = sign * variable value */
    double min, max;      /* SI (m, rad, N/m) or factor for K_SCALE */
    double initial;       /* the design as written */
    vo_loc loc;           /* the variable's list item */
} vo_variable;

/* A catalogue part (README 'Catalogue'). */
typedef struct vo_part {
    char *name;           /* the part: key, unique in the catalogue */
    double k[3];          /* N/m along u v w */
    double c[3];          /* damping of the part, used when has_damping */
    int has_damping;
    double travel[3];     /* m: as vo_mount.travel */
    vo_travel limits;     /* as vo_mount.limits */
    int has_travel;       /* 1: the part gives travel */
    vo_law law[3];        /* the part's curves (k_ref = the part's rate), owned by the part */
    int has_curves;       /* 1: the part gives curves: (they replace the mount's) */
    vo_dyn dyn[3];        /* the part's dynamic: forms per axis (contract 10.7 item 8), owned
                           * by the part; NONE on an axis it leaves out */
    int has_dynamic;      /* 1: the part gives dynamic: (it replaces the mount's dynamic: and
                           * loss_factor when the part is taken) */
    /* rotational_stiffness (contract 10.4) as the part writes it (model/parse_design.c); a
     * mount that takes the part takes them (vo_mount_take_rotational) */
    double kr[3];         /* N m/rad about u v w */
    double cr[3];         /* N m s/rad about u v w */
    int has_rotational;   /* 1: the part gives rotational_stiffness or rotational_damping */
    vo_attach att;        /* the part's attachment: (contract 10.6; att.present 0 without),
                           * its dynamic tables owned by the part */
} vo_part;

/* An objective term (README 'Objective terms'), indexed by vibopt_term. */
typedef struct vo_term {
    int enabled;          /* 1: named in design.objective */
    double weight;        /* its factor in the weighted sum (default 1) */
    size_t load;          /* tilt: load index */
    size_t shock;         /* shock_deflection: shock index (VO_NONE = all) */
    size_t harmonic;      /* transmissibility: harmonic index (VO_NONE = all); isolation:
                           * the one harmonic */
    size_t ndofs;         /* decoupling: global DOF indices (0 = all) */
    size_t *dofs;         /* ndofs entries */
    vo_loc loc;           /* the term's key */
} vo_term;

/* A constraint (README 'Constraints'), indexed by vibopt_cons. */
typedef struct vo_constraint {
    vibopt_cons kind;     /* which constraint this is */
    int has_min, has_max; /* which of min and max were given */
    double min, max;      /* SI; decoupling, shock_deflection and travel as fractions;
                           * bands: max 0 (Hz) */
    size_t load;          /* static_deflection, tilt */
    size_t shock;         /* shock_deflection (VO_NONE = all) */
    size_t harmonic;      /* transmitted_force, isolation_db: the harmonic */
    size_t ndofs;         /* decoupling: global DOF indices (0 = all) */
    size_t *dofs;         /* ndofs entries */
    size_t nloads;        /* travel: the load cases checked */
    size_t *loads;        /* nloads load-case indices */
    size_t nshocks;       /* travel: the shocks checked */
    size_t *shocks;       /* nshocks shock indices */
    vo_loc loc;           /* the constraint's value */
    size_t nevents;       /* travel, transmitted_force: the drive events checked */
    size_t *events;       /* nevents event indices */
} vo_constraint;

/* design.optimizer (README 'Optimiser'). */
typedef struct vo_optimizer {
    char algorithm[64];   /* "auto" or an NLopt name */
    size_t max_evaluations; /* total over all starts */
    size_t starts;        /* quasi-random start points besides the design as written */
    unsigned long seed;   /* rotates the start points' Sobol sequence (core/qmc.h) */
    double xtol_rel, ftol_rel; /* NLopt stopping tolerances of each local run */
    double max_time;      /* s, 0 = none */
    vo_loc loc;           /* the optimizer: value (for algorithm errors) */
} vo_optimizer;

/* The design: section. */
typedef struct vo_design {
    int present;          /* 1: the file has design: (vibopt FILE then optimises) */
    size_t nvars;
    vo_variable *vars;    /* nvars design variables */
    size_t nparts;
    vo_part *parts;       /* nparts catalogue parts */
    vo_term terms[VIBOPT_NTERMS]; /* every term, enabled or not */
    size_t ncons;         /* constraints, kind by kind in list order, each kind in file order */
    vo_constraint *cons;
    vo_optimizer opt;     /* the optimiser settings, defaults filled in */
} vo_design;

/* One variant: the whole problem text with its overrides applied (and no study:)
 * (README 'Trade studies'). */
typedef struct vo_variant {
    char *name;           /* unique among the variants */
    char *text;           /* the variant's problem text, YAML */
    size_t len;           /* strlen(text) */
    vo_loc loc;           /* the variant's list item */
} vo_variant;

/* What `study:` says (p->study), read by model/parse_study.c. */
typedef struct vo_study_def {
    size_t nvariants;         /* the baseline first when study.baseline is true */
    int has_baseline;         /* variants[0] is the file as written (study.baseline) */
    vo_variant *variants; /* nvariants */
    int has_pareto;           /* 1: study.pareto was given */
    int x, y;                 /* vibopt_term ids */
    size_t points;            /* >= 2 */
    size_t variant;           /* index of the variant the sweep starts from */
    size_t max_evaluations;   /* per Pareto point */
} vo_study_def;

/* vo_study_def_free: releases def and all it owns; NULL allowed. */
void vo_study_def_free(vo_study_def *def);

/* tolerances: (README 'Robust design'): the production scatter of the model's parameters.
 * Each value is 3 sigma of a normal law, or the half-width of a uniform one; 0 = exact. */
typedef struct vo_tolerances {
    int present;          /* 1: the file has tolerances: (an analysis then runs the sample) */
    int uniform;          /* distribution: 0 normal, 1 uniform */
    double stiffness;     /* fraction of every mount axis rate, independently */
    double position;      /* m, every mount coordinate */
    double orientation;   /* rad, every mount angle */
    double mass;          /* fraction of every body's mass */
    double inertia;       /* fraction: scales every body's inertia tensor */
    double cog;           /* m, every COG coordinate */
    vo_loc loc;           /* the tolerances: value */
} vo_tolerances;

/* The robust objective's form (robust.objective). */
typedef enum vo_robust_form { VO_ROBUST_MEAN, VO_ROBUST_MEAN_SD, VO_ROBUST_WORST } vo_robust_form;

/* robust: (README 'Robust design'): the sample and what the optimiser makes of it. */
typedef struct vo_robust {
    int present;          /* 1: the file has robust: (needs tolerances:) */
    size_t samples;       /* quasi-random sample size, >= 2 (default 64) */
    unsigned long seed;   /* fixes the sample (default 1) */
    vo_robust_form form;  /* objective: mean | mean + K sd | worst (default mean + 2 sd) */
    double k;             /* K of mean + K sd */
    double yield;         /* in (0, 1): constraints hold at mean + z sd, z = Phi^-1(yield) */
    vo_loc loc;           /* the robust: value */
} vo_robust;

/* doe: (contract 12.2): how the design variables' box is sampled (model/parse_doe.c). */
typedef enum vo_doe_method { VO_DOE_LHS, VO_DOE_SOBOL, VO_DOE_FACTORIAL } vo_doe_method;
typedef struct vo_doe {
    int present;          /* 1: the file has doe: (needs design.variables) */
    vo_doe_method method; /* lhs (default) | sobol | factorial */
    size_t samples;       /* points of lhs and sobol (default 100); factorial: levels^n */
    size_t levels;        /* factorial levels per variable, >= 2 (default 3) */
    unsigned long seed;   /* lhs strata and sobol rotation (default 1) */
    vo_loc loc;           /* the doe: value */
} vo_doe;

/* measured: (contract 12.3): measured modes; shape NULL when not given (per DOF, 6 per body,
 * the proportions of the SI DOF vector like results.json modes[].shape). */
typedef struct vo_measured_mode {
    double freq_hz;
    double *shape;        /* 6 nbodies values, owned; NULL: none */
} vo_measured_mode;
typedef struct vo_measured {
    size_t nmodes;        /* 0: no measured: */
    vo_measured_mode *modes;
    int has_shapes;       /* 1: every mode has a shape (all or none) */
} vo_measured;

/* vo_measured_copy: deep copy of a into c (1 on success; c empty otherwise);
 * vo_measured_free: release what m owns (model/parse_doe.c). */
int vo_measured_copy(vo_measured *c, const vo_measured *a, size_t ndof);
void vo_measured_free(vo_measured *m);

/* The whole problem (README 'File, frame and names'). */
struct vibopt_problem {
    char *file;           /* path as given */
    char *name;           /* name: or the file name without extension; names results/NAME */
    double gravity[3];    /* m/s^2 */
    vo_loc gravity_loc;   /* of the gravity: key (0:0 when the default is used) */
    vo_units units;       /* the file's units (units: block): what a person reads is shown
                           * in them (model/display.c) */
    size_t nbodies, nmounts, nloads, nshocks, nharmonics; /* lengths of the arrays below */
    vo_body *bodies;      /* in file order: body i owns DOFs 6 i .. 6 i + 5 */
    vo_mount *mounts;
    vo_load *loads;
    vo_shock *shocks;
    vo_harmonic *harmonics;
    vo_engine engine;     /* engine.present 0 when absent */
    vo_design design;     /* design.present 0 when absent */
    size_t operating_point; /* load case index of operating_point:, VO_NONE when absent */
    vo_loc operating_point_loc; /* where operating_point: was written */
    vo_state_ref modes_op; /* modes: {operating_point:}: the state of the modes, centres of
                           * stiffness, TRA and the objective's modal terms (contract 11.1) */
    vo_study_def *study;  /* the `study:` section, NULL when absent */
    int is_view;          /* 1: only mounts is owned (see vo_problem_view) */
    size_t nwarnings;     /* plausibility warnings of the reader (model/plausible.c) */
    char **warnings;      /* "FILE:LINE:COLUMN: key: text", owned */
    /* robust design (helper "robust"; plain values, copied with the struct) */
    vo_tolerances tol;    /* tol.present 0 when absent */
    vo_robust robust;     /* robust.present 0 when absent; defaults filled when tol is given */
    /* spec_frequencies: (contract 10.7): where mounts.csv gives every axis' storage rate and
     * loss angle; nspec 0: the default (model/spec.h: vo_spec_frequencies) */
    size_t nspec;
    double spec[VO_SPEC_MAX]; /* Hz, > 0, strictly increasing */
    vo_loc spec_loc;      /* of the spec_frequencies: key */
    int sensitivity;      /* 1: the file has sensitivity: {} (contract 12.1) */
    vo_doe doe;           /* doe: (contract 12.2; plain values) */
    vo_measured measured; /* measured: (contract 12.3; owned) */
    unsigned export_formats; /* export: (contract 12.4), vibopt_export_format bits; 0 none */
    char errmsg[VO_ERRMSG_MAX]; /* the last failure's message (vibopt_errmsg) */
    size_t nevents;       /* drive events (helper "events"; model/event.h) */
    struct vo_event *events;
    /* the problem as text (model/problem_text.c): the source it was read from, and a
     * snapshot of every numeric key's value as read, so that the text written out carries
     * every change made since (through the API or an optimiser's design) */
    char *text;           /* NUL-terminated, owned (shared by a view); NULL: none */
    struct vo_snapshot *snap; /* owned (shared by a view) */
};

/* The snapshot of p's numeric keys as loaded (model/problem_keys.c): take (NULL when out of
 * memory), copy, free (NULL allowed). */
struct vo_snapshot *vo_snapshot_take(const vibopt_problem *p);
struct vo_snapshot *vo_snapshot_copy(const struct vo_snapshot *s);
void vo_snapshot_free(struct vo_snapshot *s);

/* A forbidden band of the engine block (engine speed range x order, widened by the margin)
 * or an `avoid` band; model/bands.c lists them, for the objective and every writer. */
typedef struct vo_band {
    double lo, hi;               /* Hz: the excitation band itself */
    double flo, fhi;             /* Hz: widened by the margin (the forbidden band) */
    int kind;                    /* 0 idle, 1 cruise, 2 avoid */
    double order;                /* engine order (0 for an avoid band) */
} vo_band;

/* vo_design_constraint: the first constraint of that kind, NULL when there is none. */
const vo_constraint *vo_design_constraint(const vo_design *d, vibopt_cons kind);

/* vo_design_add_constraint: append a constraint of that kind (zeroed, no load or shock)
 * to d; NULL when out of memory. Keeps the kind order of d->cons. */
vo_constraint *vo_design_add_constraint(vo_design *d, vibopt_cons kind);

/* vo_bands: the forbidden bands of p in a fixed order (per order: idle, cruise; then the
 * avoid bands); fills at most max of them into out (NULL: count only), returns the count. */
size_t vo_bands(const vibopt_problem *p, vo_band *out, size_t max);

/* vo_band_depth: how deep f (Hz) lies in the deepest band containing it: min(f - flo,
 * fhi - f) > 0 inside, <= 0 outside (minus the distance to the nearest edge); -1e300 when
 * there are no bands. */
double vo_band_depth(const vo_band *bands, size_t nbands, double f);

/* vo_band_containing: 1 when f lies strictly inside a forbidden band (its index in *which,
 * which may be NULL), else 0. */
int vo_band_containing(const vo_band *bands, size_t nbands, double f, size_t *which);

/* vo_travel_used: the signed utilisation of deflection d (m) on axis a: d / hi for d >= 0,
 * -d / lo (negative: the negative side) for d < 0; 0 when that side has no limit (*has 0). */
double vo_travel_used(const vo_travel *t, int a, double d, int *has);

/* vo_mount_compression: the side of axis a (0 u, 1 v, 2 w) whose deflection compresses the
 * mount: -1 negative, +1 positive, 0 unknown (compression: per axis; default negative for
 * w, none for u and v; contract part three, "Travel sides"). */
int vo_mount_compression(const vo_mount *m, int a);

/* vo_travel_side: the name of axis a's side of sign (< 0 negative, else positive):
 * "compression" or "extension" where the compression side is known, else "-" or "+". */
const char *vo_travel_side(const vo_mount *m, int a, double sign);

/* vo_show_value: an SI value of quantity q in p's display unit (the units: block; angles
 * deg; fractions as percent); vo_show_unit: that unit's symbol ("mm", "N/mm", "deg", "%";
 * "" for plain numbers); vo_show: "12.3 mm" into buf with prec significant digits, -0
 * printed as 0 (model/display.c). */
double vo_show_value(const vibopt_problem *p, vo_quantity q, double si);
const char *vo_show_unit(const vibopt_problem *p, vo_quantity q);
const char *vo_show(char *buf, size_t len, const vibopt_problem *p, vo_quantity q, double si,
                    int prec);

/* A link's geometry from its two bushings' positions (contract 10.5): the body's COG at the
 * midpoint, both bushings' u along the rod (from -> to) and, for the slender rod's default
 * inertia (b->link_rod), m L^2 / 12 across and m r^2 / 2 about the rod (r = 10 mm). Returns
 * the length L (0: the ends coincide, nothing changed) (model/body.c). */
#define VO_LINK_RADIUS 0.010  /* m: the default inertia's rod radius */
double vo_link_place(vo_body *b, vo_mount *from, vo_mount *to);

/* vo_body_mount_rms: L, the RMS distance from body b's COG of the mounts attached to it
 * (either end); 0 when it has none (model/body.c). */
double vo_body_mount_rms(const vibopt_problem *p, size_t b);

/* vo_state_of: the load case whose equilibrium an analysis with reference r runs at
 * (VO_NONE: none, the problem as written): r's own, else p's operating_point. */
size_t vo_state_of(const vibopt_problem *p, const vo_state_ref *r);

/* vo_state_name: load case load's name, "none" for VO_NONE (static text or p's). */
const char *vo_state_name(const vibopt_problem *p, size_t load);

/* vo_problem_has_states: 1 when some analysis (the modes, a shock, a harmonic) runs at
 * another operating point than the top-level one (contract 11.1). */
int vo_problem_has_states(const vibopt_problem *p);

/* vo_plausibility: warn (p->warnings) about the classic slips a valid file can still hold:
 * millimetres or N/mm read as metres or N/m, rpm read as Hz, a mass in tonnes, inertia in
 * kg mm^2, gravity pointing up. VIBOPT_ENOMEM is the only failure (model/plausible.c). */
vibopt_status vo_plausibility(vibopt_problem *p);

/* DOF label "body.x" etc. into buf (size >= 64+8). */
void vo_dof_label(const vibopt_problem *p, size_t dof, char *buf, size_t len);

/* Rotation T = Rz(c) Ry(b) Rx(a) (row-major 3x3; columns are u v w). */
void vo_rotation(const double abc[3], double T[9]);

/* "x" "y" "z" "rx" "ry" "rz". */
extern const char *const vo_dof_names[6];

/* vo_mount_take_part: what choosing catalogue part q does to mount m (README 'Catalogue'):
 * q's rates, and its damping, travel, curves, dynamic forms, rotational rates and attachment
 * where q has them. The curves' and forms' tables are q's, shared, not copied: use it on working copies of mounts that free no tables (the
 * optimiser's base mounts, a view's mounts), never on a problem's own mounts. */
void vo_mount_take_part(vo_mount *m, const vo_part *q);
/* vo_mount_take_rotational: the part's rotational rates on m (q->has_rotational). */
void vo_mount_take_rotational(vo_mount *m, const vo_part *q);

/* A view of p with its own copy of the mounts array (names shared, not owned), for
 * the optimiser to move mounts without touching p. Free with vibopt_problem_free. */
vibopt_problem *vo_problem_view(const vibopt_problem *p);

#endif
