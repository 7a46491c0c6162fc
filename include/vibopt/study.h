/* vibopt/study.h: trade studies: named variants of one problem, each optimised, and a Pareto
 * sweep (README 'Trade studies'). */
#ifndef VIBOPT_STUDY_H
#define VIBOPT_STUDY_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/parallel.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a progress report says (see vibopt_study_cfg.progress). */
typedef struct vibopt_study_progress {
    size_t index;             /* 0-based item: the variants, then the Pareto points */
    size_t count;             /* variants + Pareto points */
    const char *name;         /* the item's name ("baseline", "soft-idle", "pareto-3") */
    size_t evaluations;       /* design evaluations of this item so far */
    double best;              /* best objective of this item so far (NaN before any) */
    int finished;             /* 1: the item has ended (its results are written) */
    int skipped;              /* 1: finished in an earlier run, kept (--resume) */
} vibopt_study_progress;

/* Called often while a study runs; must not call back into the study. */
typedef void (*vibopt_study_progress_fn)(void *user, const vibopt_study_progress *p);

typedef struct vibopt_study_cfg {
    const char *dir;          /* output directory: study.html, study.csv, variants/NAME/... */
    const char *command_line; /* shown in the reports' reproducibility line (may be NULL) */
    int resume;               /* 1: keep the variants and points already finished in dir
                               * whose problem text is unchanged; run only the rest */
    int no_plots;             /* 1: reports and study page without plots */
    vibopt_study_progress_fn progress;   /* NULL: no reports */
    void *progress_user;
    const volatile sig_atomic_t *stop;   /* non-zero (e.g. set by SIGINT) stops the study
                                          * soon; what has finished stays written */
    int jobs;                 /* threads: variants and Pareto points run side by side
                               * (0 or 1: one after the other); every file is the same
                               * for every value. With more than one thread (or rank),
                               * progress is reported only as each item finishes, from
                               * the thread that ran it, one report at a time. */
    const vibopt_distributor *dist;   /* NULL, or the MPI ranks (vibopt/parallel.h): each
                               * variant runs on one rank and writes its own directory
                               * (dir must be on a filesystem every rank shares), rank 0
                               * writes the study's pages; every rank returns the same */
} vibopt_study_cfg;

/* The key figures of one variant (all SI; NaN where not applicable). */
typedef struct vibopt_study_variant {
    const char *name;
    vibopt_status status;     /* OK, VIBOPT_EINFEASIBLE, or why it failed */
    int optimised;            /* 1 when the variant had a design section */
    int feasible;
    int skipped;              /* 1: taken from an earlier run (resume) */
    double objective_initial, objective_final;
    size_t evaluations;
    char binding[128];        /* the constraint with the least margin, e.g. "tilt max
                               * (weight)"; a satisfied check of limit 0 (bands) never; ""
                               * when none (the pages print "-") */
    double binding_margin;    /* its margin as a fraction of the limit (< 0: violated); NaN
                               * when none */
    double f_min_hz, f_max_hz;
    double min_decoupling;    /* smallest decoupling over the modes */
    double max_deflection;    /* largest static mount deflection |d| over the mounts and
                               * the load cases (m), as the static_deflection constraint */
    char deflection_load[64]; /* the load case of max_deflection ("" when none) */
    double max_tilt;          /* largest static tilt over the bodies and load cases (rad) */
    char tilt_load[64];       /* the load case of max_tilt */
    double shock_utilisation; /* largest peak / travel over the mounts, axes and shocks, as
                               * the shock_deflection constraint (10 mm without a travel) */
    char shock_name[64];      /* the shock of shock_utilisation */
    double transmissibility;  /* largest total transmissibility over the harmonics */
    double isolation_rms_force; /* N: the largest over the harmonics of the rms over the grid
                               * of the ground-mount forces (what the isolation term
                               * measures before its reference) */
    char isolation_harmonic[64]; /* the harmonic of isolation_rms_force */
    double peak_mount_force;  /* N: the largest |force| of a mount axis over the load cases
                               * and shocks (the specification sheet's peak force) */
    char peak_force_mount[64]; /* the mount of peak_mount_force */
    char worse[128];          /* why objective_final > objective_initial ("" when not) */
    char report[256];         /* report path relative to the study directory */
    char message[256];        /* failure message, "" when none */
} vibopt_study_variant;

/* One point of the Pareto sweep: minimise term x subject to term y <= epsilon. */
typedef struct vibopt_study_point {
    size_t index;             /* 1-based number in the sweep (the rows of pareto.csv) */
    vibopt_status status;
    double epsilon, x, y, objective;
    int feasible;             /* every constraint of the file and y <= epsilon hold */
    size_t evaluations;       /* every design evaluation of the point, its search's and its
                               * final one: at most pareto.max_evaluations */
    int why_infeasible;       /* 0 feasible, 1 the analysis failed (status), 2 a constraint
                               * violated (violated: its index among the checks), 3 y above
                               * epsilon */
    size_t violated;          /* VIBOPT_NOT_FOUND unless why_infeasible is 2 */
    double *vars;             /* the design (nvars values, SI), owned by the result */
} vibopt_study_point;

