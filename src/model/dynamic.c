/* model/dynamic.c: g(f) of the dynamic-rate forms (contract 6.4, 10.1 to 10.3). */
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

/* The inertia-track model: rho + (r - rho) (b^2 - x^2 + 2 i zeta x) / (1 - x^2 + 2 i zeta x) */
static void track_at(const vo_dyn *d, double f, double *re, double *im)
{
    double x = f / d->ft, nr = d->b * d->b - x * x, dr = 1 - x * x, q = 2 * d->zeta * x;
    double den = dr * dr + q * q;
    /* (nr + i q) / (dr + i q) = ((nr dr + q^2) + i q (dr - nr)) / den */
    *re = d->rho + (d->r - d->rho) * (nr * dr + q * q) / den;
    *im = (d->r - d->rho) * q * (dr - nr) / den;
}

void vo_dyn_ampl_weight(const vo_dyn *d, double A, size_t *lo, double *t)
{
    size_t n = d->nampl, k = 0;
    *t = 0;
    if (n == 1 || !(A > d->ampl[0])) {
        *lo = 0;
        return;
    }
    if (A >= d->ampl[n - 1]) {
        *lo = n - 1;
        return;
    }
    while (k + 2 < n && d->ampl[k + 1] <= A)
        k++;
    *lo = k;
    *t = log(A / d->ampl[k]) / log(d->ampl[k + 1] / d->ampl[k]);
}

/* An amplitude list at A: g = (1 - t) g[lo] + t g[lo + 1] (vo_dyn_ampl_weight) */
static void ampl_at(const vo_dyn *d, double f, double A, double *re, double *im)
{
    size_t lo;
    double t, r0, i0, r1, i1;
    vo_dyn_ampl_weight(d, A, &lo, &t);
    vo_dyn_g(&d->entry[lo], f, &r0, &i0);
    if (t == 0) {
        *re = r0;
        *im = i0;
        return;
    }
    vo_dyn_g(&d->entry[lo + 1], f, &r1, &i1);
    *re = r0 + t * (r1 - r0);
    *im = i0 + t * (i1 - i0);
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
        if (d->angle)
            eta = tan(eta);
        break;
    case VO_DYN_TRACK:
        track_at(d, f, re, im);
        return;
    case VO_DYN_AMPL:
        ampl_at(d, f, d->a_modes, re, im);
        return;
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

void vo_dyn_g_amp(const vo_dyn *d, double f, double A, double *re, double *im)
{
    if (d->kind == VO_DYN_AMPL)
        ampl_at(d, f, A, re, im);
    else
        vo_dyn_g(d, f, re, im);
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

void vo_dyn_track_set(vo_dyn *d, double ft, double zeta, double fn, double r)
{
    d->kind = VO_DYN_TRACK;
    d->ft = ft;
    d->zeta = zeta;
    d->fn = fn;
    d->r = r;
    d->b = fn / ft;
    d->rho = (1 - r * d->b * d->b) / (1 - d->b * d->b);
}

int vo_dyn_depends_on_f(const vo_dyn *d)
{
    switch (d->kind) {
    case VO_DYN_HYDRO:
    case VO_DYN_TRACK:
    case VO_DYN_AMPL:   /* its amplitude moves with the response */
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
    case VO_DYN_TRACK:   /* Re g moves through the notch */
        return 0;
    case VO_DYN_AMPL:    /* at the modes' amplitude: static when the entries it lies between are */
        for (size_t k = 0; k < d->nampl; k++)
            if (!vo_dyn_storage_static(&d->entry[k]))
                return 0;
        return 1;
    }
    return 0;
}

int vo_dyn_copy(vo_dyn *dst, const vo_dyn *src)
{
    *dst = *src;
    dst->rows = NULL;
    dst->ampl = NULL;
    dst->entry = NULL;
    if (src->rows) {
        if (!(dst->rows = malloc(3 * src->nrows * sizeof(double))))
            goto fail;
        memcpy(dst->rows, src->rows, 3 * src->nrows * sizeof(double));
    }
    if (src->entry) {
        dst->ampl = malloc(src->nampl * sizeof(double));
        dst->entry = calloc(src->nampl, sizeof *dst->entry);
        if (!dst->ampl || !dst->entry)
            goto fail;
        memcpy(dst->ampl, src->ampl, src->nampl * sizeof(double));
        for (size_t i = 0; i < src->nampl; i++)
            if (!vo_dyn_copy(&dst->entry[i], &src->entry[i]))
                goto fail;
    }
    return 1;
fail:
    vo_dyn_free(dst);
    return 0;
}

void vo_dyn_free(vo_dyn *d)
{
    free(d->rows);
    d->rows = NULL;
    d->nrows = 0;
    for (size_t i = 0; d->entry && i < d->nampl; i++)
        vo_dyn_free(&d->entry[i]);
    free(d->entry);
    free(d->ampl);
    d->entry = NULL;
    d->ampl = NULL;
    d->nampl = 0;
}

int vo_problem_has_dynamic(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        if (p->mounts[i].dynamic || p->mounts[i].att.dynamic)   /* 10.6: the attachment's */
            return 1;
    /* a catalogue part with dynamic: may be taken by any mount: the optimiser's workspaces
     * (made once from p) must then hold the dynamic rates */
    for (size_t i = 0; p->design.present && i < p->design.nparts; i++)
        if (p->design.parts[i].has_dynamic || p->design.parts[i].att.dynamic)
            return 1;
    return 0;
}

int vo_problem_has_ampl(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            if (p->mounts[i].dyn[a].kind == VO_DYN_AMPL)
                return 1;
    return 0;
}

/* k *= Re g(f1), c += Im g(f1) k / (2 pi f1) for the form d (NONE: left alone) */
static void shock_rate(const vo_dyn *d, double f1, double *k, double *c)
{
    if (d->kind == VO_DYN_NONE)
        return;
    double re, im;
    vo_dyn_g_amp(d, f1, d->kind == VO_DYN_AMPL ? d->a_shock : 0, &re, &im);
    *k *= re;
    *c += (im / re) * *k / (2 * VO_PI * f1);
}

void vo_dyn_shock_rates(vo_mount *m, size_t nm, double f1)
{
    for (size_t i = 0; i < nm; i++)
        for (int a = 0; a < 3; a++) {
            shock_rate(&m[i].dyn[a], f1, &m[i].k[a], &m[i].c[a]);
            if (m[i].att.present)   /* the attachment's own form (contract 10.6) */
                shock_rate(&m[i].att.dyn[a], f1, &m[i].att.k[a], &m[i].att.c[a]);
        }
}
