/* vibopt/terms.h: the design section's vocabulary: objective terms and constraint kinds, with
 * their key names (the one definition the reader, the objective and every writer use). */
#ifndef VIBOPT_TERMS_H
#define VIBOPT_TERMS_H

#include "vibopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Objective terms, in the order of the design.objective keys. Each is dimensionless,
 * >= 0, and 0 is ideal, except isolation (1 for the design as written, lower is better).
 * Besides the handbook's (README 'Objective terms'):
 *   transmissibility: max over the harmonic's grid of |force passed to ground| / |applied force|
 *                     (a force or unbalance excitation only)
 *   tra_alignment:    angle between the torque roll axis and the roll mode's axis / 10 deg
 *   isolation:        rms over the harmonic's grid of the ground-mount forces (all mounts and
 *                     axes) / the same for the design as written (torque, force or unbalance) */
#define VIBOPT_TERM_LIST(X)                                  \
    X(VIBOPT_TERM_DECOUPLING, "decoupling")                   \
    X(VIBOPT_TERM_CENTER_OF_STIFFNESS, "center_of_stiffness") \
    X(VIBOPT_TERM_TILT, "tilt")                               \
    X(VIBOPT_TERM_FREQUENCY_PLACEMENT, "frequency_placement") \
    X(VIBOPT_TERM_SHOCK_DEFLECTION, "shock_deflection")       \
    X(VIBOPT_TERM_TRANSMISSIBILITY, "transmissibility")       \
    X(VIBOPT_TERM_TRA_ALIGNMENT, "tra_alignment")             \
    X(VIBOPT_TERM_ISOLATION, "isolation")

typedef enum vibopt_term {
#define VIBOPT_X_TERM(id, name) id,
    VIBOPT_TERM_LIST(VIBOPT_X_TERM)
#undef VIBOPT_X_TERM
    VIBOPT_NTERMS
} vibopt_term;

/* Constraint kinds, in the order of the design.constraints keys; each kind may be one
 * constraint or a list of them (README, "Constraints"). */
#define VIBOPT_CONS_LIST(X)                                  \
    X(VIBOPT_CONS_FREQUENCY, "frequency")                     \
    X(VIBOPT_CONS_DECOUPLING, "decoupling")                   \
    X(VIBOPT_CONS_STATIC_DEFLECTION, "static_deflection")     \
    X(VIBOPT_CONS_TILT, "tilt")                               \
    X(VIBOPT_CONS_SHOCK_DEFLECTION, "shock_deflection")     \
    X(VIBOPT_CONS_TRAVEL, "travel")                           \
    X(VIBOPT_CONS_BANDS, "bands")                             \
    X(VIBOPT_CONS_TRANSMITTED_FORCE, "transmitted_force")     \
    X(VIBOPT_CONS_ISOLATION_DB, "isolation_db")

typedef enum vibopt_cons {
#define VIBOPT_X_CONS(id, name) id,
    VIBOPT_CONS_LIST(VIBOPT_X_CONS)
#undef VIBOPT_X_CONS
    VIBOPT_NCONS
} vibopt_cons;

/* Term / constraint key names ("decoupling", ...); static text, "" when out of range. */
VIBOPT_API const char *vibopt_term_name(int term);
VIBOPT_API const char *vibopt_constraint_name(int cons);

#ifdef __cplusplus
}
#endif

#endif
