/* model/dynamic.h: a mount axis' frequency-dependent rate (README 'Dynamic rates'; contract
 * 6.4). The complex rate is k*(f) = k g(f), k the axis' (tangent) rate; g is kept as written
 * so that a design variable scaling k scales k* alike. */
#ifndef VO_DYNAMIC_H
#define VO_DYNAMIC_H

#include <stddef.h>

typedef enum vo_dyn_kind {
    VO_DYN_NONE = 0,      /* g = 1: the static rate at every frequency, no loss */
    VO_DYN_CONST,         /* g = ratio (1 + i eta) */
    VO_DYN_TABLE,         /* ratio and eta linear in f between rows, constant outside */
    VO_DYN_HYDRO,         /* one pole: g = 1 + (r - 1) (i f/fc) / (1 + i f/fc) */
    VO_DYN_TRACK,         /* inertia track (contract 10.3): g = rho + (r - rho)
                           * (b^2 - x^2 + 2 i zeta x) / (1 - x^2 + 2 i zeta x), x = f/ft */
    VO_DYN_AMPL           /* by amplitude (contract 10.2): entries at amplitudes, Re g and
                           * Im g linear in log(amplitude) between them, the ends held */
} vo_dyn_kind;

typedef struct vo_dyn {
    vo_dyn_kind kind;     /* NONE on an axis the dynamic: block leaves out */
    double ratio, eta;    /* CONST: storage ratio (> 0) and loss factor (>= 0) */
    size_t nrows;         /* TABLE: rows (>= 1) */
    double *rows;         /* TABLE: nrows x [f (Hz), ratio, eta] (or [f, ratio, phi] when
                           * angle), f strictly increasing; owned by the problem */
    int storage;          /* TABLE: written as storage_rate (N/m): the ratio column is
                           * K'/k_s, k_s the axis' stiffness as written */
    int angle;            /* TABLE: the third column is the loss angle phi (rad, linear in
                           * f), eta = tan phi (contract 10.1) */
    double f_peak, phi_max; /* HYDRO as written: Hz and rad (0 < phi_max < pi/2) */
    double r, fc;         /* HYDRO: tan(phi_max) = (r - 1) / (2 sqrt r), fc = f_peak sqrt r;
                           * TRACK: r the high-frequency ratio as written */
    double ft, zeta, fn;  /* TRACK as written: track frequency (Hz), damping, notch (Hz) */
    double b, rho;        /* TRACK: b = fn / ft (0 < b < 1), rho = (1 - r b^2) / (1 - b^2) */
    size_t nampl;         /* AMPL: entries (>= 1) */
    double *ampl;         /* AMPL: their amplitudes (m, > 0, strictly increasing); owned */
    struct vo_dyn *entry; /* AMPL: their forms (none of them AMPL); owned */
    double a_modes;       /* AMPL: the amplitude vo_dyn_g evaluates at (modes and all that
                           * is modal: the first entry unless dynamic_amplitude.modes) */
    double a_shock;       /* AMPL: the shocks' amplitude (the last entry unless
                           * dynamic_amplitude.shock) */
    int line, col;        /* where the axis' form was written (0 = none) */
} vo_dyn;

/* vo_dyn_g: g(f) of d at f (Hz >= 0) as its real part (*re, the storage ratio) and
 * imaginary part (*im). NONE gives 1 and 0; AMPL is evaluated at its a_modes. */
void vo_dyn_g(const vo_dyn *d, double f, double *re, double *im);

/* vo_dyn_g_amp: g(f) at the peak dynamic amplitude A (m > 0) of the axis' deflection: an
 * AMPL form interpolated in log(A) between its entries (the end entries held outside),
 * every other form as vo_dyn_g (it does not depend on A). */
void vo_dyn_g_amp(const vo_dyn *d, double f, double A, double *re, double *im);

/* vo_dyn_ampl_weight: where A (m) lies in the amplitude list d (AMPL): g(f, A) =
 * (1 - t) g_lo(f) + t g_lo+1(f), t in [0, 1) linear in log A; t = 0 and lo the end entry
 * outside the list. */
void vo_dyn_ampl_weight(const vo_dyn *d, double A, size_t *lo, double *t);

/* vo_dyn_track_set: fill a TRACK d from ft (Hz > 0), zeta (> 0), fn (Hz, 0 < fn < ft) and
 * r (> 0): b and rho. The caller checks rho > 0. */
void vo_dyn_track_set(vo_dyn *d, double ft, double zeta, double fn, double r);

/* vo_dyn_copy: *dst = a deep copy of *src (rows, amplitudes and entries duplicated).
 * Returns 0 when out of memory (then dst owns nothing). */
int vo_dyn_copy(vo_dyn *dst, const vo_dyn *src);


/* vo_dyn_factor: the storage ratio Re g(f) into *storage and the loss factor Im g / Re g
 * into *loss (either may be NULL). */
void vo_dyn_factor(const vo_dyn *d, double f, double *storage, double *loss);

/* vo_dyn_hydro_set: fill r and fc of a HYDRO d from f_peak (Hz > 0) and phi_max
 * (0 < phi_max < pi/2). */
void vo_dyn_hydro_set(vo_dyn *d, double f_peak, double phi_max);

/* vo_dyn_depends_on_f: 1 when g may vary with frequency (TABLE with >= 2 rows, HYDRO,
 * TRACK; AMPL always, its amplitude moving with the response). */
int vo_dyn_depends_on_f(const vo_dyn *d);

/* vo_dyn_storage_static: 1 when the storage ratio Re g(f) is 1 at every frequency (NONE, a
 * ratio of 1 written, whatever the loss), so K'(f) = K. */
int vo_dyn_storage_static(const vo_dyn *d);

struct vibopt_problem;
struct vo_mount;

/* vo_problem_has_dynamic: 1 when some mount of p has a dynamic: block. */
int vo_problem_has_dynamic(const struct vibopt_problem *p);

/* vo_problem_has_ampl: 1 when some axis of p's mounts is amplitude-dependent (AMPL). */
int vo_problem_has_ampl(const struct vibopt_problem *p);

/* vo_dyn_shock_rates: the shock's mounts (contract 6.4): every axis of the nm mounts in m at
 * its storage rate at f1 (Hz > 0), k' = k Re g(f1), and its loss as viscous damping
 * c += eta(f1) k' / (2 pi f1); axes without a dynamic rate are left alone. An AMPL axis is
 * taken at its a_shock (contract 10.2). An attachment's axis with its own form is taken the
 * same way (att.k, att.c; contract 10.6). */
void vo_dyn_shock_rates(struct vo_mount *m, size_t nm, double f1);

/* vo_dyn_free: frees a table's rows, an amplitude list's amplitudes and entries (the struct
 * itself is embedded in its mount). */
void vo_dyn_free(vo_dyn *d);

#endif
