/* model/units.h: physical quantities, unit suffixes and their conversion to SI (internal). */
#ifndef VO_UNITS_H
#define VO_UNITS_H

#include <stddef.h>
#include "vibopt/status.h"

/* The quantities a problem-file number can have. VO_Q_NONE is dimensionless (no unit). */
typedef enum vo_quantity {
    VO_Q_NONE,
    VO_Q_LENGTH,
    VO_Q_MASS,
    VO_Q_FORCE,
    VO_Q_MOMENT,
    VO_Q_STIFFNESS,
    VO_Q_ROT_STIFFNESS,
    VO_Q_DAMPING,
    VO_Q_INERTIA,
    VO_Q_ACCELERATION,
    VO_Q_TIME,
    VO_Q_FREQUENCY,
    VO_Q_ANGLE,
    VO_Q_PERCENT,
    VO_Q_UNBALANCE,
    VO_Q_ROT_DAMPING,     /* N m s/rad (contract 10.4) */
    VO_NQUANTITIES
} vo_quantity;

/* Default unit of each quantity for bare numbers: SI, except angles (deg). */
typedef struct vo_units {
    double scale[VO_NQUANTITIES];       /* SI value of 1 default unit */
    const char *name[VO_NQUANTITIES];   /* its symbol (static), e.g. "mm" */
} vo_units;

/* Length of the error buffers the functions below fill. */
#define VO_UNITS_ERR_MAX 256

/* vo_units_init: the built-in defaults (SI; angle deg; percent as a fraction). */
void vo_units_init(vo_units *u);

/* vo_quantity_name: "length", "stiffness", ... (static text, for messages). */
const char *vo_quantity_name(vo_quantity q);

/* vo_quantity_a: the name with its article, "a length", "an angle" (static text). */
const char *vo_quantity_a(vo_quantity q);

/* vo_quantity_units: the accepted units of q separated by spaces (static text). */
const char *vo_quantity_units(vo_quantity q);

/* vo_quantity_from_key: the quantity a `units:` block key names (length mass force moment
 * stiffness rotational_stiffness damping inertia acceleration time frequency angle unbalance
 * rotational_damping);
 * VO_NQUANTITIES when key is not one of them. */
vo_quantity vo_quantity_from_key(const char *key);

/* vo_units_set_default: make unit (e.g. "mm", "N s/mm") the default of q in u.
 * Returns VIBOPT_OK or VIBOPT_EINPUT with a message (no location) in err. */
vibopt_status vo_units_set_default(vo_units *u, vo_quantity q, const char *unit, size_t len,
                                   char err[VO_UNITS_ERR_MAX]);

/* vo_units_lookup: SI value of one unit of q written as unit[0..len) (spaces between
 * factors may stand for '*'). Returns 1 and sets *scale when known for q, else 0. */
int vo_units_lookup(vo_quantity q, const char *unit, size_t len, double *scale);

/* vo_units_parse: convert text[0..len) ("150 N/mm", "-9.80665", "1e3 N*m", "15%", "12 deg")
 * to SI for quantity q; a bare number is in u's default unit of q (u NULL: built-in defaults).
 * Rejects NaN, infinities, overflow, trailing junk and units of another quantity.
 * Returns VIBOPT_OK, or VIBOPT_EINPUT with a message (no location) in err. */
vibopt_status vo_units_parse(const vo_units *u, vo_quantity q, const char *text, size_t len,
                             double *out, char err[VO_UNITS_ERR_MAX]);

/* vo_units_plausible: 1 when v (SI) of quantity q is within the plausibility limits (vibopt(5),
 * "Plausibility limits"): |v| at most the quantity's ceiling (key, the last key of the value's
 * path, may tighten it: "ratio", "loss_factor"; NULL: none) and, when v != 0, at least its
 * floor. Else 0 with the reason in why (len bytes). */
int vo_units_plausible(vo_quantity q, const char *key, double v, char *why, size_t len);

/* vo_units_number: parse a plain finite decimal number filling all of text[0..len)
 * (surrounding blanks allowed). Returns 1 and sets *out on success, else 0. */
int vo_units_number(const char *text, size_t len, double *out);

#endif
