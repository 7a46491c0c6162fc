/* model/law.h: a mount axis' force-deflection law (README 'Force-deflection curves').
 * The law is kept as written; a design variable that moves the axis' rate scales the whole
 * law's forces by k / k_ref (contract 6.1), so one evaluation serves every design. */
#ifndef VO_LAW_H
#define VO_LAW_H

#include <stddef.h>

typedef enum vo_law_kind {
    VO_LAW_LINEAR = 0,    /* f = k d (no curve given) */
    VO_LAW_TABLE,         /* piecewise linear through [d, f] points, end segments extended */
    VO_LAW_SNUBBER        /* f = k d + rate max(0, d - gap_hi) + rate min(0, d - gap_lo) */
} vo_law_kind;

typedef struct vo_law {
    vo_law_kind kind;     /* LINEAR when the axis has no curve */
    size_t npts;          /* table: points (>= 2, one of them [0, 0]) */
    double *d, *f;        /* table: m and N, strictly increasing; owned by the problem */
    double gap_lo, gap_hi; /* snubber: m, gap_lo < 0 < gap_hi */
    double rate;          /* snubber: N/m added beyond the gap */
    double k_ref;         /* N/m: the axis' stiffness as written (the law's slope at 0) */
    int line, col;        /* where the curve was written (0 = none) */
} vo_law;

/* vo_law_force: the restoring force f(d) (N) of an axis with law L whose rate is now k
 * (N/m); its slope df/dd into *tangent when tangent != NULL. LINEAR: k d and k. At a table
 * point the slope of the segment on the side d moves into is ambiguous: the right-hand
 * segment's slope is returned, except at d = 0 where it is the mean of the two (the rate the
 * curve was checked against). */
double vo_law_force(const vo_law *L, double k, double d, double *tangent);

/* vo_law_slope0: the table's slope at 0 (the mean of the two segments meeting there), the
 * snubber's and linear law's k_ref. */
double vo_law_slope0(const vo_law *L);

/* vo_law_copy: *dst = *src with dst owning copies of the table's points; 0 when out of
 * memory (dst then owns no points and is LINEAR), else 1. dst must not own points. */
int vo_law_copy(vo_law *dst, const vo_law *src);

/* vo_law_free: frees a table's points (the law itself is embedded in its mount). */
void vo_law_free(vo_law *L);

#endif
