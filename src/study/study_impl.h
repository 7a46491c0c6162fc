/* study/study_impl.h: the parsed `study:` section and the study's insides (internal). */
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

/* Why o's final objective is above its initial one, into buf ("" when it is not): a design
 * infeasible as given, catalogue snapping, an interruption, or where the optimiser ended. */
void vo_study_worse(char *buf, size_t len, const struct vibopt_optimize_result *o);

/* v as a variant without figures (numbers NaN, texts empty), named name (study/study.c). */
void vo_study_variant_absent(vibopt_study_variant *v, const char *name);

/* Write or read DIR/variants/NAME/variant.txt (key figures and the text's hash). */
vibopt_status vo_study_save_variant(const char *vdir, const vibopt_study_variant *v,
                                    const char *hash, char *err);
int vo_study_load_variant(const char *vdir, vibopt_study_variant *v, const char *hash);

/* The study pages: study.csv and study.html (study/write.c). */
vibopt_status vo_study_write_pages(const vibopt_study_result *r, const vibopt_problem *p,
                                   const char *dir, int plots, char *err);

/* Study plots (study/plot.c): DIR/file; VIBOPT_OK or VIBOPT_EIO with err. */
vibopt_status vo_plot_study_variants(const vibopt_study_result *r, const char *dir,
                                     const char *file, char *err);
vibopt_status vo_plot_pareto(const vibopt_study_result *r, const char *dir, const char *file,
                             char *err);

/* The verdict on one swept point (study/front.c). */
typedef enum vo_pareto_why_t {
    VO_PARETO_KEPT,           /* on the front */
    VO_PARETO_INFEASIBLE,     /* failed, a constraint violated or y > epsilon */
    VO_PARETO_DUPLICATE,      /* the design or both goals of point `by` (within 1e-9) */
    VO_PARETO_DOMINATED       /* point `by` is no worse in both goals and better in one */
} vo_pareto_why_t;

typedef struct vo_pareto_verdict {
    vo_pareto_why_t why;
    size_t by;                /* 0-based index of the point that duplicates or dominates */
} vo_pareto_verdict;

/* A goal whose span along the front is below this fraction of its size is flat. */
#define VO_PARETO_FLAT 1e-3

/* vo_pareto_front: a verdict for each of the n points (nvars design values each, vars may
 * be NULL) and the counts; the front is the points with VO_PARETO_KEPT. Pure. */
vibopt_pareto_status vo_pareto_front(const vibopt_study_point *pts, size_t n, size_t nvars,
                                     vo_pareto_verdict *v, vibopt_pareto_counts *c);

/* What term t measures, for an axis or a column: "decoupling term (-)". */
const char *vo_pareto_axis_label(int t);

/* A verdict in one word ("front", "infeasible", "duplicate", "dominated"). */
const char *vo_pareto_why(vo_pareto_why_t why);

#endif
