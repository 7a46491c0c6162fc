/* model/spec.h: what a mount's supplier specifies at given frequencies (contract 10.7): the
 * idle firing frequency, the spec_frequencies and an axis' complex rate there. */
#ifndef VO_SPEC_H
#define VO_SPEC_H

#include <stddef.h>
#include "model/problem_impl.h"

/* vo_idle_firing_hz: the engine's idle firing frequency into *f (Hz): the firing order
 * cylinders x 2 / strokes times the low end of engine.idle (the idle speed itself; the
 * range's top end is a raised idle). 0 when p has no engine block or no idle speed (then
 * *f is left alone), else 1. */
int vo_idle_firing_hz(const vibopt_problem *p, double *f);

/* vo_spec_frequencies: spec_frequencies as written, else the default: the idle firing
 * frequency (when there is one) and 100 Hz, ascending and without a repeat. Fills out
 * (VO_SPEC_MAX room) and returns how many (>= 1). */
size_t vo_spec_frequencies(const vibopt_problem *p, double out[VO_SPEC_MAX]);

/* An axis' complex rate at one frequency. */
typedef struct vo_axis_rate {
    double re, im;        /* N/m: k* = re + i im */
    double storage;       /* N/m: Re k*, the storage rate */
    double mag;           /* N/m: |k*| */
    double angle;         /* rad: the loss angle arg k*; NAN when k* = 0 (no rate, no angle) */
} vo_axis_rate;

/* vo_axis_rate_at: axis a (0 u, 1 v, 2 w) of mount m at f (Hz >= 0) about tangent rate kt
 * (N/m): k* = kt g(f) (contract part three) on an axis with a dynamic form, else
 * kt (1 + i eta) with the mount's loss factor (as the harmonic responses use it). */
void vo_axis_rate_at(const vo_mount *m, int a, double kt, double f, vo_axis_rate *out);

#endif
