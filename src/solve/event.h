/* solve/event.h: drive events (contract 11.2) integrated in time on the full mount laws
 * from the equilibrium of their start load case, by the nonlinear shock's integrator
 * (solve/shock_nl.c) with a crank moment in place of the base pulse (internal). */
#ifndef VO_SOLVE_EVENT_H
#define VO_SOLVE_EVENT_H

#include "vibopt/assemble.h"
#include "vibopt/static.h"
#include "model/problem_impl.h"
#include "model/event.h"

/* One mount's peaks over an event; deflections and travel on the total deflection (the
 * start equilibrium's plus the motion). */
typedef struct vo_event_mount {
    double peak_force[3];        /* N: largest |elastic + damping force| per local axis */
    double time_of_force[3];     /* s */
    double peak_travel_used[3];  /* signed utilisation (6.1) of the extreme total deflection
                                  * that uses most travel; 0 where the axis has no limit */
    double time_of_travel[3];    /* s: when that extreme is reached */
    int has_travel[3];           /* 1: that extreme's side has a limit */
    double total_max[3], total_min[3];     /* m: extreme total deflections */
    double time_of_max[3], time_of_min[3]; /* s */
    double start[3];             /* m: local deflection at the start equilibrium */
} vo_event_mount;

/* One body's peaks, of its motion relative to the start equilibrium. */
typedef struct vo_event_body {
    double peak_translation[3];  /* m: max |x|, |y|, |z| */
    double time_of_translation[3];
    double peak_rotation[3];     /* rad: max |rx|, |ry|, |rz| */
    double time_of_rotation[3];
} vo_event_body;

typedef struct vo_event_result {
    int valid;                   /* 1 once the event has run for the last design */
    double t_end, dt_output;     /* s: duration, CSV step */
    size_t steps;                /* the integrator's internal steps */
    double max_travel_used;      /* max |peak_travel_used| over mounts and axes (0: none) */
    vo_event_mount *mounts;      /* nmounts */
    vo_event_body *bodies;       /* nbodies */
} vo_event_result;

typedef struct vo_events vo_events;

/* vo_events_create: workspace for the events of p (NULL when p has none or out of memory);
 * p is borrowed for its sizes and tables. */
vo_events *vo_events_create(const vibopt_problem *p);
void vo_events_free(vo_events *ev);

/* vo_events_run: every event of full (the design analysed: its laws, loads and events)
 * whose operating point (vo_event.op, contract 11.1) is state (a load case, VO_NONE: none),
 * with the mass and damping of sys, assembled from plan (full linearised at that state, or
 * the shocks' dynamic-rate view of it at the state's lowest mode), lin the problem plan was
 * made from (full linearised there: its rates are the tangents the dynamic ratios were
 * applied to), each from its start equilibrium in stat (run on full). The events of other
 * states keep their results (each state has its own workspace). The message goes to
 * errmsg (VO_ERRMSG_MAX). */
vibopt_status vo_events_run(vo_events *ev, const vibopt_problem *full, size_t state,
                            const vibopt_problem *lin, const vibopt_problem *plan,
                            const vibopt_system *sys, const vibopt_static *stat,
                            char *errmsg);

/* vo_events_plan + vo_events_run_one: the same in two steps, for a caller that needs only
 * some events (the optimiser's constraints): plan the state's workspace once per design,
 * then run event idx (one of that state's). */
vibopt_status vo_events_plan(vo_events *ev, const vibopt_problem *full, size_t state,
                             const vibopt_problem *plan, const vibopt_system *sys, char *errmsg);
vibopt_status vo_events_run_one(vo_events *ev, const vibopt_problem *lin,
                                const vibopt_problem *plan, const vibopt_static *stat,
                                size_t idx, char *errmsg);

/* vo_events_get: event i's result (NULL when out of range). */
const vo_event_result *vo_events_get(const vo_events *ev, size_t i);

/* vo_events_rows: event i's rows (*nrows): at row r the time, every DOF's motion relative
 * to the start (n), every mount axis' total local deflection (3 nmounts) and the force it
 * puts on its first end, -(elastic + damping) (3 nmounts); into row (1 + n + 6 nmounts).
 * Returns the row count; 0 when the event has not run. */
size_t vo_events_nrows(const vo_events *ev, size_t i);
void vo_events_row(const vo_events *ev, size_t i, size_t r, double *row);

#endif
