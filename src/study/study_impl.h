/* study_impl.h: the parsed `study:` section and the study's insides (internal). */
#ifndef VO_STUDY_IMPL_H
#define VO_STUDY_IMPL_H

#include <stddef.h>
#include "vibopt/study.h"
#include "model/problem_impl.h"

/* Key figures of one analysed (and perhaps optimised) variant; see study/figures.c. */
struct vibopt_analysis;
struct vibopt_optimize_result;
void vo_study_figures(vibopt_study_variant *v, const vibopt_problem *p,
                      const struct vibopt_analysis *a, const struct vibopt_optimize_result *o);

/* Write or read DIR/variants/NAME/variant.txt (key figures and the text's hash). */
vibopt_status vo_study_save_variant(const char *vdir, const vibopt_study_variant *v,
                                    const char *hash, char *err);
int vo_study_load_variant(const char *vdir, vibopt_study_variant *v, const char *hash);

/* The study pages: study.csv and study.html (study/write.c). */
vibopt_status vo_study_write_pages(const vibopt_study_result *r, const vo_study_def *def,
                                   const char *dir, int plots, char *err);

/* Study plots (study/plot.c): DIR/file; VIBOPT_OK or VIBOPT_EIO with err. */
vibopt_status vo_plot_study_variants(const vibopt_study_result *r, const char *dir,
                                     const char *file, char *err);
vibopt_status vo_plot_pareto(const vibopt_study_result *r, const char *dir, const char *file,
                             char *err);

#endif
