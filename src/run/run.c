/* run/run.c: the run pipeline of one problem: optimise, analyse the design as given and the
 * optimised one, write every output file. The command and each study variant use it. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/run.h"
#include "vibopt/analysis.h"
#include "vibopt/report.h"
#include "core/error.h"
#include "core/fileio.h"
#include "core/parallel.h"
#include "output/csv.h"
#include "output/finite.h"
#include "output/results.h"
#include "output/export.h"
#include "design/robust.h"
#include "vibopt/sensitivity.h"
#include "design/doe.h"
#include "model/problem_impl.h"
#include "core/blas.h"

struct vibopt_pipeline {
    const vibopt_problem *p;
    vibopt_pipeline_cfg cfg;
    int check_only;                       /* created without a cfg: vibopt_pipeline_check only */
    vibopt_optimizer *opt;
    vibopt_optimizer *volatile running;   /* the optimisation under way, for stop requests */
    vibopt_analysis *a[2];                /* the design as given (when optimised), the final */
    int analysed[2];                      /* a[i] ended well: its warnings count */
    vibopt_robustness *robust;            /* tolerance Monte Carlo of the final design */
    vibopt_sensitivity *sens;             /* its sensitivity table (contract 12.1), or NULL */
    vibopt_doe *doe;                      /* doe: (contract 12.2) of the design as given */
    vibopt_correlation *corr;             /* measured: (contract 12.3) of the final design */
    vibopt_problem *det_p;                /* robust optimisation: the file without robust: */
    vibopt_optimizer *det_opt;            /* and its (deterministic) optimisation */
    vibopt_run run;
    int have_run;
    char dir[VO_PATH_MAX];
    char errmsg[VO_ERRMSG_MAX];
};

/* ---- the output writers: every call to them is in this block --------------------------- */

/* The results directory: cfg->dir, or cfg->dir/cfg->subdir. */
static vibopt_status out_path(const vibopt_pipeline_cfg *c, char *dir, char *err)
{
    return vo_output_dir(c->dir, c->subdir, dir, VO_PATH_MAX, err);
}

/* A fresh staging directory beside dir (refused when dir may not be replaced). */
static vibopt_status stage_begin(const char *dir, char *stage, char *err)
{
    return vo_stage_create(dir, stage, VO_PATH_MAX, err);
}

/* Swap the staged results into place (on failure the stage is left to the caller). */
static vibopt_status stage_end(const char *stage, const char *dir, char *err)
{
    return vo_stage_commit(stage, dir, err);
}

/* Before any computing: the results directory may be used (the checks of the write, made
 * early so that a refusal costs no run); every rank learns the writer's verdict. */
static vibopt_status output_usable(vibopt_pipeline *h)
{
    char err[VO_ERRMSG_MAX] = "";
    if (h->check_only)
        return vo_set_error(h->errmsg, VIBOPT_EARG, "no results directory given");
    if (!h->cfg.stage_output)
        return VIBOPT_OK; /* a study variant's directory, or none (a run in memory) */
    if (!h->cfg.dir)
        return vo_set_error(h->errmsg, VIBOPT_EARG, "no results directory given");
    vibopt_status st = out_path(&h->cfg, h->dir, err);
    vo_exec ex = {1, h->cfg.dist};
    if (st == VIBOPT_OK && vo_exec_writer(&ex))
        st = vo_output_check(h->dir, h->cfg.problem_path ? h->cfg.problem_path : h->p->file,
                             h->cfg.keep_study, err);
    st = vo_exec_agree(&ex, st, err);
    h->dir[0] = '\0';
    if (st != VIBOPT_OK)
        vo_set_error(h->errmsg, st, "%s", err);
    return st;
}

