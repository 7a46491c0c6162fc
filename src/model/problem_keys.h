/* model/problem_keys.h: the table of numeric keys (model/problem_keys.c) that
 * vibopt_problem_get / _set read and write and the text writer (model/problem_text.c)
 * writes back into the problem's text. Internal. */
#ifndef VO_PROBLEM_KEYS_H
#define VO_PROBLEM_KEYS_H

#include <stddef.h>
#include "model/problem_impl.h"

/* Which part of the file a key's item lives in. */
typedef enum vo_key_sec { VO_SEC_TOP, VO_SEC_BODY, VO_SEC_MOUNT, VO_SEC_LOAD, VO_SEC_TOL } vo_key_sec;

/* Every numeric key (the index into vo_key_rows). */
typedef enum vo_key_id {
    VO_KEY_GRAVITY,
    VO_KEY_MASS, VO_KEY_COG, VO_KEY_INERTIA,
    VO_KEY_POSITION, VO_KEY_ORIENTATION, VO_KEY_STIFFNESS, VO_KEY_DAMPING, VO_KEY_LOSS_FACTOR,
    VO_KEY_TRAVEL, VO_KEY_ROT_STIFFNESS, VO_KEY_ROT_DAMPING, VO_KEY_ATT_STIFFNESS,
    VO_KEY_ATT_DAMPING,
    VO_KEY_FORCE, VO_KEY_MOMENT, VO_KEY_CRANK_TORQUE,
    VO_KEY_TOL_STIFFNESS, VO_KEY_TOL_MASS, VO_KEY_TOL_INERTIA, VO_KEY_TOL_POSITION,
    VO_KEY_TOL_ORIENTATION, VO_KEY_TOL_COG,
    VO_NKEYS
} vo_key_id;

#define VO_KEY_NMAX 9          /* most numbers of a key (the inertia tensor) */
#define VO_KEY_TEXT_MAX 256    /* longest key text built for a message */

enum { VO_KEY_NONNEG = 1, VO_KEY_POS = 2 };

typedef struct vo_key_row {
    vo_key_id id;
    vo_key_sec sec;
    const char *name;     /* the key below the item, as the file writes it */
    size_t n;             /* how many numbers */
    vo_quantity q;        /* their quantity (plausibility limits, the unit written) */
    unsigned flags;       /* VO_KEY_NONNEG, VO_KEY_POS */
} vo_key_row;

extern const vo_key_row vo_key_rows[VO_NKEYS];

/* vo_key_lookup: the row and item of key; VIBOPT_EARG with a message on p otherwise. */
vibopt_status vo_key_lookup(vibopt_problem *p, const char *key, const vo_key_row **row,
                            size_t *item);

/* vo_key_check: v (r->n numbers) may be row r of item i: VIBOPT_OK or VIBOPT_EARG with the
 * message on p naming key. */
vibopt_status vo_key_check(vibopt_problem *p, const vo_key_row *r, size_t i, const double *v,
                           const char *key);

/* The name of item i of a section's list (NULL for the top level and tolerances). */
const char *vo_key_item_name(const vibopt_problem *p, vo_key_sec sec, size_t i);

/* vo_key_changes: call fn for every value of p that differs from its snapshot (row, item,
 * the values now), after one call per mount whose catalogue part was chosen since (row and
 * v NULL). Stops at fn's first non-zero return and returns it; -1 without a snapshot that
 * matches p's lists. */
typedef int (*vo_key_change_fn)(void *user, const vibopt_problem *p, const vo_key_row *row,
                                size_t item, const double *v);
int vo_key_changes(const vibopt_problem *p, vo_key_change_fn fn, void *user);

#endif