/* What the Pareto sweep found (see vibopt_study_result.pareto_status). */
typedef enum vibopt_pareto_status {
    VIBOPT_PARETO_NONE = 0,       /* no sweep ran */
    VIBOPT_PARETO_FRONT,          /* two or more feasible designs that trade x against y */
    VIBOPT_PARETO_FLAT,           /* a front along which one goal varies by less than 0.1 %:
                                   * practically one design is best for both */
    VIBOPT_PARETO_NO_CONFLICT,    /* one design is best for both goals */
    VIBOPT_PARETO_ONE_FEASIBLE,   /* only one swept point is feasible */
    VIBOPT_PARETO_NO_FEASIBLE     /* no swept point is feasible */
} vibopt_pareto_status;

/* How the swept points were filtered to the front. */
typedef struct vibopt_pareto_counts {
    size_t swept;             /* points the sweep ended with */
    size_t kept;              /* feasible, distinct and non-dominated: the front */
    size_t infeasible;        /* dropped: a constraint or y <= epsilon violated, or failed */
    size_t duplicates;        /* dropped: the same design or both goals within 1e-9 */
    size_t dominated;         /* dropped: another point is no worse in both goals */
} vibopt_pareto_counts;

typedef struct vibopt_study_result {
    size_t nvariants;
    vibopt_study_variant *variants;
    int has_pareto;
    int pareto_x, pareto_y;   /* vibopt_term ids (when has_pareto) */
    const char *pareto_variant; /* NULL without a sweep */
    vibopt_pareto_status pareto_status;
    vibopt_pareto_counts pareto_counts;
    size_t npoints;           /* the front only (pareto_counts.kept), by increasing x */
    vibopt_study_point *points;
    size_t nvars;
    const char **var_names;   /* owned by the problem */
    int interrupted;          /* the stop flag was honoured */
} vibopt_study_result;

/* Threads: a handle is used by one thread at a time; distinct handles, also over the same
 * problem, may run in parallel (the problem is only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_study vibopt_study;

/* 1 when p's file has a `study:` section. */
VIBOPT_API int vibopt_problem_has_study(const vibopt_problem *p);

/* vibopt_study_create: a study of p's `study:` section (p borrowed, must outlive the study;
 * cfg copied, its strings borrowed). NULL when out of memory or p has no study. */
VIBOPT_API vibopt_study *vibopt_study_create(const vibopt_problem *p, const vibopt_study_cfg *cfg);

/* vibopt_study_free: NULL allowed. */
VIBOPT_API void vibopt_study_free(vibopt_study *s);

/* vibopt_study_run: run every variant in turn (optimising those with a design section),
 * writing DIR/variants/NAME/{results.json, report.html, report.md, ...} as each ends, then
 * the Pareto sweep (DIR/pareto.csv), then DIR/study.html and DIR/study.csv. A variant that
 * fails has no figures (NaN), no report, its reason in message, and the study goes on.
 * Returns VIBOPT_OK when every variant ran (infeasible ones included), VIBOPT_EINTERRUPTED
 * when stopped (the pages then list what finished), VIBOPT_EIO (a file not written; the
 * study stops), VIBOPT_EARG (a link met below DIR, never written through), else the status
 * of the first variant (in the study's order) that failed, with the pages written. */
VIBOPT_API vibopt_status vibopt_study_run(vibopt_study *s);

/* The results so far (owned by s). */
VIBOPT_API const vibopt_study_result *vibopt_study_get(const vibopt_study *s);

/* Last error message (owned by s; "" when none). */
VIBOPT_API const char *vibopt_study_errmsg(const vibopt_study *s);

/* vibopt_study_kept: how many of the study's variants a --resume run (cfg.resume) would keep
 * now: those finished in cfg.dir with their problem text unchanged. *count (may be NULL)
 * gets the number of variants, names (cap bytes, may be NULL) their names joined by ", ",
 * cut short when it does not fit. Reads only the files finished variants wrote, so it may
 * be called from another thread while vibopt_study_run runs (vibopt-mpi does, when another
 * rank ended). */
VIBOPT_API size_t vibopt_study_kept(const vibopt_study *s, size_t *count, char *names,
                                    size_t cap);

/* vibopt_pareto_status_text: the status in words, for pages and consoles (static text). */
VIBOPT_API const char *vibopt_pareto_status_text(vibopt_pareto_status st);

/* vibopt_study_fprint: the variant table (and the Pareto front's status) of r, in the file's
 * units, to out; for the console after a study. p is the study's problem; r, p and out
 * are borrowed. */
VIBOPT_API void vibopt_study_fprint(const vibopt_study_result *r, const vibopt_problem *p,
                                    FILE *out);

#ifdef __cplusplus
}
#endif

#endif