/* Remove the stage after a failure; a study carried into it goes back to dir first. */
static void stage_abort_keeping(const char *stage, const char *dir, int moved)
{
    char olds[VO_PATH_MAX + 8], news[VO_PATH_MAX + 8];
    snprintf(olds, sizeof olds, "%s/study", dir);
    snprintf(news, sizeof news, "%s/study", stage);
    if (moved && rename(news, olds) != 0)
        vo_rmtree(news);
    vo_rmtree(stage);
}

/* results.json, the CSV histories and the report of the run into dir. */
static vibopt_status write_files(const vibopt_pipeline *h, const char *dir, char *err)
{
    vibopt_status st = vo_results_write(&h->run, dir, err);
    if (st == VIBOPT_OK)
        st = vo_csv_write(&h->run, dir, err);
    if (st == VIBOPT_OK)
        st = vo_export_write(&h->run, h->cfg.export_formats | h->p->export_formats, dir, err);
    if (st == VIBOPT_OK) {
        vibopt_report_cfg rc = {h->cfg.command_line, h->cfg.problem_path, h->cfg.no_plots, err,
                                VO_ERRMSG_MAX, h->cfg.summary_only};
        st = vibopt_report_write(&h->run, dir, &rc);
    }
    return st;
}

/* ---- the pipeline ------------------------------------------------------------------------ */

vibopt_pipeline *vibopt_pipeline_create(const vibopt_problem *p, const vibopt_pipeline_cfg *cfg)
{
    if (!p)
        return NULL;
    vibopt_pipeline *h = calloc(1, sizeof *h);
    if (!h)
        return NULL;
    h->p = p;
    if (cfg)
        h->cfg = *cfg;
    h->check_only = !cfg;
    return h;
}

/* Free what a run made. */
static void reset(vibopt_pipeline *h)
{
    h->running = NULL;
    vibopt_optimize_free(h->opt);
    h->opt = NULL;
    for (int i = 0; i < 2; i++) {
        vibopt_analysis_free(h->a[i]);
        h->a[i] = NULL;
        h->analysed[i] = 0;
    }
    vibopt_robustness_free(h->robust);
    h->robust = NULL;
    vibopt_sensitivity_free(h->sens);
    h->sens = NULL;
    vibopt_doe_free(h->doe);
    h->doe = NULL;
    vibopt_correlation_free(h->corr);
    h->corr = NULL;
    vibopt_optimize_free(h->det_opt);
    h->det_opt = NULL;
    vibopt_problem_free(h->det_p);
    h->det_p = NULL;
    memset(&h->run, 0, sizeof h->run);
    h->have_run = 0;
    h->dir[0] = '\0';
    h->errmsg[0] = '\0';
}

void vibopt_pipeline_free(vibopt_pipeline *h)
{
    if (!h)
        return;
    reset(h);
    free(h);
}

vibopt_status vibopt_pipeline_check(vibopt_pipeline *h)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(h, VIBOPT_EARG);
    reset(h);
    if (!vibopt_problem_has_design(h->p))
        return VIBOPT_OK;
    h->opt = vibopt_optimize_create(h->p, NULL);
    if (!h->opt)
        return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "out of memory");
    vibopt_status st = vibopt_optimize_check(h->opt);
    if (st != VIBOPT_OK)
        vo_set_error(h->errmsg, st, "%s", vibopt_optimize_errmsg(h->opt));
    return st;
}

/* Optimise h->p; *design receives the optimised design. OK or EINFEASIBLE go on. */
static vibopt_status optimise(vibopt_pipeline *h, const vibopt_problem **design)
{
    vibopt_optimize_cfg oc = {h->cfg.progress, h->cfg.progress_user, h->cfg.progress_every,
                              h->cfg.jobs, h->cfg.dist};
    h->opt = vibopt_optimize_create(h->p, &oc);
    if (!h->opt)
        return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "out of memory");
    h->running = h->opt;
    vibopt_status st = vibopt_optimize_run(h->opt);
    h->running = NULL;
    if (st != VIBOPT_OK && st != VIBOPT_EINFEASIBLE)
        return vo_set_error(h->errmsg, st, "%s", vibopt_optimize_errmsg(h->opt));
    *design = vibopt_optimize_design(h->opt);
    if (!*design)
        return vo_set_error(h->errmsg, VIBOPT_ENUMERIC, "the optimiser returned no design");
    return st;
}

