/* model/law.c: evaluating a mount axis' force-deflection law (contract 6.1). */
#include <stdlib.h>
#include <string.h>
#include "model/law.h"

/* index i of the table segment [d_i, d_i+1] that holds x (end segments extended) */
static size_t segment(const vo_law *L, double x)
{
    size_t lo = 0, hi = L->npts - 1;
    if (x <= L->d[0])
        return 0;
    if (x >= L->d[hi])
        return hi - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (L->d[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static double table_slope(const vo_law *L, size_t i)
{
    return (L->f[i + 1] - L->f[i]) / (L->d[i + 1] - L->d[i]);
}

double vo_law_slope0(const vo_law *L)
{
    switch (L->kind) {
    case VO_LAW_LINEAR:
    case VO_LAW_SNUBBER:
        return L->k_ref;
    case VO_LAW_TABLE:
        break;
    }
    size_t i = segment(L, 0.0);
    /* 0 is a table point: the segment found starts there unless 0 is the last point */
    if (L->d[i] == 0.0 && i > 0)
        return 0.5 * (table_slope(L, i - 1) + table_slope(L, i));
    if (L->d[i + 1] == 0.0 && i + 2 < L->npts)
        return 0.5 * (table_slope(L, i) + table_slope(L, i + 1));
    return table_slope(L, i);
}

double vo_law_force(const vo_law *L, double k, double d, double *tangent)
{
    double s = L->k_ref > 0 ? k / L->k_ref : 1.0, f = k * d, t = k;
    switch (L->kind) {
    case VO_LAW_TABLE: {
        size_t i = segment(L, d);
        t = table_slope(L, i);
        f = L->f[i] + t * (d - L->d[i]);
        if (d == 0.0)
            t = vo_law_slope0(L);
        f *= s;
        t *= s;
        break;
    }
    case VO_LAW_SNUBBER:
        f = k * d;
        t = k;
        if (d > L->gap_hi) {
            f += s * L->rate * (d - L->gap_hi);
            t += s * L->rate;
        } else if (d < L->gap_lo) {
            f += s * L->rate * (d - L->gap_lo);
            t += s * L->rate;
        }
        break;
    case VO_LAW_LINEAR:
        break;
    }
    if (tangent)
        *tangent = t;
    return f;
}

int vo_law_copy(vo_law *dst, const vo_law *src)
{
    *dst = *src;
    dst->d = dst->f = NULL;
    if (!src->npts || !src->d || !src->f)
        return 1;
    dst->d = malloc(src->npts * sizeof *dst->d);
    dst->f = malloc(src->npts * sizeof *dst->f);
    if (!dst->d || !dst->f) {
        vo_law_free(dst);
        dst->kind = VO_LAW_LINEAR;
        return 0;
    }
    memcpy(dst->d, src->d, src->npts * sizeof *dst->d);
    memcpy(dst->f, src->f, src->npts * sizeof *dst->f);
    return 1;
}

void vo_law_free(vo_law *L)
{
    free(L->d);
    free(L->f);
    L->d = L->f = NULL;
    L->npts = 0;
}
