/* report/plot_dynamic.c: a dynamic mount axis' |k*| and loss angle against frequency
 * (contract 10.7). */
#include <math.h>
#include <stdio.h>
#include <plplot.h>
#include "solve/analysis_impl.h"
#include "output/csv.h"
#include "model/spec.h"
#include "report/report_impl.h"

#define NF 241            /* points of a curve over the window (40 a decade over 6) */

static void widen(double f, double *lo, double *hi)
{
    if (f > 0 && isfinite(f)) {
        *lo = fmin(*lo, f);
        *hi = fmax(*hi, f);
    }
}

/* The frequencies a form is written at (its table rows, the hydromount's peak and fc). */
static void form_frequencies(const vo_dyn *d, double *lo, double *hi)
{
    switch (d->kind) {
    case VO_DYN_NONE:
    case VO_DYN_CONST:
        return;
    case VO_DYN_TABLE:
        for (size_t i = 0; i < d->nrows; i++)
            widen(d->rows[3 * i], lo, hi);
        return;
    case VO_DYN_HYDRO:
        widen(d->f_peak, lo, hi);
        widen(d->fc, lo, hi);
        return;
    case VO_DYN_TRACK:   /* the track's resonance, its notch and the dip at ft / sqrt r */
        widen(d->ft, lo, hi);
        widen(d->fn, lo, hi);
        if (d->r > 0)
            widen(d->ft / sqrt(d->r), lo, hi);
        return;
    case VO_DYN_AMPL:    /* every entry's frequencies */
        for (size_t i = 0; i < d->nampl; i++)
            form_frequencies(&d->entry[i], lo, hi);
        return;
    }
}

void vo_dyn_window(const vibopt_problem *p, const vo_dyn *d, double *flo, double *fhi)
{
    double lo = INFINITY, hi = 0, fs[VO_SPEC_MAX], fi;
    for (size_t i = 0; i < p->nharmonics; i++) {
        widen(p->harmonics[i].range[0], &lo, &hi);
        widen(p->harmonics[i].range[1], &lo, &hi);
    }
    size_t nf = vo_spec_frequencies(p, fs);
    for (size_t i = 0; i < nf; i++)
        widen(fs[i], &lo, &hi);
    if (vo_idle_firing_hz(p, &fi))
        widen(fi, &lo, &hi);
    form_frequencies(d, &lo, &hi);
    /* a factor 2 of room either side (a hydromount's rise starts below its peak), then
     * whole decades */
    double a = floor(log10(lo / 2)), b = ceil(log10(2 * hi));
    if (!(b > a))
        b = a + 1;
    *flo = pow(10, a);
    *fhi = pow(10, b);
}

void vo_dyn_series(const vo_mount *mt, int a, double kt, double flo, double fhi, size_t n,
                   double *f, double *kmag, double *angle)
{
    double l0 = log10(flo), l1 = log10(fhi);
    for (size_t i = 0; i < n; i++) {
        vo_axis_rate r;
        f[i] = i + 1 == n ? fhi : pow(10, l0 + (l1 - l0) * (double)i / (double)(n - 1));
        vo_axis_rate_at(mt, a, kt, f[i], &r);
        kmag[i] = r.mag / 1000.0;                     /* N/mm, as the contract asks */
        angle[i] = r.angle * 180 / VO_PI;
    }
}

/* Thin vertical lines at the spec frequencies (grey) and the idle firing frequency. */
static void marks(const vibopt_problem *p, double ylo, double yhi)
{
    double fs[VO_SPEC_MAX], fi;
    size_t nf = vo_spec_frequencies(p, fs);
    PLFLT y[2] = {ylo, yhi};
    plwidth(0.8);
    pllsty(2);
    plcol0(VO_C_GREY);
    for (size_t i = 0; i < nf; i++) {
        PLFLT x[2] = {log10(fs[i]), log10(fs[i])};
        plline(2, x, y);
    }
    if (vo_idle_firing_hz(p, &fi)) {
        PLFLT x[2] = {log10(fi), log10(fi)};
        plcol0(VO_C_IDLE_DARK);
        plline(2, x, y);
    }
    pllsty(1);
    plwidth(1);
}