/* Analyse design q into h->a[i]; what (NULL or "optimised design: ") heads a failure's
 * message after the problem's name, so that a failure of the optimiser's design is not
 * read as one of the design as written (which may analyse well). */
static vibopt_status analyse(vibopt_pipeline *h, int i, const vibopt_problem *q,
                             const char *what)
{
    h->a[i] = vibopt_analysis_create(q);
    if (!h->a[i])
        return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "%s: %sout of memory or singular mass "
                            "matrix", vibopt_problem_name(q), what ? what : "");
    vibopt_status st = vibopt_analysis_run(h->a[i], q);
    if (st != VIBOPT_OK)
        return vo_set_error(h->errmsg, st, "%s: %s%s", vibopt_problem_name(q), what ? what : "",
                            vibopt_analysis_errmsg(h->a[i]));
    h->analysed[i] = 1;
    return VIBOPT_OK;
}

/* With sensitivity: (or --sensitivity): the table of the final design fin, its design
 * variables at the optimiser's final values (r, NULL when not optimised: as written). */
static vibopt_status sensitivities(vibopt_pipeline *h, const vibopt_problem *fin,
                                   const vibopt_optimize_result *r)
{
    double *x = NULL;
    size_t nv = r ? r->nvars : 0;
    if (nv && !(x = malloc(nv * sizeof *x)))
        return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "sensitivity: out of memory");
    for (size_t i = 0; i < nv; i++)
        x[i] = r->vars[i].final;
    h->sens = vibopt_sensitivity_create(fin, x);
    free(x);
    if (!h->sens)
        return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "sensitivity: out of memory");
    vibopt_status st = vibopt_sensitivity_run(h->sens);
    if (st != VIBOPT_OK)
        return vo_set_error(h->errmsg, st, "sensitivity: %s", vibopt_sensitivity_errmsg(h->sens));
    return VIBOPT_OK;
}

/* The deterministic optimum of a robust file: the same file optimised without robust:
 * (its yields are shown beside the robust optimum's); NULL in *det when it found none. */
static vibopt_status deterministic(vibopt_pipeline *h, const vibopt_problem **det, int *feasible)
{
    *det = NULL;
    *feasible = 0;
    vibopt_optimize_cfg oc = {NULL, NULL, 0, h->cfg.jobs, h->cfg.dist}; /* quiet, spread */
    if (!(h->det_p = vo_robust_deterministic(h->p)) ||
        !(h->det_opt = vibopt_optimize_create(h->det_p, &oc)))
        return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "out of memory");
    h->running = h->det_opt;
    vibopt_status st = vibopt_optimize_run(h->det_opt);
    h->running = NULL;
    if (st != VIBOPT_OK && st != VIBOPT_EINFEASIBLE)
        return vo_set_error(h->errmsg, st, "deterministic optimisation: %s",
                            vibopt_optimize_errmsg(h->det_opt));
    *det = vibopt_optimize_design(h->det_opt);
    *feasible = st == VIBOPT_OK;
    return VIBOPT_OK;
}

/* With tolerances: the Monte Carlo of the final design fin; after a robust optimisation
 * also the fresh sample and the deterministic optimum beside it. */
