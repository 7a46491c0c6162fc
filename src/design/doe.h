/* design/doe.h: the design of experiments spread by an executor (internal: the run pipeline
 * gives it the MPI ranks too). */
#ifndef VO_DESIGN_DOE_H
#define VO_DESIGN_DOE_H

#include "vibopt/doe.h"
#include "core/parallel.h"

/* vo_doe_run: vibopt_doe_run on ex's threads and processes (every rank makes the call and
 * gets the same result). */
vibopt_status vo_doe_run(vibopt_doe *d, const vo_exec *ex);

#endif
