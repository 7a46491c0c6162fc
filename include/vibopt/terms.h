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
/* One row per term: its enum value, its key (design.objective.KEY), the one option key it
 * takes besides weight (NULL: none), its label and unit (reports, study axes). The rest of
 * a term (what it needs, how it is evaluated, what it is relative to) is its file in the
 * library, src/design/term_KEY.c; a new term is a row here and that file (the compiler and
 * the linker name whatever else must handle it). */
#define VIBOPT_TERM_LIST(X)                                                                 \
    X(VIBOPT_TERM_DECOUPLING, decoupling, "dofs", "decoupling term, 1 - energy fraction", "-") \
    X(VIBOPT_TERM_CENTER_OF_STIFFNESS, center_of_stiffness, NULL,                           \
      "centre-of-stiffness offset / mount radius", "-")                                      \
    X(VIBOPT_TERM_TILT, tilt, "load", "tilt term, static tilt / 1 deg", "-")                 \
    X(VIBOPT_TERM_FREQUENCY_PLACEMENT, frequency_placement, "avoid",                         \
      "frequency placement term", "-")                                                       \
    X(VIBOPT_TERM_SHOCK_DEFLECTION, shock_deflection, "shock",                               \
      "shock term, peak deflection / travel", "-")                                           \
    X(VIBOPT_TERM_TRANSMISSIBILITY, transmissibility, "harmonic",                            \
      "transmissibility term, force ratio", "-")                                             \
    X(VIBOPT_TERM_TRA_ALIGNMENT, tra_alignment, NULL, "TRA alignment term, angle / 10 deg",  \
      "-")                                                                                   \
    X(VIBOPT_TERM_ISOLATION, isolation, "harmonic",                                          \
      "isolation term, rms ground force / as written", "-")

typedef enum vibopt_term {
#define VIBOPT_X_TERM(id, key, option, label, unit) id,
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
    X(VIBOPT_CONS_TRANSMITTED_FORCE, "transmitted_force")

typedef enum vibopt_cons {
#define VIBOPT_X_CONS(id, name) id,
    VIBOPT_CONS_LIST(VIBOPT_X_CONS)
#undef VIBOPT_X_CONS
    VIBOPT_NCONS
} vibopt_cons;

/* Term / constraint key names ("decoupling", ...); static text, "" when out of range. */
VIBOPT_API const char *vibopt_term_name(int term);
VIBOPT_API const char *vibopt_constraint_name(int cons);

/* vibopt_term_label, vibopt_term_unit: a term's label ("tilt term, static tilt / 1 deg")
 * and unit ("-": every term is dimensionless), as reports and study axes show them; static
 * text, "" when out of range. */
VIBOPT_API const char *vibopt_term_label(int term);
VIBOPT_API const char *vibopt_term_unit(int term);

#ifdef __cplusplus
}
#endif

#endif