static vibopt_status robustness(vibopt_pipeline *h, const vibopt_problem *fin, int optimised)
{
    char msg[VO_ERRMSG_MAX] = "";
    if (!h->p->tol.present)
        return VIBOPT_OK;
    vo_exec ex = {h->cfg.jobs > 1 ? h->cfg.jobs : 1, h->cfg.dist}; /* the samples spread */
    vibopt_status st = vo_robust_analyse(h->p, fin, &ex, &h->robust, msg);
    if (st != VIBOPT_OK)
        return vo_set_error(h->errmsg, st, "tolerances%s: %s",
                            optimised ? " (optimised design)" : "", msg);
    if (!optimised || !h->p->robust.present)
        return VIBOPT_OK;
    const vibopt_problem *det;
    int det_ok;
    if ((st = deterministic(h, &det, &det_ok)) != VIBOPT_OK)
        return st;
    if (h->det_opt && vibopt_optimize_get(h->det_opt)->interrupted)
        det = NULL; /* an interrupted run is no optimum to compare with */
    st = vo_robust_compare(h->p, fin, det, det_ok, &ex, h->robust, msg);
    if (st != VIBOPT_OK)
        return vo_set_error(h->errmsg, st, "robust: %s", msg);
    return VIBOPT_OK;
}

/* doe: the design of experiments over the box of the design as given (threads and ranks);
 * measured: the final design's modes against the measured ones. */
static vibopt_status workflow(vibopt_pipeline *h)
{
    char msg[VO_ERRMSG_MAX] = "";
    if (h->p->doe.present) {
        if (!(h->doe = vibopt_doe_create(h->p)))
            return vo_set_error(h->errmsg, VIBOPT_ENOMEM, "doe: out of memory");
        vo_exec ex = {h->cfg.jobs > 1 ? h->cfg.jobs : 1, h->cfg.dist}; /* the points spread */
        vibopt_status st = vo_doe_run(h->doe, &ex);
        if (st != VIBOPT_OK)
            return vo_set_error(h->errmsg, st, "%s", vibopt_doe_errmsg(h->doe));
    }
    const vo_measured *ms = &h->p->measured;
    if (!ms->nmodes)
        return VIBOPT_OK;
    const vibopt_modes *m = vibopt_analysis_modes(h->a[1]);
    size_t n = m->n;
    double *hz = malloc(ms->nmodes * sizeof *hz);
    double *sh = ms->has_shapes ? malloc(ms->nmodes * n * sizeof *sh) : NULL;
    vibopt_status st = hz && (sh || !ms->has_shapes) ? VIBOPT_OK : VIBOPT_ENOMEM;
    for (size_t i = 0; st == VIBOPT_OK && i < ms->nmodes; i++) {
        hz[i] = ms->modes[i].freq_hz;
        if (sh)
            memcpy(sh + i * n, ms->modes[i].shape, n * sizeof *sh);
    }
    if (st == VIBOPT_OK &&
        !(h->corr = vibopt_correlate(n, ms->nmodes, hz, sh, n, m->freq_hz, m->shape, msg,
                                     sizeof msg)))
        st = VIBOPT_EARG;
    else if (st != VIBOPT_OK)
        snprintf(msg, sizeof msg, "out of memory");
    free(hz);
    free(sh);
    if (st != VIBOPT_OK)
        return vo_set_error(h->errmsg, st, "measured: %s", msg);
    return VIBOPT_OK;
}

/* Paths in msg that name a file of the stage name it where it was to go (dir). */
static void unstage_message(char *msg, const char *stage, const char *dir)
{
    char out[VO_ERRMSG_MAX];
    size_t n = strlen(stage), used = 0;
    const char *s = msg, *hit;
    while ((hit = strstr(s, stage)) != NULL && used < sizeof out) {
        used += (size_t)snprintf(out + used, sizeof out - used, "%.*s%s", (int)(hit - s), s, dir);
        s = hit + n;
    }
    if (s != msg && used < sizeof out) {
        snprintf(out + used, sizeof out - used, "%s", s);
        snprintf(msg, VO_ERRMSG_MAX, "%s", out);
    }
}

/* --resume: DIR/study into the stage, so that the finished variants survive the swap. A link
 * or special file met in it is refused (nothing is written through a link planted in the
 * results). *moved: the study is in the stage (put back should the write fail). */
