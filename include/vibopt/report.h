/* vibopt/report.h: the engineer's report of one run: report.html (self-contained) and report.md. */
#ifndef VIBOPT_REPORT_H
#define VIBOPT_REPORT_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/results.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the report cannot learn from the run itself. All pointers borrowed; NULL allowed. */
typedef struct vibopt_report_cfg {
    const char *command_line; /* shown in the reproducibility line ("" when NULL) */
    const char *problem_path; /* file hashed (SHA-256); NULL: the run's problem file */
    int no_plots;             /* 1: tables only (no PLplot) */
    char *errbuf;             /* receives the message on failure (may be NULL) */
    size_t errlen;
    int summary_only;         /* 1: the executive summary alone (one page, no plots) */
} vibopt_report_cfg;

/* vibopt_report_write: write DIR/report.html, DIR/report.md and the plots they show
 * (DIR/plot-*.svg) for run, each through a temporary file and a rename. DIR is created.
 * cfg may be NULL (no command line, hash of run->problem's file, plots on). Sections:
 * problem, design before/after, modes and KED, centre of stiffness, static, shock,
 * harmonic, objective and constraints, optimiser, layout, reproducibility.
 * Returns VIBOPT_OK or VIBOPT_EIO (message in cfg->errbuf) / VIBOPT_ENOMEM. */
VIBOPT_API vibopt_status vibopt_report_write(const vibopt_run *run, const char *dir,
                                             const vibopt_report_cfg *cfg);

#ifdef __cplusplus
}
#endif

#endif
