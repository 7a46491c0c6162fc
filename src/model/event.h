/* model/event.h: drive events (contract 11.2): a crank-torque history or an engine-order
 * excitation over a speed profile, applied about the engine's crank axis from the
 * equilibrium of a start load case (internal). */
#ifndef VO_MODEL_EVENT_H
#define VO_MODEL_EVENT_H

#include <stddef.h>
#include "model/problem_impl.h"

typedef enum vo_event_kind {
    VO_EVENT_TORQUE,      /* crank_torque: [[t, M], ...] over time */
    VO_EVENT_ORDER        /* order + speed: [[t, rpm], ...] + crank_torque amplitude over rpm */
} vo_event_kind;

/* One entry of events: (README 'Drive events'), SI. */
typedef struct vo_event {
    char *name;           /* unique among the events */
    vo_event_kind kind;
    size_t body;          /* the body the crank moment acts on (default the engine's) */
    size_t start;         /* load case it starts from at rest; VO_NONE: from rest unloaded */
    int start_given;      /* 1: start: was written (a load case or none) */
    size_t op;            /* its operating point (contract 11.1): operating_point:, default
                           * the top-level one; VO_NONE: none. The default of start. */
    double duration;      /* s, > 0 */
    double step;          /* s: output_step of event-NAME.csv (default 1 ms) */
    double order;         /* order events: > 0 */
    size_t ntorque;       /* rows of crank_torque (torque: over time; order: over speed) */
    double *torque_x;     /* s (torque) or rev/s (order), strictly increasing */
    double *torque_m;     /* N m */
    size_t nspeed;        /* order events: rows of speed */
    double *speed_t;      /* s, from 0, strictly increasing */
    double *speed_n;      /* rev/s (rpm / 60) */
    double *data;         /* the one block the four tables point into (owned) */
    vo_loc loc;           /* the event's list item */
} vo_event;

/* vo_event_torque_at: the table (x, m) of n rows at x, linear between rows, the end rows'
 * values held outside. */
double vo_event_table(const double *x, const double *m, size_t n, double at);

/* vo_event_speed: engine speed (rev/s) of an order event at t; vo_event_angle: the crank
 * angle theta(t) = integral of 2 pi n dt from 0 (rad), exact for the piecewise-linear
 * speed (each segment in closed form); vo_event_moment: the crank moment M(t) (N m) of
 * either kind. */
double vo_event_speed(const vo_event *e, double t);
double vo_event_angle(const vo_event *e, double t);
double vo_event_moment(const vo_event *e, double t);

/* vo_events_alloc: the table block of e for nt torque rows and ns speed rows (zeroed);
 * 0 when out of memory. */
int vo_event_alloc(vo_event *e, size_t nt, size_t ns);

/* vo_event_list_free: releases n events and the array; vo_event_list_copy: a deep copy (NULL
 * with *ok = 0 when out of memory; n = 0 gives NULL with *ok untouched). */
void vo_event_list_free(vo_event *e, size_t n);
vo_event *vo_event_list_copy(const vo_event *e, size_t n, int *ok);

#endif
