/* vibopt/problem.h: loading and validating a .problem file into a vibopt_problem. */
#ifndef VIBOPT_PROBLEM_H
#define VIBOPT_PROBLEM_H

#include <stddef.h>
#include <stdio.h>
#include "vibopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A validated problem: bodies, mounts, analyses and design, all in SI. Opaque. Threads: any
 * number of threads may read one problem at once (the handles made over it only read it); a
 * call that changes it (load, set) runs while no other thread uses it (libvibopt(3), THREAD
 * SAFETY). */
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
 * --check (defined with the other printers in src/output/summary.c); p and out borrowed. */
VIBOPT_API void vibopt_problem_describe(const vibopt_problem *p, FILE *out);

/* Plausibility warnings of the last load ("FILE:LINE:COLUMN: key: text", owned by p):
 * values that are valid but look like a slip (mm read as m, rpm read as Hz, ...). The
 * warning is NULL when i is out of range. */
VIBOPT_API size_t vibopt_problem_warning_count(const vibopt_problem *p);
VIBOPT_API const char *vibopt_problem_warning(const vibopt_problem *p, size_t i);

/* vibopt_problem_copy: a deep copy of p (a loaded problem or an optimiser's design), fully
 * independent of it: changing or freeing one never affects the other. The caller owns the
 * copy (vibopt_problem_free). NULL when out of memory. */
VIBOPT_API vibopt_problem *vibopt_problem_copy(const vibopt_problem *p);

/* --- what the problem holds ------------------------------------------------------------ */

/* The lists of a problem, in file order. */
typedef enum vibopt_item {
    VIBOPT_BODIES,
    VIBOPT_MOUNTS,
    VIBOPT_LOADS,       /* static load cases */
    VIBOPT_SHOCKS,
    VIBOPT_HARMONICS,
    VIBOPT_VARIABLES,   /* design variables (0 without a design: section) */
    VIBOPT_NITEMS
} vibopt_item;

/* Not an index: what vibopt_problem_find returns for an unknown name. */
#define VIBOPT_NOT_FOUND ((size_t)-1)

/* vibopt_problem_count: how many items of the kind `what` p has (0 for an unknown kind). */
VIBOPT_API size_t vibopt_problem_count(const vibopt_problem *p, vibopt_item what);

/* vibopt_problem_item_name: the name of item i of kind `what` (owned by p, valid while p
 * lives); NULL when i or what is out of range. */
VIBOPT_API const char *vibopt_problem_item_name(const vibopt_problem *p, vibopt_item what,
                                                size_t i);

/* vibopt_problem_find: the index of the item of kind `what` called name (borrowed), or
 * VIBOPT_NOT_FOUND. */
VIBOPT_API size_t vibopt_problem_find(const vibopt_problem *p, vibopt_item what,
                                      const char *name);

/* vibopt_problem_dof_label: the label of DOF k ("engine.rz": body name, then x y z rx ry rz;
 * DOFs are 6 per body in body order) into buf of size len (truncated, always terminated
 * when len > 0). Returns the label's full length like snprintf, 0 when k >= dofs. */
VIBOPT_API size_t vibopt_problem_dof_label(const vibopt_problem *p, size_t k, char *buf,
                                           size_t len);

/* --- mount parameters, in SI ----------------------------------------------------------- */

/* A mount's parameters: position (m, global), orientation angles (rad; the local axes are
 * the columns of Rz(c) Ry(b) Rx(a)), stiffness (N/m) and viscous damping (N s/m) along the
 * local u v w, the hysteretic loss factor, and the travel (m; NaN where none is given). */
