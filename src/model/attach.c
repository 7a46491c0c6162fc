/* model/attach.c: the series pair of a mount and its attachment (contract 10.6). */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include "model/problem_impl.h"

/* inner solve of the series pair: steps before giving up bracketing (bisection halves the
 * bracket each time, so 200 reach any double) */
#define ATTACH_MAX_ITER 200

double complex vo_mount_series_rate(double complex zm, double complex zb)
{
    /* zm zb conj(s) / |s|^2 by hand: the rates are far from overflow, and C's complex
     * division (its Annex G care) costs as much as the rest of a grid point's axis */
    double ar = creal(zm), ai = cimag(zm), br = creal(zb), bi = cimag(zb);
    double sr = ar + br, si = ai + bi, s2 = sr * sr + si * si;
    if (s2 == 0)
        return 0;
    double pr = ar * br - ai * bi, pi = ar * bi + ai * br;
    return (pr * sr + pi * si) / s2 + I * ((pi * sr - pr * si) / s2);
}

const double *vo_attach_static_rates(const vo_mount *m, double ke[3])
{
    if (!m->att.present)
        return m->k;
    for (int a = 0; a < 3; a++) {
        double km = m->k[a], kb = m->att.k[a];
        ke[a] = km > 0 ? km * kb / (km + kb) : 0;
    }
    return ke;
}

static double complex g_of(const vo_dyn *d, double f)
{
    double re, im;
    vo_dyn_g(d, f, &re, &im);
    return re + I * im;
}

double complex vo_attach_mount_z(const vo_mount *m, int a, double f)
{
    double complex g = m->dyn[a].kind == VO_DYN_NONE ? 1 + I * m->eta : g_of(&m->dyn[a], f);
    return m->k[a] * g + I * (2 * VO_PI * f * m->c[a]);
}

/* vo_attach_mount_z with an amplitude-dependent axis' rate at the amplitude A (m) */
static double complex mount_z_amp(const vo_mount *m, int a, double f, double A)
{
    if (m->dyn[a].kind != VO_DYN_AMPL)
        return vo_attach_mount_z(m, a, f);
    double re, im;
    vo_dyn_g_amp(&m->dyn[a], f, A, &re, &im);
    return m->k[a] * (re + I * im) + I * (2 * VO_PI * f * m->c[a]);
}

double complex vo_attach_side_z(const vo_mount *m, int a, double f)
{
    return m->att.k[a] * g_of(&m->att.dyn[a], f) + I * (2 * VO_PI * f * m->att.c[a]);
}

double complex vo_attach_axis_z(const vo_mount *m, int a, double f)
{
    double complex zm = vo_attach_mount_z(m, a, f);
    return m->att.present ? vo_mount_series_rate(zm, vo_attach_side_z(m, a, f)) : zm;
}

double complex vo_attach_axis_z_amp(const vo_mount *m, int a, double f, double A)
{
    double complex zm = mount_z_amp(m, a, f, A);
    return m->att.present ? vo_mount_series_rate(zm, vo_attach_side_z(m, a, f)) : zm;
}

double vo_attach_storage(const vo_mount *m, int a, double f)
{
    double complex zm = m->k[a] * g_of(&m->dyn[a], f);
    if (!m->att.present)
        return creal(zm);
    return creal(vo_mount_series_rate(zm, m->att.k[a] * g_of(&m->att.dyn[a], f)));
}

double vo_attach_isolation_db(const vo_mount *m, int a, double f)
{
    return 20 * log10(cabs(1 + vo_attach_side_z(m, a, f) / vo_attach_mount_z(m, a, f)));
}

int vo_attach_axis_dynamic(const vo_mount *m, int a)
{
    return m->dyn[a].kind != VO_DYN_NONE || (m->att.present && m->att.dyn[a].kind != VO_DYN_NONE);
}

int vo_attach_axis_depends_on_f(const vo_mount *m, int a)
{
    return vo_dyn_depends_on_f(&m->dyn[a]) ||
           (m->att.present && vo_dyn_depends_on_f(&m->att.dyn[a]));
}

/* The mount's deflection x of the pair at d: the root of r(x) = f_m(x) + kb x - kb d, which
 * increases strictly and changes sign between 0 and d; Newton's steps, a bisection where a
 * step leaves the bracket (a table's knot can make Newton cycle between two segments). A
 * table or snubber is linear between knots, so a step that lands on the segment whose slope
 * it took is the root (to rounding): two law evaluations in the common case. *t receives the
 * mount's tangent at the root. */
