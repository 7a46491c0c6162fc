/* output/export.h: the finite-element deck writers (contract 12.4; internal). One row of the
 * table in export.c and one file per format. */
#ifndef VO_OUTPUT_EXPORT_H
#define VO_OUTPUT_EXPORT_H

#include <stdio.h>
#include "vibopt/export.h"
#include "vibopt/results.h"
#include "model/problem_impl.h"

/* The model as both decks number it (the numbering is written into each deck's comments):
 * body b's COG node b+1; mount i's end on its body nb+1+2i, its other end nb+2+2i (on the
 * body `to:`, or a ground point); the rest per format. */
typedef struct vo_export_model {
    const vibopt_problem *p;  /* the rates to write: the operating point's linearised view
                               * (tangent rates) or the design's own (linear) rates */
    int tangent;              /* 1: p's rates are an operating point's tangent rates */
    const char *op_name;      /* the operating point's load case, NULL without one */
    double *T;                /* 9 per mount: row-major rotation, columns u v w (global) */
    double *F;                /* 6 nb per load case: the generalised load at the COGs */
    double f_max;             /* Hz: the highest mode of p at these rates (0: unknown) */
} vo_export_model;

static inline int vo_export_cog(const vo_export_model *x, size_t b) { (void)x; return (int)b + 1; }
static inline int vo_export_end(const vo_export_model *x, size_t i, int end)
{
    return (int)(x->p->nbodies + 1 + 2 * i) + end;
}

/* vo_export_mount_rates: the translational rates k and dashpots c of mount m's one element
 * per axis: its own; with an attachment (contract 10.6) the series pair's static rate
 * k_m k_b / (k_m + k_b), the one the modes and statics take, and the pair's low-frequency
 * damping (c_m k_b^2 + c_b k_m^2) / (k_m + k_b)^2 (the imaginary part of the series of
 * k_m + i w c_m and k_b + i w c_b to first order in w: no single dashpot is the pair's at
 * every frequency). */
static inline void vo_export_mount_rates(const vo_mount *m, double k[3], double c[3])
{
    for (int a = 0; a < 3; a++) {
        double km = m->k[a], kb = m->att.k[a], s = km + kb;
        k[a] = m->att.present && s > 0 ? km * kb / s : km;
        c[a] = m->att.present && s > 0 ? (m->c[a] * kb * kb + m->att.c[a] * km * km) / (s * s)
                                       : m->c[a];
    }
}

typedef vibopt_status (*vo_export_fn)(const vo_export_model *x, FILE *f, char *err);

vibopt_status vo_export_nastran(const vo_export_model *x, FILE *f, char *err);
vibopt_status vo_export_calculix(const vo_export_model *x, FILE *f, char *err);

/* vo_export_write: the decks of mask's formats for run's final design into dir (VIBOPT_EIO
 * with the file named in err, VO_ERRMSG_MAX bytes; VIBOPT_ENOMEM). Nothing when mask is 0. */
vibopt_status vo_export_write(const vibopt_run *run, unsigned mask, const char *dir, char *err);

#endif
