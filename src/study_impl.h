/* study_impl.h: the parsed `study:` section and the study's insides (internal). */
#ifndef VO_STUDY_IMPL_H
#define VO_STUDY_IMPL_H

#include <stddef.h>
#include "vibopt/study.h"
#include "problem_impl.h"

/* One variant: the whole problem text with its overrides applied (and no study:). */
typedef struct vo_variant {
    char *name;
    char *text;
    size_t len;
    vo_loc loc;
} vo_variant;

/* What `study:` says (p->study). */
typedef struct vo_study_def {
    size_t nvariants;         /* the baseline first when study.baseline is true */
    vo_variant *variants;
    int has_pareto;
    int x, y;                 /* vibopt_term ids */
    size_t points;            /* >= 2 */
    size_t variant;           /* index of the variant the sweep starts from */
    size_t max_evaluations;   /* per Pareto point */
} vo_study_def;

void vo_study_def_free(void *def);

/* Key figures of one analysed (and perhaps optimised) variant; see study_figures.c. */
struct vibopt_analysis;
struct vibopt_optimize_result;
void vo_study_figures(vibopt_study_variant *v, const vibopt_problem *p,
                      const struct vibopt_analysis *a, const struct vibopt_optimize_result *o);

/* Write or read DIR/variants/NAME/variant.txt (key figures and the text's hash). */
vibopt_status vo_study_save_variant(const char *vdir, const vibopt_study_variant *v,
                                    const char *hash, char *err);
int vo_study_load_variant(const char *vdir, vibopt_study_variant *v, const char *hash);

/* The study pages: study.csv and study.html (study_write.c). */
vibopt_status vo_study_write_pages(const vibopt_study_result *r, const vo_study_def *def,
                                   const char *dir, int plots, char *err);

/* Study plots (plot_study.c): DIR/file; VIBOPT_OK or VIBOPT_EIO with err. */
vibopt_status vo_plot_study_variants(const vibopt_study_result *r, const char *dir,
                                     const char *file, char *err);
vibopt_status vo_plot_pareto(const vibopt_study_result *r, const char *dir, const char *file,
                             char *err);

#endif
