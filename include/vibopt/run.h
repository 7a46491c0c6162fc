/* vibopt/run.h: the whole run of one problem (optimise, analyse both designs, write results.json,
 * the CSV histories and the report), used by the vibopt command and by each study variant. */
#ifndef VIBOPT_RUN_H
#define VIBOPT_RUN_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/optimize.h"
#include "vibopt/results.h"
#include "vibopt/parallel.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A run of one problem. vibopt_pipeline_request_stop may be called from any thread and is
 * async-signal-safe (a signal handler may call it). Threads: a handle is used by one thread at
 * a time; distinct handles, also over the same problem, may run in parallel (the problem is
 * only read; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_pipeline vibopt_pipeline;

/* How a run is made and where it is written. All pointers borrowed; they must outlive the
 * pipeline. dir NULL (stage_output 0): a run in memory, everything computed and nothing
 * written (vibopt_pipeline_get holds it; the status is VIBOPT_OK or VIBOPT_EINFEASIBLE). */
typedef struct vibopt_pipeline_cfg {
    const char *dir;          /* results directory (the base, see subdir); NULL: none, a
                               * run in memory */
    const char *subdir;       /* NULL: write into dir itself; else into dir/subdir, which
                               * must be a plain file-name component (e.g. the problem name) */
    const char *command_line; /* the reports' reproducibility line (NULL: none) */
    const char *problem_path; /* file hashed in the report (NULL: the problem's own file) */
    int analyze_only;         /* 1: analyse the design as written, even with a design section */
    int no_plots;             /* 1: reports without plots */
    int stage_output;         /* 1: write into a staging directory and swap it in atomically
                               * (refused when the directory exists and vibopt did not write
                               * it); 0: write into the directory directly (a study variant) */
    int keep_study;           /* with stage_output: carry DIR/study over the swap (--resume) */
    vibopt_progress_fn progress;   /* optimiser progress (NULL: none) */
    void *progress_user;
    size_t progress_every;    /* 0: the optimiser's default */
    int jobs;                 /* threads for the parallel work (multistart runs; 0 or 1:
                               * this thread alone); the outputs are the same for every
                               * value */
    const vibopt_distributor *dist;   /* NULL, or the MPI ranks to spread the work over
                               * (vibopt/parallel.h): every rank makes the same run, rank 0
                               * alone writes the files, and every rank returns the same
                               * status and message */
    int sensitivity;          /* 1: the sensitivity table of the final design (contract 12.1)
                               * even without sensitivity: in the file */
    int summary_only;         /* 1: reports of the executive summary alone (--summary-only) */
    unsigned export_formats;  /* vibopt_export_format bits (vibopt/export.h) of the decks to
                               * write beside results.json, besides the file's export: */
} vibopt_pipeline_cfg;

/* vibopt_pipeline_create: a run of p (borrowed, must outlive the pipeline) as cfg says (cfg
 * copied, its strings borrowed; NULL: no directory, usable for vibopt_pipeline_check only).
 * NULL when out of memory. */
VIBOPT_API vibopt_pipeline *vibopt_pipeline_create(const vibopt_problem *p,
                                                   const vibopt_pipeline_cfg *cfg);

/* vibopt_pipeline_free: NULL allowed. */
VIBOPT_API void vibopt_pipeline_free(vibopt_pipeline *h);

/* vibopt_pipeline_check: validate what only the optimiser knows (the algorithm name) when p
 * has a design section, whatever analyze_only says; runs nothing. VIBOPT_OK, VIBOPT_EINPUT
 * ("FILE:LINE:COLUMN: design.optimizer.algorithm: ...") or VIBOPT_ENOMEM. */
VIBOPT_API vibopt_status vibopt_pipeline_check(vibopt_pipeline *h);

/* vibopt_pipeline_run: optimise (when p has a design section and not analyze_only), analyse
 * the design as given and the optimised one, then write results.json, the CSV histories and
 * report.html/report.md into the results directory. Returns
 *   VIBOPT_OK;
 *   VIBOPT_EINFEASIBLE: everything is written, the optimised design violates constraints
 *     (named in the message);
 *   VIBOPT_EARG: the results directory may not be used (a bad name: "", ".", ".." or "/"
 *     at its end; a link; a non-empty directory without results.json or holding files vibopt
 *     did not write, named in the message; one holding the problem file; with keep_study a
 *     link or special file below DIR/study); with stage_output found before anything is
 *     computed (vibopt_pipeline_get is then NULL), and again when swapping in; nothing written;
 *   the optimiser's or an analysis's failure (nothing written), or a write failure
 *     (VIBOPT_EIO, naming the file where it was to go, not the staging directory;
 *     VIBOPT_ENOMEM; with stage_output the previous results stay).
 * The message is in vibopt_pipeline_errmsg. May be called again (it starts afresh). */
VIBOPT_API vibopt_status vibopt_pipeline_run(vibopt_pipeline *h);

/* The run (owned by h), for the console summary and --json: non-NULL once both analyses
 * have ended well (so after VIBOPT_OK, VIBOPT_EINFEASIBLE and the write failures), else
 * NULL. Valid until the next run or the free. */
VIBOPT_API const vibopt_run *vibopt_pipeline_get(const vibopt_pipeline *h);

/* The results directory the run writes (dir or dir/subdir); "" before a run or when the
 * path is refused. Owned by h. */
VIBOPT_API const char *vibopt_pipeline_dir(const vibopt_pipeline *h);

/* 1 when a stop request interrupted the optimisation (the results hold the best design
 * found so far). */
VIBOPT_API int vibopt_pipeline_interrupted(const vibopt_pipeline *h);

/* The warnings of the analyses that ended well (e.g. a nearly unrestrained DOF), the
 * design as given first; owned by h, valid until the next run or the free. */
VIBOPT_API size_t vibopt_pipeline_warning_count(const vibopt_pipeline *h);
VIBOPT_API const char *vibopt_pipeline_warning(const vibopt_pipeline *h, size_t i);

/* vibopt_pipeline_request_stop: ask the running optimisation to stop soon and keep its best
 * design (the run then goes on to analyse and write it). Async-signal-safe (may be called
 * from a signal handler or the progress callback). Returns 1 when an optimisation was
 * running, 0 otherwise: the request is then ignored (a signal handler may fall back to the
 * default action). */
VIBOPT_API int vibopt_pipeline_request_stop(vibopt_pipeline *h);

/* Last error message (owned by h; "" when none). */
VIBOPT_API const char *vibopt_pipeline_errmsg(const vibopt_pipeline *h);

#ifdef __cplusplus
}
#endif

#endif
