/* vibopt/correlate.h: correlation of computed modes with measured ones (contract 12.3): the
 * MAC matrix, the pairing and the frequency errors. */
#ifndef VIBOPT_CORRELATE_H
#define VIBOPT_CORRELATE_H

#include <stddef.h>
#include "vibopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* vibopt_mac: |a.b|^2 / ((a.a)(b.b)) with the plain inner product over n DOF values (not
 * mass-weighted); in [0, 1]; NaN when a or b is all zero (no MAC) or NULL. */
VIBOPT_API double vibopt_mac(const double *a, const double *b, size_t n);

/* A correlation: per measured mode (in the given order) its computed partner. Threads: read
 * only once made; any number of threads may read one (libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_correlation {
    size_t nmeasured, ncomputed, ndof;
    int has_shapes;       /* 1: paired by MAC, 0: by frequency order */
    double *mac;          /* nmeasured x ncomputed, row-major (NULL without shapes) */
    size_t *pair;         /* nmeasured: the computed mode's number (1-based, in frequency
                           * order, as results.json's mode) */
    double *measured_hz;  /* nmeasured */
    double *computed_hz;  /* nmeasured: the partner's frequency */
    double *error_pct;    /* nmeasured: 100 (f_computed - f_measured) / f_measured */
    double *pair_mac;     /* nmeasured: MAC of the pair (NULL without shapes) */
} vibopt_correlation;

/* vibopt_correlate: nm measured modes (meas_hz > 0; meas_shape nm x ndof row-major, or NULL)
 * against nc >= nm computed modes in ascending frequency (calc_hz; calc_shape ndof x nc with
 * column r mode r, as vibopt_modes.shape). With shapes the pairs are chosen greedily: the
 * largest MAC left in the matrix pairs its measured and computed mode, both leave, and so on
 * (ties: the lower measured, then the lower computed index); a measured mode whose shape
 * has no MAC is an error. Without shapes the k-th lowest measured frequency pairs with the
 * k-th computed mode. Returns a new correlation (free with vibopt_correlation_free), or NULL
 * with the reason in msg (msglen bytes; msg may be NULL) for bad arguments or no memory. */
VIBOPT_API vibopt_correlation *vibopt_correlate(size_t ndof, size_t nm, const double *meas_hz,
                                                const double *meas_shape, size_t nc,
                                                const double *calc_hz,
                                                const double *calc_shape, char *msg,
                                                size_t msglen);

VIBOPT_API void vibopt_correlation_free(vibopt_correlation *c);

#ifdef __cplusplus
}
#endif

#endif
