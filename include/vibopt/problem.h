/* vibopt/problem.h: loading and validating a .problem file into a vibopt_problem. */
#ifndef VIBOPT_PROBLEM_H
#define VIBOPT_PROBLEM_H

#include <stddef.h>
#include <stdio.h>
#include "vibopt/status.h"

/* A validated problem: bodies, mounts, analyses and design, all in SI. Opaque. */
typedef struct vibopt_problem vibopt_problem;

/* vibopt_problem_create: an empty problem; NULL when out of memory. */
VIBOPT_API vibopt_problem *vibopt_problem_create(void);

/* vibopt_problem_free: releases p and all it owns; NULL is allowed. */
VIBOPT_API void vibopt_problem_free(vibopt_problem *p);

/* vibopt_problem_load: read and validate the problem file at path into p (which must be
 * empty). Returns VIBOPT_OK, or VIBOPT_EINPUT / VIBOPT_EIO with vibopt_errmsg(p) set to
 * "FILE:LINE:COLUMN: key.path: message". path is borrowed. */
VIBOPT_API vibopt_status vibopt_problem_load(vibopt_problem *p, const char *path);

/* vibopt_problem_load_string: as vibopt_problem_load but from memory; filename is used in
 * messages and to resolve relative paths (tables). Both borrowed. */
VIBOPT_API vibopt_status vibopt_problem_load_string(vibopt_problem *p, const char *text,
                                                    size_t len, const char *filename);

/* vibopt_errmsg: the last error message of p (owned by p; "" when none). */
VIBOPT_API const char *vibopt_errmsg(const vibopt_problem *p);

/* The problem's name (owned by p). */
VIBOPT_API const char *vibopt_problem_name(const vibopt_problem *p);

/* Number of DOFs, 6 per body. */
VIBOPT_API size_t vibopt_problem_dofs(const vibopt_problem *p);

/* 1 when the file has a design: section (vibopt then optimises). */
VIBOPT_API int vibopt_problem_has_design(const vibopt_problem *p);

/* vibopt_problem_describe: one line "FILE: NAME: ok: N bodies, M mounts, ..." on out, for
 * --check (defined with the other printers in src/output/summary.c). */
VIBOPT_API void vibopt_problem_describe(const vibopt_problem *p, FILE *out);

/* Plausibility warnings of the last load ("FILE:LINE:COLUMN: key: text", owned by p):
 * values that are valid but look like a slip (mm read as m, rpm read as Hz, ...). */
VIBOPT_API size_t vibopt_problem_warning_count(const vibopt_problem *p);
VIBOPT_API const char *vibopt_problem_warning(const vibopt_problem *p, size_t i);

#endif
