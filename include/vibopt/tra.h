/* vibopt/tra.h: the torque roll axis (TRA) of the powertrain body and the mode that a crank
 * torque excites most (README, "Torque roll axis"). */
#ifndef VIBOPT_TRA_H
#define VIBOPT_TRA_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/modal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The TRA of one body and its roll mode; SI (m, rad, Hz). */
typedef struct vibopt_tra {
    size_t body;             /* the powertrain body (engine.body, default the first) */
    double crank_axis[3];    /* e_c, unit (engine.crank_axis, default x) */
    double direction[3];     /* unit J^-1 e_c (J about the COG), direction . e_c > 0 */
    double angle_to_crank;   /* rad, between direction and e_c */
    size_t roll_mode;        /* the number (1-based, as results.json's roll_mode) of the mode
                              * with the largest eta_r^2, eta_r = phi_r^T T (phi
                              * mass-normalised, T a unit crank torque on the body); 0: none
                              * (not computed, or no mode is excited: the roll mode's
                              * figures below are then NaN) */
    double roll_mode_frequency_hz;
    double torque_decoupling;/* max_r eta_r^2 / sum_r eta_r^2, in (0, 1] */
    double mode_axis[3];     /* unit rotation of the body in the roll mode, signed like
                              * direction */
    double roll_mode_angle;  /* rad, in [0, pi/2]: between mode_axis and direction */
    double axis_offset;      /* m: distance from the COG to the roll mode's axis of rotation,
                              * |theta x u| / |theta|^2 (theta rotation, u COG translation) */
    double axis_point[3];    /* m, global: the point of that axis nearest the COG */
} vibopt_tra;

/* vibopt_tra_compute: the TRA of p's body `body` (p->engine's crank axis) from the modes m
 * of p's system (only m->n, phi and freq_hz are read, so a fast modal solve will do).
 * Writes *t; VIBOPT_EARG when body is out of range or m has no modes, and then *t holds
 * nothing: every number NaN, body VIBOPT_NOT_FOUND, roll_mode 0. Allocates nothing. */
VIBOPT_API vibopt_status vibopt_tra_compute(const vibopt_problem *p, size_t body,
                                            const vibopt_modes *m, vibopt_tra *t);

#ifdef __cplusplus
}
#endif

#endif
