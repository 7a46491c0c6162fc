/* model/dynamic.c: g(f) of the three dynamic-rate forms (contract 6.4). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"

/* ratio and eta of a table at f: linear between rows, the end rows' values outside */
static void table_at(const vo_dyn *d, double f, double *ratio, double *eta)
{
    const double *R = d->rows;
    size_t n = d->nrows;
    if (n == 1 || f <= R[0]) {
        *ratio = R[1];
        *eta = R[2];
        return;
    }
    if (f >= R[3 * (n - 1)]) {
        *ratio = R[3 * (n - 1) + 1];
        *eta = R[3 * (n - 1) + 2];
        return;
    }
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (R[3 * mid] <= f)
            lo = mid;
        else
            hi = mid;
    }
    double t = (f - R[3 * lo]) / (R[3 * hi] - R[3 * lo]);
    *ratio = R[3 * lo + 1] + t * (R[3 * hi + 1] - R[3 * lo + 1]);
    *eta = R[3 * lo + 2] + t * (R[3 * hi + 2] - R[3 * lo + 2]);
}

void vo_dyn_g(const vo_dyn *d, double f, double *re, double *im)
{
    double ratio = 1, eta = 0;
    switch (d->kind) {
    case VO_DYN_CONST:
        ratio = d->ratio;
        eta = d->eta;
        break;
    case VO_DYN_TABLE:
        table_at(d, f, &ratio, &eta);
        break;
    case VO_DYN_HYDRO: {
        /* 1 + (r-1) i x / (1 + i x) = (1 + r x^2 + i (r-1) x) / (1 + x^2), x = f / fc */
        double x = f / d->fc, den = 1 + x * x;
        *re = (1 + d->r * x * x) / den;
        *im = (d->r - 1) * x / den;
        return;
    }
    case VO_DYN_NONE:
        break;
    }
    *re = ratio;
    *im = ratio * eta;
}

void vo_dyn_factor(const vo_dyn *d, double f, double *storage, double *loss)
{
    double re, im;
    vo_dyn_g(d, f, &re, &im);
    if (storage)
        *storage = re;
    if (loss)
        *loss = im / re;   /* re > 0 for every form the reader accepts */
}

void vo_dyn_hydro_set(vo_dyn *d, double f_peak, double phi_max)
{
    /* tan(phi) = (r - 1) / (2 s) with s = sqrt r: s^2 - 2 tan(phi) s - 1 = 0 */
    double t = tan(phi_max), s = t + sqrt(t * t + 1);
    d->kind = VO_DYN_HYDRO;
    d->f_peak = f_peak;
    d->phi_max = phi_max;
    d->r = s * s;
    d->fc = f_peak * s;
}

int vo_dyn_depends_on_f(const vo_dyn *d)
{
    switch (d->kind) {
    case VO_DYN_HYDRO:
        return 1;
    case VO_DYN_TABLE:
        return d->nrows > 1;
    case VO_DYN_NONE:
    case VO_DYN_CONST:
        break;
    }
    return 0;
}

int vo_dyn_storage_static(const vo_dyn *d)
{
    switch (d->kind) {
    case VO_DYN_NONE:
        return 1;
    case VO_DYN_CONST:
        return d->ratio == 1;
    case VO_DYN_TABLE:
        for (size_t k = 0; k < d->nrows; k++)
            if (d->rows[3 * k + 1] != 1)
                return 0;
        return 1;
    case VO_DYN_HYDRO:   /* Re g = (1 + r x^2) / (1 + x^2) is 1 only at f = 0 (or r = 1) */
        return 0;
    }
    return 0;
}

void vo_dyn_free(vo_dyn *d)
{
    free(d->rows);
    d->rows = NULL;
    d->nrows = 0;
}

int vo_problem_has_dynamic(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        if (p->mounts[i].dynamic || p->mounts[i].att.dynamic)   /* 10.6: the attachment's */
            return 1;
    /* a catalogue part with dynamic: may be taken by any mount: the optimiser's workspaces
     * (made once from p) must then hold the dynamic rates */
    for (size_t i = 0; p->design.present && i < p->design.nparts; i++)
        if (p->design.parts[i].has_dynamic)
            return 1;
    return 0;
}

int vo_dyn_copy(vo_dyn *dst, const vo_dyn *src)
{
    *dst = *src;
    dst->rows = NULL;
    if (src->kind != VO_DYN_TABLE || !src->nrows)
        return 1;
    dst->rows = malloc(3 * src->nrows * sizeof(double));
    if (!dst->rows) {
        dst->nrows = 0;
        dst->kind = VO_DYN_NONE;
        return 0;
    }
    memcpy(dst->rows, src->rows, 3 * src->nrows * sizeof(double));
    return 1;
}

void vo_dyn_shock_rates(vo_mount *m, size_t nm, double f1)
{
    for (size_t i = 0; i < nm; i++)
        for (int a = 0; a < 3; a++) {
            if (m[i].dyn[a].kind == VO_DYN_NONE)
                continue;
            double storage, loss;
            vo_dyn_factor(&m[i].dyn[a], f1, &storage, &loss);
            m[i].k[a] *= storage;
            m[i].c[a] += loss * m[i].k[a] / (2 * VO_PI * f1);
        }
}
