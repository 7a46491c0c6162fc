/* output/results.h: the results.json writer (internal; vibopt_results_fprint is its public face). */
#ifndef VO_OUTPUT_RESULTS_H
#define VO_OUTPUT_RESULTS_H

#include "vibopt/results.h"

/* vo_results_write: DIR/results.json of run (README, "results.json"), through a temporary file and
 * a rename. VIBOPT_EIO with the message in err (VO_ERRMSG_MAX bytes) when it cannot be
 * written. */
vibopt_status vo_results_write(const vibopt_run *run, const char *dir, char *err);

#endif