/* Colours of an amplitude list's curves, entry by entry (then again), and their names. */
static const struct { int c; const char *name; } entry_colours[] = {
    {VO_C_AFTER, "orange"}, {VO_C_BEFORE, "blue"}, {VO_C_GREEN, "green"},
    {VO_C_PURPLE, "purple"}, {VO_C_FG, "black"}};
#define NCOLOURS (sizeof entry_colours / sizeof entry_colours[0])
#define MAXCURVES 8       /* an amplitude list's entries drawn (its first ones) */

static void panel(const vibopt_problem *p, const double *lf, const double *v, size_t nc,
                  double flo, double fhi, const char *ylab, const char *title, const char *xlab)
{
    double lo, hi;
    vo_plot_range(v, NF * nc, 0.08, &lo, &hi);
    vo_plot_frame(log10(flo), log10(fhi), lo, hi, 0, "bcnstl", "bcnstv");
    pllab(xlab, ylab, title);
    marks(p, lo, hi);
    plwidth(1.5);
    for (size_t c = 0; c < nc; c++) {
        plcol0(nc > 1 ? entry_colours[c % NCOLOURS].c : VO_C_AFTER);
        plline(NF, lf, v + c * NF);
    }
    plwidth(1);
}

vibopt_status vo_plot_dyn_rate(const vo_rep *r, size_t idx, const char *file)
{
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    size_t m = idx / 3;
    int a = (int)(idx % 3);
    const vo_mount *mt = &p->mounts[m];
    const vo_dyn *D = &mt->dyn[a];
    vo_mount_spec sp;
    vo_mount_spec_get(p, r->a[r->ndesigns - 1], m, &sp);
    /* an amplitude list (contract 10.2): one curve per entry, each the entry's own form */
    size_t nc = D->kind == VO_DYN_AMPL ? (D->nampl < MAXCURVES ? D->nampl : MAXCURVES) : 1;
    double f[NF], lf[NF], k[MAXCURVES * NF], ang[MAXCURVES * NF];   /* 31 kB */
    double flo, fhi;
    vo_dyn_window(p, D, &flo, &fhi);
    char title[320];
    int at = snprintf(title, sizeof title, "Mount %s, axis %c: k_t = %.4g N/mm; dashed: spec "
                      "and idle firing frequencies", mt->name, "uvw"[a], sp.kt[a] / 1000);
    for (size_t c = 0; c < nc; c++) {
        vo_mount one = *mt;   /* the entry alone on the axis (tables shared, not freed) */
        if (D->kind == VO_DYN_AMPL)
            one.dyn[a] = D->entry[c];
        vo_dyn_series(&one, a, sp.kt[a], flo, fhi, NF, f, k + c * NF, ang + c * NF);
        if (D->kind == VO_DYN_AMPL && at > 0 && (size_t)at < sizeof title) {
            char amp[48];
            at += snprintf(title + at, sizeof title - (size_t)at, "%s%s %s", c ? ", " : "; ",
                           vo_show(amp, sizeof amp, p, VO_Q_LENGTH, D->ampl[c], 4),
                           entry_colours[c % NCOLOURS].name);
        }
    }
    for (size_t i = 0; i < NF; i++)
        lf[i] = log10(f[i]);
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 800, 560, 1, 2, r->err);
    if (st != VIBOPT_OK)
        return st;
    panel(p, lf, k, nc, flo, fhi, "|k*| (N/mm)", title, "");
    panel(p, lf, ang, nc, flo, fhi, "loss angle (deg)", "", "frequency (Hz)");
    return vo_plot_end(&pl, r->err);
}
