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
    VO_DYN_HYDRO          /* one pole: g = 1 + (r - 1) (i f/fc) / (1 + i f/fc) */
} vo_dyn_kind;

typedef struct vo_dyn {
    vo_dyn_kind kind;     /* NONE on an axis the dynamic: block leaves out */
    double ratio, eta;    /* CONST: storage ratio (> 0) and loss factor (>= 0) */
    size_t nrows;         /* TABLE: rows (>= 1) */
    double *rows;         /* TABLE: nrows x [f (Hz), ratio, eta], f strictly increasing;
                           * owned by the problem */
    double f_peak, phi_max; /* HYDRO as written: Hz and rad (0 < phi_max < pi/2) */
    double r, fc;         /* HYDRO: tan(phi_max) = (r - 1) / (2 sqrt r), fc = f_peak sqrt r */
    int line, col;        /* where the axis' form was written (0 = none) */
} vo_dyn;

/* vo_dyn_g: g(f) of d at f (Hz >= 0) as its real part (*re, the storage ratio) and
 * imaginary part (*im). NONE gives 1 and 0. */
void vo_dyn_g(const vo_dyn *d, double f, double *re, double *im);

/* vo_dyn_factor: the storage ratio Re g(f) into *storage and the loss factor Im g / Re g
 * into *loss (either may be NULL). */
void vo_dyn_factor(const vo_dyn *d, double f, double *storage, double *loss);

/* vo_dyn_hydro_set: fill r and fc of a HYDRO d from f_peak (Hz > 0) and phi_max
 * (0 < phi_max < pi/2). */
void vo_dyn_hydro_set(vo_dyn *d, double f_peak, double phi_max);

/* vo_dyn_depends_on_f: 1 when g varies with frequency (TABLE with >= 2 rows, HYDRO). */
int vo_dyn_depends_on_f(const vo_dyn *d);

/* vo_dyn_storage_static: 1 when the storage ratio Re g(f) is 1 at every frequency (NONE, a
 * ratio of 1 written, whatever the loss), so K'(f) = K. */
int vo_dyn_storage_static(const vo_dyn *d);

struct vibopt_problem;
struct vo_mount;

/* vo_problem_has_dynamic: 1 when some mount of p has a dynamic: block. */
int vo_problem_has_dynamic(const struct vibopt_problem *p);

/* vo_dyn_shock_rates: the shock's mounts (contract 6.4): every axis of the nm mounts in m at
 * its storage rate at f1 (Hz > 0), k' = k Re g(f1), and its loss as viscous damping
 * c += eta(f1) k' / (2 pi f1); axes without a dynamic rate are left alone. */
void vo_dyn_shock_rates(struct vo_mount *m, size_t nm, double f1);

/* vo_dyn_copy: *dst = *src with dst owning a copy of the table's rows; 0 when out of
 * memory (dst is then NONE and owns nothing), else 1. dst must own nothing. */
int vo_dyn_copy(vo_dyn *dst, const vo_dyn *src);

/* vo_dyn_free: frees a table's rows (the struct itself is embedded in its mount). */
void vo_dyn_free(vo_dyn *d);

#endif