static double split(const vo_law *L, double k, double kb, double d, double *t)
{
    double lo = fmin(0, d), hi = fmax(0, d);
    double x = d * kb / (kb + k), tx, r = vo_law_force(L, k, x, &tx) + kb * (x - d);
    for (int it = 0; it < ATTACH_MAX_ITER && r != 0; it++) {
        if (r > 0)
            hi = x;
        else
            lo = x;
        double nx = x - r / (tx + kb), tn;
        if (fabs(nx - x) <= 2 * DBL_EPSILON * fabs(x))   /* x is the root to rounding */
            break;
        if (!(nx > lo && nx < hi))
            nx = 0.5 * (lo + hi);
        double rn = vo_law_force(L, k, nx, &tn) + kb * (nx - d);
        int same = tn == tx && fabs(rn) <= 1e-12 * kb * fabs(d);   /* on the root's segment */
        if (same || nx == lo || nx == hi) {
            *t = tn;
            return nx;
        }
        x = nx;
        tx = tn;
        r = rn;
    }
    *t = tx;
    return x;
}

double vo_attach_force(const vo_mount *m, int a, double d, double *tangent, double *dm)
{
    const vo_law *L = &m->law[a];
    if (!m->att.present) {
        if (dm)
            *dm = d;
        return vo_law_force(L, m->k[a], d, tangent);
    }
    double kb = m->att.k[a], x = d, t;
    if (L->kind == VO_LAW_LINEAR) {
        double km = m->k[a];
        t = km;
        x = km > 0 ? d * kb / (km + kb) : d;
    } else {
        x = split(L, m->k[a], kb, d, &t);
    }
    if (dm)
        *dm = x;
    if (tangent)
        *tangent = t > 0 ? t * kb / (t + kb) : 0;
    /* kb (d - x): the attachment's side of the pair, equal to f_m(x) at the root, and the
     * exact linear series force k kb d / (k + kb) for a linear law */
    return kb * (d - x);
}

double complex vo_attach_base_change(const vo_mount *m, int a)
{
    double ke[3];
    vo_attach_static_rates(m, ke);
    double eta = m->dyn[a].kind == VO_DYN_NONE ? m->eta : 0;
    return (m->k[a] - ke[a]) - I * (m->k[a] * eta);
}

int vo_problem_has_attach(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        if (p->mounts[i].att.present)
            return 1;
    /* a catalogue part's attachment may be taken by any mount: the optimiser's workspaces
     * (made once from p) must then hold the series pairs */
    for (size_t i = 0; p->design.present && i < p->design.nparts; i++)
        if (p->design.parts[i].att.present)
            return 1;
    return 0;
}

void vo_attach_isolation_grid(const vibopt_problem *p, const double *f, size_t np,
                              const double *defl, double *out)
{
    size_t nm = p->nmounts;
    for (size_t i = 0; i < np; i++)
        for (size_t m = 0; m < nm; m++)
            for (int a = 0; a < 3; a++) {
                const vo_mount *mt = &p->mounts[m];
                size_t k = (i * nm + m) * 3 + (size_t)a;
                double A = defl ? defl[k] : 0;   /* an amplitude axis' converged |d| */
                out[k] = mt->att.present
                             ? 20 * log10(cabs(1 + vo_attach_side_z(mt, a, f[i]) /
                                                       mount_z_amp(mt, a, f[i], A)))
                             : NAN;
            }
}

double vo_attach_isolation_min(const double *iso, size_t np, size_t nm, size_t m, int a)
{
    double lo = NAN;
    for (size_t i = 0; iso && i < np; i++) {
        double v = iso[(i * nm + m) * 3 + (size_t)a];
        if (!isnan(v) && !(v >= lo))
            lo = v;
    }
    return lo;
}

double vo_attach_isolation_sweep_min(const vo_mount *m, int a, const vo_harmonic *h,
                                     const double *nat, size_t nn)
{
    size_t pts = h->points ? h->points : 1;
    /* abscissae: frequencies, or an order sweep's engine speeds (f = order x) */
    double x0 = h->is_order ? h->speed[0] : h->range[0];
    double x1 = h->is_order ? h->speed[1] : h->range[1], div = h->is_order ? h->order : 1;
    double lo = INFINITY;
    for (size_t i = 0; i < pts; i++) {
        double x = pts > 1 ? x0 + (x1 - x0) * (double)i / (double)(pts - 1) : x0;
        lo = fmin(lo, vo_attach_isolation_db(m, a, div * x));
    }
    for (size_t k = 0; nat && k < nn; k++)
        if (nat[k] / div >= x0 && nat[k] / div <= x1)
            lo = fmin(lo, vo_attach_isolation_db(m, a, nat[k]));
    return lo;
}

void vo_attach_free(vo_attach *t)
{
    for (int a = 0; a < 3; a++)
        vo_dyn_free(&t->dyn[a]);
}