typedef enum vibopt_mount_param {
    VIBOPT_MOUNT_X, VIBOPT_MOUNT_Y, VIBOPT_MOUNT_Z,
    VIBOPT_MOUNT_A, VIBOPT_MOUNT_B, VIBOPT_MOUNT_C,
    VIBOPT_MOUNT_KU, VIBOPT_MOUNT_KV, VIBOPT_MOUNT_KW,
    VIBOPT_MOUNT_CU, VIBOPT_MOUNT_CV, VIBOPT_MOUNT_CW,
    VIBOPT_MOUNT_LOSS_FACTOR,
    VIBOPT_MOUNT_TRAVEL_U, VIBOPT_MOUNT_TRAVEL_V, VIBOPT_MOUNT_TRAVEL_W,
    VIBOPT_MOUNT_NPARAMS
} vibopt_mount_param;

/* vibopt_problem_mount_get: parameter `what` of mount m, SI; NAN when m or what is out of
 * range. */
VIBOPT_API double vibopt_problem_mount_get(const vibopt_problem *p, size_t m,
                                           vibopt_mount_param what);

/* vibopt_problem_mount_set: set parameter `what` of mount m to value (SI), as if the file
 * had said so. Checked as the file is: finite; stiffness, damping and loss factor >= 0 with
 * not all three stiffnesses zero; travel > 0. Setting a stiffness or damping drops the
 * mount's catalogue part (it no longer describes the mount). The reader's plausibility
 * limits hold too (vibopt(5), "Plausibility limits": a position within 1 km, a stiffness at
 * most 1e13 N/m, a loss factor at most 10, ...). Only mount m changes: a mirror partner
 * that a design variable links to it stays where it is (vibopt_problem_variable_set moves
 * them together; the variable takes the new value as its start only while every mount it
 * links still agrees). Returns VIBOPT_OK, or
 * VIBOPT_EARG with vibopt_errmsg(p) saying what was wrong (p unchanged). Analyses and
 * optimisers created from p read the new value at their next run (optimisers: the next
 * vibopt_optimize_create). */
VIBOPT_API vibopt_status vibopt_problem_mount_set(vibopt_problem *p, size_t m,
                                                  vibopt_mount_param what, double value);

/* vibopt_problem_mount_bodies: the bodies mount m joins, as indices into VIBOPT_BODIES (the
 * names results.json's design.mounts[].body and .to give): *body the body it carries (its
 * body:; for a link's mounts LINK.from and LINK.to the link's own body, contract 10.5) and
 * *to the other side's (its to:; for LINK.from the body the link's from: names, for
 * LINK.to the one its to: names), VIBOPT_NOT_FOUND for the ground. VIBOPT_OK, or
 * VIBOPT_EARG when m is out of range (message on p, written as vibopt_problem_get's). */
VIBOPT_API vibopt_status vibopt_problem_mount_bodies(const vibopt_problem *p, size_t m,
                                                     size_t *body, size_t *to);

/* vibopt_mount_param_name: "position.x", "stiffness.w", ... (static); NULL when out of
 * range. */
VIBOPT_API const char *vibopt_mount_param_name(vibopt_mount_param what);

/* --- every model quantity by name, and the problem as a file ---------------------------- */

/* Keys name a quantity as the problem file does, list items by name or index, as study
 * variants' set: keys: "bodies[engine].mass", "mounts[front-left].stiffness",
 * "loads[weight].force" (load_cases[..] is the same list), "tolerances.position",
 * "gravity". libvibopt(3), "KEYS", lists the numeric keys, their counts and SI units. */

/* vibopt_problem_get: the numbers of the numeric quantity at key, SI: writes min(n, cap)
 * of them to v (NULL when cap is 0) and n to *count. VIBOPT_EARG for an unknown key or an
 * item that does not exist, and for a structured key (curves, dynamic forms, ...: read
 * those with vibopt_problem_get_text); the message on p (a const handle's message buffer
 * is written like vibopt_problem_set's) names the key. */
VIBOPT_API vibopt_status vibopt_problem_get(const vibopt_problem *p, const char *key, double *v,
                                            size_t cap, size_t *count);

/* vibopt_problem_set: set the n numbers (SI) of the numeric quantity at key, checked as the
 * reader checks the file (signs, plausibility limits, a positive definite inertia, ...).
 * ONLY that item changes: no mirror partner or design variable moves it (that is
 * vibopt_problem_variable_set). A direct write, no re-read. VIBOPT_OK, or VIBOPT_EARG with
 * the message on p naming the key (p unchanged). */