static vibopt_status carry_study(const char *dir, const char *stage, int *moved, char *err)
{
    char olds[VO_PATH_MAX + 8], news[VO_PATH_MAX + 8];
    snprintf(olds, sizeof olds, "%s/study", dir);
    snprintf(news, sizeof news, "%s/study", stage);
    *moved = 0;
    vibopt_status st = vo_tree_plain(olds, err);
    if (st != VIBOPT_OK)
        return st;
    if (rename(olds, news) != 0)
        return errno == ENOENT ? VIBOPT_OK /* no study yet: fine */
                               : vo_set_error(err, VIBOPT_EIO, "%s: cannot keep the finished "
                                              "study: %s", olds, strerror(errno));
    *moved = 1;
    /* checked again where it now is: a link planted between the check and the move */
    return vo_tree_plain(news, err);
}

/* Write everything into a staging directory and swap it in (the command's way). */
static vibopt_status write_staged(vibopt_pipeline *h, char *err)
{
    char stage[VO_PATH_MAX];
    int moved = 0;
    vibopt_status st = stage_begin(h->dir, stage, err);
    if (st != VIBOPT_OK)
        return st;   /* VIBOPT_EARG: a directory vibopt may not replace, the caller's argument */
    st = write_files(h, stage, err);
    if (st == VIBOPT_OK && h->cfg.keep_study)
        st = carry_study(h->dir, stage, &moved, err);
    if (st == VIBOPT_OK)
        st = vo_manifest_write(stage, err);
    if (st == VIBOPT_OK)
        st = stage_end(stage, h->dir, err);
    if (st != VIBOPT_OK)
        stage_abort_keeping(stage, h->dir, moved);
    unstage_message(err, stage, h->dir);
    return st;
}

/* Write the outputs of h->run into the results directory. */
static vibopt_status write_outputs(vibopt_pipeline *h)
{
    char err[VO_ERRMSG_MAX] = "";
    vibopt_status st;
    if (!h->cfg.dir && !h->check_only)
        return VIBOPT_OK;       /* a run in memory (a cfg without dir): nothing to write */
    if (!h->cfg.dir)
        return vo_set_error(h->errmsg, VIBOPT_EARG, "no results directory given");
    if (out_path(&h->cfg, h->dir, err) != VIBOPT_OK) {
        h->dir[0] = '\0';
        return vo_set_error(h->errmsg, VIBOPT_EARG, "%s", err);
    }
    vo_exec ex = {1, h->cfg.dist};
    if (!vo_exec_writer(&ex))
        st = VIBOPT_OK;         /* an MPI run: rank 0 writes */
    else if (h->cfg.stage_output)
        st = write_staged(h, err);
    else if ((st = vo_mkdirs(h->dir, err)) == VIBOPT_OK)
        st = write_files(h, h->dir, err);
    /* every rank learns how the writing went, and none goes on (to a study writing into
     * the same directory) before the results are in place */
    st = vo_exec_agree(&ex, st, err);
    if (st != VIBOPT_OK)
        vo_set_error(h->errmsg, st, "%s", err);
    return st;
}

