/* solve/modal_impl.h: the modal solve in two steps, for the objective's loops (internal). */
#ifndef VO_MODAL_IMPL_H
#define VO_MODAL_IMPL_H

#include "vibopt/modal.h"

/* vo_modal_run_fast: frequencies and mass-normalised phi only (no KED, shapes, labels or
 * degenerate alignment); for objective loops that need only some. */
vibopt_status vo_modal_run_fast(vibopt_modal *w, const vibopt_system *s);

/* vo_modal_finish: after a successful vo_modal_run_fast, compute shapes, KED, labels and
 * alignment (does nothing when the modes are not valid). */
void vo_modal_finish(vibopt_modal *w, const vibopt_system *s);

/* vo_modal_result: w's result, writable (solve/modal_dynamic.c assembles its modes there
 * column by column, then calls vo_modal_finish). */
vibopt_modes *vo_modal_result(vibopt_modal *w);

#endif
