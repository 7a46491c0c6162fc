/* report/report_impl.h: internals of the report writer: the HTML+Markdown document, the
 * sections and the plots (internal). */
#ifndef VO_REPORT_IMPL_H
#define VO_REPORT_IMPL_H

#include <stdint.h>
#include <stdio.h>
#include "vibopt/report.h"
#include "core/fileio.h"
#include "core/sha256.h"
#include "model/problem_impl.h"

/* ---- one document written as HTML and Markdown at once (report_doc.c) ---- */
#define VO_DOC_CELLS 64
#define VO_DOC_CELL 160   /* a mount form with its derived values fits whole */

typedef struct vo_doc {
    FILE *html, *md;
    const char *dir;             /* where plot files live (for inlining into the HTML) */
    int nplots;                  /* plots inlined so far (prefix of their SVG ids) */
    int in_table;
    size_t ncells;
    char cells[VO_DOC_CELLS][VO_DOC_CELL];
} vo_doc;

/* The two files of a document, written through temporaries (core/fileio.h). */
typedef struct vo_doc_files {
    vo_outfile html, md;
} vo_doc_files;

/* vo_doc_open: DIR/BASE.html and DIR/BASE.md opened for d (zeroed first); on failure
 * nothing is left behind and err says why. vo_doc_commit: both renamed into place (the
 * second is removed when the first fails). */
vibopt_status vo_doc_open(vo_doc *d, vo_doc_files *f, const char *dir, const char *base,
                          char *err);
vibopt_status vo_doc_commit(vo_doc_files *f, char *err);