VIBOPT_API vibopt_status vibopt_problem_set(vibopt_problem *p, const char *key, const double *v,
                                            size_t n);

/* vibopt_problem_set_text: set any key (curves, dynamic:, attachment:, a table, a whole
 * section, a list item) to yaml, a value as the file would write it (units allowed; "~"
 * deletes the key); the whole problem is then re-read and validated. VIBOPT_OK, or
 * VIBOPT_EINPUT / VIBOPT_EARG with p unchanged and the message "FILE:LINE:COLUMN: key:
 * ..." (the line and column of the edited text). Handles created from p (analyses,
 * optimisers) must be created again after a successful edit. */
VIBOPT_API vibopt_status vibopt_problem_set_text(vibopt_problem *p, const char *key,
                                                 const char *yaml);

/* vibopt_problem_get_text: the YAML text of key as the problem now stands (numeric changes
 * included), malloc'd: free with vibopt_free(). NULL for an unknown key (message on p). */
VIBOPT_API char *vibopt_problem_get_text(const vibopt_problem *p, const char *key);

/* vibopt_problem_add: append a list item, a mapping in YAML text ("{name: m5, body: engine,
 * ...}"), to the bodies, mounts or load cases (what: VIBOPT_BODIES, VIBOPT_MOUNTS,
 * VIBOPT_LOADS); vibopt_problem_remove: remove the item called name. The problem is re-read
 * as vibopt_problem_set_text does (p unchanged on failure; removing an item something
 * else names is refused by the reader). VIBOPT_EARG for another kind or an unknown name. */
VIBOPT_API vibopt_status vibopt_problem_add(vibopt_problem *p, vibopt_item what, const char *yaml);
VIBOPT_API vibopt_status vibopt_problem_remove(vibopt_problem *p, vibopt_item what,
                                               const char *name);

/* vibopt_problem_text: the whole problem as a file, with every change made through this API
 * or by an optimiser (p may be an optimiser's design, vibopt_optimize_design) written in:
 * SI numbers with their unit, exact to the bit. malloc'd (vibopt_free); NULL when out of
 * memory or for a problem not loaded from text (message on p). */
VIBOPT_API char *vibopt_problem_text(const vibopt_problem *p);

/* vibopt_problem_write: vibopt_problem_text into the file at path, atomically (a temporary
 * in the same directory, then a rename; a symbolic link at path is replaced, never written
 * through). The text is re-read first: a problem the reader would refuse is not written
 * (VIBOPT_EINPUT with the reader's message). Relative table paths are written absolute, so
 * the file works from any directory. VIBOPT_OK, or VIBOPT_EIO naming the file. */
VIBOPT_API vibopt_status vibopt_problem_write(const vibopt_problem *p, const char *path);

/* vibopt_problem_variable_set: set design variable i to value (SI, or the factor of a
 * stiffness.scale), the named link: every mount it targets moves, mirror images with their
 * signs, as the optimiser moves them. Checked against [min, max] and as
 * vibopt_problem_set checks each mount. A stiffness.scale multiplies the targets' rates as
 * they stand and reads 1 again afterwards (the rates are then "as written"). VIBOPT_EARG
 * with a message on p (p unchanged). */
VIBOPT_API vibopt_status vibopt_problem_variable_set(vibopt_problem *p, size_t i, double value);

/* vibopt_problem_variable_get: design variable i's value (the design as it stands); NAN when
 * i is out of range. */
VIBOPT_API double vibopt_problem_variable_get(const vibopt_problem *p, size_t i);

/* vibopt_free: frees what the library returned malloc'd (vibopt_problem_text,
 * vibopt_problem_get_text); NULL is allowed. */
VIBOPT_API void vibopt_free(void *ptr);

#ifdef __cplusplus
}
#endif

#endif
