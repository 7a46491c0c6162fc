/* design/correlate.c: measured against computed modes (contract 12.3): MAC on the plain DOF
 * vector, greedy pairing by the largest MAC, frequency order without shapes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/correlate.h"

double vibopt_mac(const double *a, const double *b, size_t n)
{
    if (!a || !b)
        return NAN;
    double ab = 0, aa = 0, bb = 0;
    for (size_t k = 0; k < n; k++) {
        ab += a[k] * b[k];
        aa += a[k] * a[k];
        bb += b[k] * b[k];
    }
    if (!(aa > 0) || !(bb > 0))
        return NAN; /* no MAC */
    double m = ab * ab / (aa * bb);
    return m > 1 ? 1 : m;
}

void vibopt_correlation_free(vibopt_correlation *c)
{
    if (!c)
        return;
    free(c->mac);
    free(c->pair);
    free(c->measured_hz);
    free(c->computed_hz);
    free(c->error_pct);
    free(c->pair_mac);
    free(c);
}

static void say(char *msg, size_t len, const char *text)
{
    if (msg && len)
        snprintf(msg, len, "%s", text);
}

/* Greedy: the largest MAC among the free rows and columns, again and again. */
static void pair_by_mac(vibopt_correlation *c, unsigned char *row_used, unsigned char *col_used)
{
    size_t nm = c->nmeasured, nc = c->ncomputed;
    for (size_t step = 0; step < nm; step++) {
        size_t bi = 0, bj = 0;
        double best = -2;
        for (size_t i = 0; i < nm; i++)
            for (size_t j = 0; !row_used[i] && j < nc; j++)
                if (!col_used[j] && c->mac[i * nc + j] > best) {
                    best = c->mac[i * nc + j];
                    bi = i;
                    bj = j;
                }
        row_used[bi] = col_used[bj] = 1;
        c->pair[bi] = bj + 1; /* the mode's number, 1-based */
    }
}

/* Without shapes: measured modes ranked by frequency (stable), rank k pairs computed k. */
static void pair_by_order(vibopt_correlation *c, unsigned char *used)
{
    size_t nm = c->nmeasured;
    for (size_t k = 0; k < nm; k++) {
        size_t lo = 0;
        int found = 0;
        for (size_t i = 0; i < nm; i++)
            if (!used[i] && (!found || c->measured_hz[i] < c->measured_hz[lo])) {
                lo = i;
                found = 1;
            }
        used[lo] = 1;
        c->pair[lo] = k + 1;
    }
}

vibopt_correlation *vibopt_correlate(size_t ndof, size_t nm, const double *meas_hz,
                                     const double *meas_shape, size_t nc,
                                     const double *calc_hz, const double *calc_shape, char *msg,
                                     size_t msglen)
{
    if (!meas_hz || !calc_hz || (meas_shape && !calc_shape) || nm == 0 || nm > nc || !ndof) {
        say(msg, msglen, "correlation needs frequencies and 1 to the computed count of "
                         "measured modes");
        return NULL;
    }
    for (size_t i = 0; i < nm; i++)
        if (!(meas_hz[i] > 0) || !isfinite(meas_hz[i])) {
            say(msg, msglen, "a measured frequency is not positive");
            return NULL;
        }
    vibopt_correlation *c = calloc(1, sizeof *c);
    unsigned char *ru = calloc(nm, 1), *cu = calloc(nc, 1);
    if (c) {
        c->nmeasured = nm;
        c->ncomputed = nc;
        c->ndof = ndof;
        c->has_shapes = meas_shape != NULL;
        c->pair = calloc(nm, sizeof *c->pair);
        c->measured_hz = calloc(nm, sizeof *c->measured_hz);
        c->computed_hz = calloc(nm, sizeof *c->computed_hz);
        c->error_pct = calloc(nm, sizeof *c->error_pct);
        if (meas_shape) {
            c->mac = calloc(nm * nc, sizeof *c->mac);
            c->pair_mac = calloc(nm, sizeof *c->pair_mac);
        }
    }
    if (!c || !ru || !cu || !c->pair || !c->measured_hz || !c->computed_hz || !c->error_pct ||
        (meas_shape && (!c->mac || !c->pair_mac))) {
        free(ru);
        free(cu);
        vibopt_correlation_free(c);
        say(msg, msglen, "out of memory");
        return NULL;
    }
    memcpy(c->measured_hz, meas_hz, nm * sizeof *meas_hz);
    int ok = 1;
    for (size_t i = 0; meas_shape && i < nm && ok; i++)
        for (size_t j = 0; j < nc && ok; j++) {
            double m = vibopt_mac(meas_shape + i * ndof, calc_shape + j * ndof, ndof);
            if (!(m >= 0)) {
                say(msg, msglen, "a mode shape is all zero (no MAC)");
                ok = 0;
            }
            c->mac[i * nc + j] = m;
        }
    if (ok) {
        if (meas_shape)
            pair_by_mac(c, ru, cu);
        else
            pair_by_order(c, ru);
        for (size_t i = 0; i < nm; i++) {
            c->computed_hz[i] = calc_hz[c->pair[i] - 1];
            c->error_pct[i] = 100 * (c->computed_hz[i] - meas_hz[i]) / meas_hz[i];
            if (meas_shape)
                c->pair_mac[i] = c->mac[i * nc + c->pair[i] - 1];
        }
    }
    free(ru);
    free(cu);
    if (!ok) {
        vibopt_correlation_free(c);
        return NULL;
    }
    return c;
}