/* Head of both files (title, inline CSS) and their ends. */
void vo_doc_begin(vo_doc *d, const char *title);
void vo_doc_end(vo_doc *d);
/* Heading of level 1..3 with an HTML anchor id (letters, digits, '-'). */
void vo_doc_heading(vo_doc *d, int level, const char *id, const char *text);
/* A paragraph of plain text (escaped), printf-style. */
void vo_doc_para(vo_doc *d, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* A link (relative URL) in its own paragraph. */
void vo_doc_link(vo_doc *d, const char *url, const char *text);
/* Table: the next cells form the header row (vo_doc_row ends it), then data rows.
 * A cell whose text is "pass" / "FAIL" / "yes" / "no" is coloured in the HTML. */
void vo_doc_table(vo_doc *d);
void vo_doc_cell(vo_doc *d, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void vo_doc_row(vo_doc *d);
void vo_doc_table_end(vo_doc *d);
/* Open a table and write its header row from the NULL-terminated list h. */
void vo_doc_table_head(vo_doc *d, const char *const *h);
/* A plot file (DIR/file, SVG) inlined into the HTML and linked from the Markdown. */
void vo_doc_plot(vo_doc *d, const char *file, const char *caption);

/* ---- numbers in the file's units (report_units.c, on model/display.c) ---- */
/* Decimals that show a step of res (SI, e.g. 1e-6 m) in p's unit of q: 3 in mm, 6 in m. */
int vo_rep_decimals(const vibopt_problem *p, vo_quantity q, double res);
/* SI value si of quantity q in p's unit, with vo_rep_decimals(res) decimals, into buf. */
const char *vo_rep_num(char *buf, size_t len, const vibopt_problem *p, vo_quantity q,
                       double si, double res);
/* A table cell (or three) holding vo_rep_num. */
void vo_rep_cell(vo_doc *d, const vibopt_problem *p, vo_quantity q, double si, double res);
void vo_rep_cells3(vo_doc *d, const vibopt_problem *p, vo_quantity q, const double *si,
                   double res);
/* text with every unit token replaced by p's unit: @L length, @K stiffness, @C damping,
 * @F force, @M moment, @A angle, @m mass, @I inertia, @a acceleration, @T time,
 * @U unbalance ("x (@L)" -> "x (mm)"). */
void vo_rep_unitstr(char *out, size_t len, const vibopt_problem *p, const char *text);
/* vo_doc_table_head with the tokens of vo_rep_unitstr replaced. */
void vo_rep_head(vo_doc *d, const vibopt_problem *p, const char *const *h);

/* The mount model's per-axis texts (report_mounts.c, contract 10.7): an axis' law
 * ("linear", "table, 5 knots ...", "snubber: gaps ... rate ...") and its dynamic form with
 * its parameters and derived values ("one-pole hydro: ... r = ..., fc = ..."), into buf. */
void vo_rep_law_text(char *buf, size_t len, const vibopt_problem *p, const vo_law *L);
void vo_rep_dyn_text(char *buf, size_t len, const vibopt_problem *p, const vo_dyn *d);

/* The engine's firing-frequency order, cylinders * 2 / strokes (what "firing" resolves to). */
double vo_rep_firing_order(const vo_engine *e);

/* Per axis the signed travel used in % (the side named where mt knows which compresses)
 * with "FAIL" beyond 100 %, then pass/FAIL over the axes (FAIL too when fail); "-" where
 * there is no limit or the side reached has none (has[i] 0) (report_modes.c). */
void vo_rep_travel_cells(vo_doc *d, const vo_mount *mt, int has_travel, const vo_travel *t,
                         const double *used, const int *has, int fail);

/* Resolutions (SI) of the report's tables: 0.001 mm, 0.1 mm, 0.1 N/mm, 0.0001 deg ... */
#define VO_RES_FINE 1e-6
#define VO_RES_LEN 1e-4
#define VO_RES_K 100.0
#define VO_RES_C 1.0
#define VO_RES_ANGLE (1e-4 * VO_PI / 180)
#define VO_RES_ANGLE_DESIGN (1e-2 * VO_PI / 180)

/* ---- PLplot on a private stream (plot.c) ---- */
typedef struct vo_plot {
    int old_stream, stream;
    vo_outfile out;              /* path and temporary of the SVG */
    int open;
} vo_plot;

/* Start an SVG plot DIR/NAME of w x h points, nx x ny panels (each plenv advances), on a
 * new stream with vibopt's palette. */
vibopt_status vo_plot_begin(vo_plot *pl, const char *dir, const char *name, int w, int h,
                            int nx, int ny, char *err);
/* Finish the plot, restore the caller's stream and rename the file into place. */
vibopt_status vo_plot_end(vo_plot *pl, char *err);

/* ---- labels that keep off each other and the markers (plot_labels.c) ---- */
#define VO_LABEL_BOXES 256

typedef struct vo_lbox {
    double x0, x1, y0, y1;       /* world units */
} vo_lbox;

typedef struct vo_labels {
    size_t n;
    vo_lbox box[VO_LABEL_BOXES]; /* markers and labels placed so far */
    double cw, ch;               /* one character's width and line height, world units */
    double lim[4];               /* the window: xmin, xmax, ymin, ymax */
} vo_labels;

/* Start placing labels of character scale chr in the current PLplot viewport (the page
 * has nx x ny subpages); vo_labels_setup does the same from given sizes (no PLplot). */
void vo_labels_init(vo_labels *L, double chr, int nx, int ny);
void vo_labels_setup(vo_labels *L, double cw, double ch, const double lim[4]);
/* Keep labels off a marker at (x, y) of half sizes rx, ry (in character sizes). */
void vo_labels_marker(vo_labels *L, double x, double y, double rx, double ry);
/* The area box b shares with everything placed so far. */
double vo_labels_overlap(const vo_labels *L, const vo_lbox *b);
/* Place a label of nchars beside (x, y): the first free place in order ("rlab...": right,
 * left, above, below; e f above and below starting at x, g h ending at x), else the place
 * inside the window that overlaps least; it is then taken. vo_labels_put also draws text. */
vo_lbox vo_labels_place(vo_labels *L, double x, double y, size_t nchars, const char *order);
void vo_labels_put(vo_labels *L, double x, double y, const char *text, const char *order);

/* Palette indices set by vo_plot_begin. */
enum {
    VO_C_BG, VO_C_FG, VO_C_GREY, VO_C_BEFORE, VO_C_AFTER, VO_C_GREEN, VO_C_IDLE,
    VO_C_CRUISE, VO_C_LIGHT, VO_C_PURPLE, VO_C_IDLE_DARK, VO_C_CRUISE_DARK, VO_C_NCOLORS
};

/* Advance to the next panel and draw its box: viewport leaving `right` (fraction) free
 * for a legend, PLplot box options (e.g. "bcnst", "bcnstl" for log). */
void vo_plot_frame(double xlo, double xhi, double ylo, double yhi, double right,
                   const char *xopt, const char *yopt);
/* A diamond marker of half sizes rx, ry in world units. */
void vo_plot_diamond(double x, double y, double rx, double ry, int filled);

/* Axis range [lo, hi] of the values, widened by frac of the span and never empty. */
void vo_plot_range(const double *v, size_t n, double frac, double *lo, double *hi);

/* ---- what the sections and plots share (report.c) ---- */
#define VO_REP_MAXBANDS 64

struct vibopt_shock;
struct vibopt_harmonic;
struct vibopt_optimize_result;

typedef struct vo_rep {
    const vibopt_run *run;
    const vibopt_report_cfg *cfg;
    const struct vibopt_optimize_result *opt;  /* NULL when not optimised */
    size_t ndesigns;             /* 1 (analysis only) or 2 (before, after) */
    const vibopt_problem *p[2];
    const vibopt_analysis *a[2];
    const char *label[2];        /* "as given" / "optimised", or "design" */
    struct vibopt_shock *shock[2];       /* per design, NULL without shocks */
    struct vibopt_harmonic *harm[2];     /* per design, NULL without harmonics */
    int shock_ok[2], harm_ok[2];
    const char *dir;
    int plots;                   /* 0: tables only */
    vibopt_status plot_status;   /* first plot failure (report still written) */
    char *err;                   /* VO_ERRMSG_MAX bytes */
    size_t nbands;
    vo_band bands[VO_REP_MAXBANDS];
} vo_rep;

/* vo_rep_isolation: harmonic idx's isolation_db table of the mounts with an attachment
 * (report/report_attach.c); nothing without attachments. */
void vo_rep_isolation(const vo_rep *r, size_t idx, vo_doc *d);

/* A plot: writes DIR/file for item idx (a shock or harmonic case; else ignored). */
typedef vibopt_status (*vo_plot_fn)(const vo_rep *r, size_t idx, const char *file);

/* Draw fn into file and show it under caption; failures are noted in the document and
 * kept in r->plot_status. */
void vo_rep_plot(vo_rep *r, vo_doc *d, vo_plot_fn fn, size_t idx, const char *file,
                 const char *caption);

/* Sections (report_sections.c, report_responses.c, report_opt.c). */
void vo_rep_problem(vo_rep *r, vo_doc *d);
/* The executive summary table (report_summary.c), first after the verdict. */
void vo_rep_summary(vo_rep *r, vo_doc *d);
void vo_rep_design(vo_rep *r, vo_doc *d);
void vo_rep_modes(vo_rep *r, vo_doc *d);
void vo_rep_stiffness_centres(vo_rep *r, vo_doc *d);
void vo_rep_tra(vo_rep *r, vo_doc *d);  /* report_tra.c; nothing without an engine block */
void vo_rep_static(vo_rep *r, vo_doc *d);
void vo_rep_shock(vo_rep *r, vo_doc *d);
void vo_rep_harmonic(vo_rep *r, vo_doc *d);
void vo_rep_mounts(vo_rep *r, vo_doc *d);   /* report_mounts.c: the specification sheet */
void vo_rep_objective(vo_rep *r, vo_doc *d);
void vo_rep_optimizer(vo_rep *r, vo_doc *d);
void vo_rep_robust(vo_rep *r, vo_doc *d);  /* report_robust.c; nothing without tolerances */
void vo_rep_events(vo_rep *r, vo_doc *d);  /* report_events.c; nothing without events */
/* report_sensitivity.c and its heat map (plot_sensitivity.c); nothing without a table */
void vo_rep_sensitivity(vo_rep *r, vo_doc *d);
vibopt_status vo_plot_sensitivity(const vo_rep *r, size_t idx, const char *file);
void vo_rep_doe(vo_rep *r, vo_doc *d);     /* report_doe.c; nothing without doe: */
void vo_rep_correlation(vo_rep *r, vo_doc *d); /* report_doe.c; nothing without measured: */

/* Plots (plot_charts.c, plot_layout.c, plot_responses.c). */
vibopt_status vo_plot_freqmap(const vo_rep *r, size_t idx, const char *file);
vibopt_status vo_plot_ked(const vo_rep *r, size_t idx, const char *file);
vibopt_status vo_plot_layout(const vo_rep *r, size_t idx, const char *file);
vibopt_status vo_plot_shock(const vo_rep *r, size_t idx, const char *file);
vibopt_status vo_plot_harmonic(const vo_rep *r, size_t idx, const char *file);
/* 1 when harmonic idx applies a force (so it has a transmissibility); 0 for a pure moment. */
int vo_harmonic_applies_force(const vo_rep *r, size_t idx);
vibopt_status vo_plot_convergence(const vo_rep *r, size_t idx, const char *file);

/* The dynamic-rate plot of mount axis idx = 3 m + axis (plot_dynamic.c): |k*| (N/mm) and
 * loss angle (deg) against frequency, log f. vo_dyn_window: its frequency axis (Hz),
 * whole decades taking in, with a factor 2 to spare, every harmonic sweep, spec frequency,
 * the idle firing frequency and the form's own frequencies (table rows, hydro peak and fc).
 * vo_dyn_series: n >= 2 points
 * log-spaced over [flo, fhi] into f (Hz), kmag (|k*|, N/mm) and angle (deg, NAN where
 * k* = 0) of axis a of mt about tangent rate kt (N/m). */
vibopt_status vo_plot_dyn_rate(const vo_rep *r, size_t idx, const char *file);
void vo_dyn_window(const vibopt_problem *p, const vo_dyn *d, double *flo, double *fhi);
void vo_dyn_series(const vo_mount *mt, int a, double kt, double flo, double fhi, size_t n,
                   double *f, double *kmag, double *angle);

/* Engine-order sweeps (report_orders.c): an order as text ("2", "0.5") into buf;
 * 1 when h has a force or moment vector besides any crank torque; the section with the
 * mount force against engine speed per order and the Campbell diagram (nothing without an
 * order sweep); a DOF's or a force's peak frequency f of sweep x as the table shows it (an
 * order sweep's in rpm) into buf. */
const char *vo_rep_order_text(const vo_harmonic *h, char *buf, size_t len);
int vo_harmonic_has_vector(const vo_harmonic *h);
void vo_rep_orders(vo_rep *r, vo_doc *d);
const char *vo_rep_peak_at(const struct vibopt_harmonic_result *x, double f, char *buf,
                           size_t len);
vibopt_status vo_plot_order_forces(const vo_rep *r, size_t idx, const char *file);
vibopt_status vo_plot_campbell(const vo_rep *r, size_t idx, const char *file);
/* vo_convergence_series: the convergence plot's points from o's history into x
 * (evaluations), y (best objective) and feasible (o->nhistory room each); returns how many.
 * y is the best objective of a feasible design so far, or, before the first feasible
 * design, of an infeasible one: never rising within either run (a catalogue design scoring
 * above the continuous best is not in it: the plot marks the final design apart). */
struct vibopt_optimize_result;
size_t vo_convergence_series(const struct vibopt_optimize_result *o, double *x, double *y,
                             int *feasible);
/* vo_campbell_window: the Campbell diagram's speed (rpm) and frequency (Hz) axes' tops for
 * p, the natural frequencies modes_hz of every design drawn and the no orders o: the
 * frequency axis takes in every order line over the whole speed window, with room for its
 * label, and the modes. vo_campbell_labels: the boxes of the order labels ("x2", no of them,
 * at each line's end) then of the mode labels ("12.3 Hz", nmodes, at the right; an empty box
 * for a mode outside the window) into boxes, placed by L, none over another label or a
 * crossing of an order line and a mode. */
void vo_campbell_window(const vibopt_problem *p, const double *modes_hz, size_t nmodes,
                        const double *o, size_t no, double *xmax, double *ymax);
void vo_campbell_labels(vo_labels *L, const double *modes_hz, size_t nmodes, const double *o,
                        size_t no, double xmax, double ymax, vo_lbox *boxes);

#endif
