/* vibopt.h: the whole public API of libvibopt.
 *
 * Arguments. Every function refuses, without reading it, a NULL pointer where its header
 * does not allow NULL, an index out of range and a number that is not finite or is outside
 * the plausibility limits the problem reader applies: a function returning vibopt_status
 * returns VIBOPT_EARG (the message on the handle when the handle itself is valid); one
 * returning a pointer returns NULL, except the *_errmsg functions, which give a static
 * text for a NULL handle; a count or flag is 0; a value (vibopt_problem_mount_get) is NaN;
 * vibopt_problem_find gives VIBOPT_NOT_FOUND; a void function does nothing; every *_free
 * accepts NULL. Nothing crashes and nothing is printed. Headers state where a function
 * differs (NULL meaning defaults, optional outputs). tests/test_args.c calls every
 * exported function so. */
#ifndef VIBOPT_H
#define VIBOPT_H

#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/modal.h"
#include "vibopt/static.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "vibopt/tra.h"
#include "vibopt/objective.h"
#include "vibopt/parallel.h"
#include "vibopt/optimize.h"
#include "vibopt/analysis.h"
#include "vibopt/robust.h"
#include "vibopt/sensitivity.h"
#include "vibopt/doe.h"
#include "vibopt/correlate.h"
#include "vibopt/results.h"
#include "vibopt/summary.h"
#include "vibopt/report.h"
#include "vibopt/run.h"
#include "vibopt/study.h"
#include "vibopt/export.h"

#endif