vibopt_status vibopt_pipeline_run(vibopt_pipeline *h)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(h, VIBOPT_EARG);
    /* the whole file is valid or nothing runs: an analysis-only run must refuse a design
     * section the optimiser would refuse (e.g. an unknown algorithm), as --check does */
    vibopt_status cst = h->cfg.analyze_only || h->check_only ? vibopt_pipeline_check(h)
                                                             : VIBOPT_OK;
    if (cst != VIBOPT_OK)
        return cst;
    reset(h);
    if ((cst = output_usable(h)) != VIBOPT_OK)
        return cst;
    const vibopt_problem *fin = h->p;
    int optimised = vibopt_problem_has_design(h->p) && !h->cfg.analyze_only;
    vibopt_status ost = optimised ? optimise(h, &fin) : VIBOPT_OK;
    if (ost != VIBOPT_OK && ost != VIBOPT_EINFEASIBLE)
        return ost;
    vibopt_status st = optimised ? analyse(h, 0, h->p, NULL) : VIBOPT_OK;
    if (st == VIBOPT_OK)
        st = analyse(h, 1, fin, optimised ? "optimised design: " : NULL);
    if (st == VIBOPT_OK)
        st = robustness(h, fin, optimised);
    const vibopt_optimize_result *r = optimised ? vibopt_optimize_get(h->opt) : NULL;
    if (st == VIBOPT_OK && (h->cfg.sensitivity || h->p->sensitivity))
        st = sensitivities(h, fin, r);
    if (st == VIBOPT_OK)
        st = workflow(h);
    if (st != VIBOPT_OK)
        return st;
    char ys[VO_ERRMSG_MAX / 2]; /* a robust optimum's fresh yields short: infeasible too */
    size_t nshort = vo_robust_short_text(h->robust, ys, sizeof ys);
    int feasible = (r ? r->feasible : 1) && !nshort;
    vibopt_run run = {h->p, fin, h->a[1], h->a[0], r, feasible, h->robust, h->cfg.jobs,
                      vibopt_sensitivity_get(h->sens), vibopt_doe_get(h->doe), h->corr};
    char ferr[VO_ERRMSG_MAX];   /* nothing written, nothing printed, with a non-finite output */
    if ((st = vo_finite_check_run(&run, ferr, sizeof ferr)) != VIBOPT_OK)
        return vo_set_error(h->errmsg, st, "%s: %s", vibopt_problem_name(fin), ferr);
    h->run = run;
    h->have_run = 1;
    st = write_outputs(h);
    if (st == VIBOPT_OK && ost == VIBOPT_EINFEASIBLE)
        st = vo_set_error(h->errmsg, ost, "%.*s%s%s", VO_ERRMSG_MAX / 2 - 8,
                          vibopt_optimize_errmsg(h->opt), nshort ? "; " : "", ys);
    else if (st == VIBOPT_OK && !feasible)
        st = vo_set_error(h->errmsg, VIBOPT_EINFEASIBLE, "optimisation ended infeasible: %s", ys);
    return st;
}

const vibopt_run *vibopt_pipeline_get(const vibopt_pipeline *h)
{
    VO_ARG(h, NULL);
    return h->have_run ? &h->run : NULL;
}

const char *vibopt_pipeline_dir(const vibopt_pipeline *h) { return h ? h->dir : NULL; }

int vibopt_pipeline_interrupted(const vibopt_pipeline *h)
{
    VO_ARG(h, 0);
    return h->opt && vibopt_optimize_get(h->opt)->interrupted;
}

size_t vibopt_pipeline_warning_count(const vibopt_pipeline *h)
{
    VO_ARG(h, 0);
    size_t n = 0;
    for (int i = 0; i < 2; i++)
        if (h->analysed[i])
            n += vibopt_analysis_warning_count(h->a[i]);
    return n;
}

const char *vibopt_pipeline_warning(const vibopt_pipeline *h, size_t i)
{
    VO_ARG(h, NULL);
    for (int k = 0; k < 2; k++) {
        size_t n = h->analysed[k] ? vibopt_analysis_warning_count(h->a[k]) : 0;
        if (i < n)
            return vibopt_analysis_warning(h->a[k], i);
        i -= n;
    }
    return NULL;
}

int vibopt_pipeline_request_stop(vibopt_pipeline *h)
{
    VO_ARG(h, 0);
    vibopt_optimizer *o = h->running;
    if (o)
        vibopt_optimize_request_stop(o);
    return o != NULL;
}

const char *vibopt_pipeline_errmsg(const vibopt_pipeline *h)
{
    return h ? h->errmsg : VO_NO_HANDLE;
}
