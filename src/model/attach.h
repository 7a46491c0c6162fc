/* model/attach.h: a mount's attachment, the body-side structure it is bolted to, a spring
 * in series with the mount in the mount's axes (contract 10.6), and the series pair's rates
 * and forces that every analysis takes from here. */
#ifndef VO_ATTACH_H
#define VO_ATTACH_H

#include "model/dynamic.h"

typedef struct vo_attach {
    int present;          /* 1: the mount has attachment: */
    double k[3];          /* N/m along u v w, > 0 */
    double c[3];          /* N s/m along u v w, >= 0 (default 0) */
    vo_dyn dyn[3];        /* its own frequency-dependent rate per axis (NONE: k at every
                           * frequency); rows owned by the problem */
    int dynamic;          /* 1: attachment.dynamic was given */
    int line, col;        /* where attachment: was written */
} vo_attach;

struct vo_mount;

/* vo_mount_series_rate: the series rate zm zb / (zm + zb) of two complex rates (0 when both
 * are 0). */
double _Complex vo_mount_series_rate(double _Complex zm, double _Complex zb);

/* vo_attach_static_rates: each axis' static rate of mount m's series pair, the mount's
 * current rate k[a] in series with the attachment's (m->k itself without an attachment);
 * returns ke. */
const double *vo_attach_static_rates(const struct vo_mount *m, double ke[3]);

/* vo_attach_mount_z, vo_attach_side_z: the complex rates at f (Hz) of mount m's axis a
 * (k g(f), or k (1 + i eta) without a dynamic form) and of its attachment's (kb gb(f)),
 * each + i 2 pi f c of its own damping. */
double _Complex vo_attach_mount_z(const struct vo_mount *m, int a, double f);
double _Complex vo_attach_side_z(const struct vo_mount *m, int a, double f);

/* vo_attach_axis_z: the series pair's complex rate at f (the harmonic responses' k_eff*,
 * damping included); the mount's own vo_attach_mount_z without an attachment. */
double _Complex vo_attach_axis_z(const struct vo_mount *m, int a, double f);

/* vo_attach_axis_z_amp: vo_attach_axis_z with an amplitude-dependent axis' (contract 10.2)
 * mount rate at the amplitude A (m) of its deflection, as a harmonic's fixed point takes it
 * (any mount: the mount's own rate without an attachment). */
double _Complex vo_attach_axis_z_amp(const struct vo_mount *m, int a, double f, double A);

/* vo_attach_storage: the series pair's storage rate at f for the undamped modes,
 * Re(k g(f) kb gb(f) / (k g(f) + kb gb(f))) with k the mount's current rate (no loss factor,
 * no viscous damping: the modes' rule of contract 6.4). */
double vo_attach_storage(const struct vo_mount *m, int a, double f);

/* vo_attach_isolation_db: 20 log10 |1 + kb*(f) / km*(f)| of axis a (contract 10.6); the
 * attachment must be present and the mount's rate k[a] > 0 (the reader demands both). An
 * amplitude-dependent axis at the modes' amplitude (a harmonic's grid takes its converged
 * amplitude: vo_attach_isolation_grid; the isolation_db constraint refuses such an axis). */
double vo_attach_isolation_db(const struct vo_mount *m, int a, double f);

/* vo_attach_axis_dynamic: 1 when axis a's rate (mount or attachment side) has a dynamic
 * form; vo_attach_axis_depends_on_f: 1 when either side's varies with frequency. */
int vo_attach_axis_dynamic(const struct vo_mount *m, int a);
int vo_attach_axis_depends_on_f(const struct vo_mount *m, int a);

/* vo_attach_force: the restoring force of mount m's axis a for the deflection d (m) across
 * the series pair (mount + attachment), the pair solved exactly: f = f_m(d_m) = kb (d - d_m)
 * for the mount's law f_m at its current rate (a scalar safeguarded Newton; every law
 * increases strictly). *tangent (may be NULL) the pair's slope, the series of the mount's
 * tangent and kb; *dm (may be NULL) the mount's own deflection d_m. Without an attachment
 * the mount's law itself (d_m = d). */
double vo_attach_force(const struct vo_mount *m, int a, double d, double *tangent, double *dm);

/* vo_attach_base_change: for the harmonic sweep's base matrices, which hold the series
 * pair's static rate in K and the mount's k eta in Kh: the change to the mount's own k
 * (and no eta), k - ke - i k eta, so that the base holds k + i w c as for a dynamic axis. */
double _Complex vo_attach_base_change(const struct vo_mount *m, int a);

struct vibopt_problem;
/* vo_problem_has_attach: 1 when some mount of p, or some catalogue part a mount may take,
 * has an attachment. */
int vo_problem_has_attach(const struct vibopt_problem *p);

/* vo_attach_isolation_grid: out[(i nmounts + m) 3 + a] = vo_attach_isolation_db of every
 * mount axis of p at the np frequencies f (Hz), NaN for the mounts without an attachment;
 * an amplitude-dependent axis (contract 10.2) takes its mount rate at the amplitude
 * defl[(i nmounts + m) 3 + a] (m: the harmonic's own_deflection, the mount's own
 * converged |d|; the modes' amplitude when defl is NULL). */
void vo_attach_isolation_grid(const struct vibopt_problem *p, const double *f, size_t np,
                              const double *defl, double *out);

/* vo_attach_isolation_min: the smallest isolation_db over the np points of the grid of
 * mount m's axis a in iso (as vo_attach_isolation_grid fills it for nm mounts); NaN
 * without an attachment. */
double vo_attach_isolation_min(const double *iso, size_t np, size_t nm, size_t m, int a);

struct vo_harmonic;
/* vo_attach_isolation_sweep_min: the smallest isolation_db of mount m's axis a over harmonic
 * h's grid (its equally spaced points and the nn natural frequencies nat (Hz, ascending)
 * inside it, as vo_harmonic_grid makes it), without storing the grid. */
double vo_attach_isolation_sweep_min(const struct vo_mount *m, int a, const struct vo_harmonic *h,
                                     const double *nat, size_t nn);

/* vo_attach_free: frees the attachment's dynamic tables. */
void vo_attach_free(vo_attach *t);

#endif
