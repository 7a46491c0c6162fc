/* study/study.c: runs a trade study: each variant loaded, then optimised, analysed and reported
 * by the run pipeline (run.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/run.h"
#include "core/fileio.h"
#include "core/parallel.h"
#include "core/sha256.h"
#include "study/study_impl.h"
#include "study/study_run_impl.h"
#include "core/blas.h"

int vibopt_problem_has_study(const vibopt_problem *p)
{
    return p && p->study;
}

vibopt_study *vibopt_study_create(const vibopt_problem *p, const vibopt_study_cfg *cfg)
{
    VO_ARG(p, NULL);
    if (!vibopt_problem_has_study(p))
        return NULL;
    vibopt_study *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->p = p;
    s->def = p->study;
    if (cfg)
        s->cfg = *cfg;
    if (!s->cfg.dir)
        s->cfg.dir = "results/study";
    s->res.nvariants = s->def->nvariants;
    s->res.variants = calloc(s->def->nvariants ? s->def->nvariants : 1, sizeof *s->res.variants);
    if (!s->res.variants) {
        free(s);
        return NULL;
    }
    for (size_t i = 0; i < s->def->nvariants; i++)
        vo_study_variant_absent(&s->res.variants[i], s->def->variants[i].name);
    return s;
}

void vibopt_study_free(vibopt_study *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->res.npoints; i++)
        free(s->res.points[i].vars);
    free(s->res.points);
    free(s->res.var_names);
    free(s->res.variants);
    free(s);
}

const vibopt_study_result *vibopt_study_get(const vibopt_study *s) { return s ? &s->res : NULL; }
const char *vibopt_study_errmsg(const vibopt_study *s) { return s ? s->errmsg : VO_NO_HANDLE; }

size_t vibopt_study_kept(const vibopt_study *s, size_t *count, char *names, size_t cap)
{
    size_t kept = 0, used = 0;
    VO_ARG(s, 0);
    if (names && cap)
        names[0] = '\0';
    for (size_t i = 0; i < s->def->nvariants; i++) {
        const vo_variant *var = &s->def->variants[i];
        char vdir[VO_PATH_MAX], hash[65];
        vibopt_study_variant v;
        memset(&v, 0, sizeof v);
        snprintf(vdir, sizeof vdir, "%s/variants/%s", s->cfg.dir, var->name);
        vo_sha256_hex(var->text, var->len, hash);
        if (!vo_study_load_variant(vdir, &v, hash))
            continue;
        if (names && used < cap) {
            int w = snprintf(names + used, cap - used, "%s%s", kept ? ", " : "", var->name);
            used += w > 0 ? (size_t)w : 0;
        }
        kept++;
    }
    if (count)
        *count = s->def->nvariants;
    return kept;
}

/* One variant under way: its pipeline, for stop requests. */
typedef struct vo_item_run {
    vibopt_study *s;
    vibopt_pipeline *h;
} vo_item_run;

static void on_progress(void *user, size_t evals, double best)
{
    vo_item_run *it = user;
    vibopt_study *s = it->s;
    if (!vo_study_parallel(s)) { /* s->prog belongs to this variant alone */
        s->prog.evaluations = evals;
        s->prog.best = best;
        vo_study_report(s);
    }
    if (vo_study_stopped(s) && it->h)
        vibopt_pipeline_request_stop(it->h);
}

/* Optimise (when q has a design), analyse and write into vdir through the run pipeline, and
 * fill v's figures. */
static vibopt_status run_problem(vibopt_study *s, const vibopt_problem *q,
                                 vibopt_study_variant *v, const char *vdir, char *err)
{
    vo_item_run it = {s, NULL};
    vibopt_pipeline_cfg pc = {0};
    pc.dir = vdir;
    pc.command_line = s->cfg.command_line;
    pc.problem_path = s->p->file;
    pc.no_plots = s->cfg.no_plots;
    pc.progress = on_progress;
    pc.progress_user = &it;
    pc.progress_every = 100;
    pc.jobs = s->cfg.jobs; /* inside a variant item its multistart shares the study's threads */
    v->optimised = vibopt_problem_has_design(q);
    vibopt_pipeline *h = vibopt_pipeline_create(q, &pc);
    if (!h)
        return vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    it.h = h;
    vibopt_status st = vibopt_pipeline_run(h);
    it.h = NULL;
    const vibopt_run *run = vibopt_pipeline_get(h);
    if (st == VIBOPT_EINFEASIBLE) /* a finished variant; its status says it */
        st = VIBOPT_OK;
    if (st != VIBOPT_OK)
        vo_set_error(err, st, "%s", vibopt_pipeline_errmsg(h));
    if (run) {
        vo_study_figures(v, run->final_design, run->final, run->opt);
        if (run->opt) /* the run's verdict: the checks and a robust optimum's fresh yields */
            v->feasible = run->feasible;
        v->status = run->opt && !run->feasible ? VIBOPT_EINFEASIBLE : VIBOPT_OK;
        if (st == VIBOPT_OK && vibopt_pipeline_interrupted(h))
            st = VIBOPT_EINTERRUPTED;
    }
    vibopt_pipeline_free(h);
    return st;
}

/* A variant without figures: every number absent (NaN), every text empty. */
void vo_study_variant_absent(vibopt_study_variant *v, const char *name)
{
    memset(v, 0, sizeof *v);
    v->name = name;
    v->objective_initial = v->objective_final = v->binding_margin = NAN;
    v->f_min_hz = v->f_max_hz = v->min_decoupling = v->max_deflection = NAN;
    v->max_tilt = v->shock_utilisation = v->transmissibility = NAN;
}

/* v failed with st: no figures, no report to link, the message's head as its reason. */
static void variant_failed(vibopt_study_variant *v, vibopt_status st, const char *err)
{
    int optimised = v->optimised;
    vo_study_variant_absent(v, v->name);
    v->status = st;
    v->optimised = optimised;
    size_t len = strnlen(err, sizeof v->message - 1); /* err is longer than the field */
    memcpy(v->message, err, len);
    v->message[len] = '\0';
}

/* A finished variant of an earlier run whose problem text is unchanged: kept (a failed one
 * runs again: its failure may have been the disk's). */
static int kept_variant(const char *vdir, vibopt_study_variant *v, const char *hash)
{
    if (vo_study_load_variant(vdir, v, hash) &&
        (v->status == VIBOPT_OK || v->status == VIBOPT_EINFEASIBLE))
        return 1;
    vo_study_variant_absent(v, v->name);
    return 0;
}

/* DIR/variants/NAME, no link followed below the study directory. */
static vibopt_status variant_dir(const vibopt_study *s, const char *name, char *vdir,
                                 char *err)
{
    snprintf(vdir, VO_PATH_MAX, "%s/variants", s->cfg.dir);
    vibopt_status st = vo_mkdir_plain(vdir, err);
    snprintf(vdir, VO_PATH_MAX, "%s/variants/%s", s->cfg.dir, name);
    if (st == VIBOPT_OK && (st = vo_mkdir_plain(vdir, err)) == VIBOPT_OK)
        vo_clean_stale_temporaries(vdir); /* of a run killed while writing this variant */
    return st;
}

/* Variant i into v (a copy of its entry; the caller stores it), the failure's message in
 * msg. EINTERRUPTED: not finished (a resumed run does it again). */
static vibopt_status run_variant(vibopt_study *s, size_t i, vibopt_study_variant *v, char *msg)
{
    const vo_variant *var = &s->def->variants[i];
    char vdir[VO_PATH_MAX], hash[65], err[VO_ERRMSG_MAX] = "";
    vibopt_status st = variant_dir(s, var->name, vdir, err);
    if (st != VIBOPT_OK)
        return vo_set_error(msg, st, "%s", err);
    vo_sha256_hex(var->text, var->len, hash);
    if (!vo_study_parallel(s))
        vo_study_begin_item(s, i, var->name);
    if (s->cfg.resume && kept_variant(vdir, v, hash)) {
        v->name = var->name;
        v->skipped = 1;
        return VIBOPT_OK;
    }
    snprintf(v->report, sizeof v->report, "variants/%s/report.html", var->name);
    vibopt_problem *q = NULL;
    st = vo_study_load(s, i, &q, err);
    if (st == VIBOPT_OK)
        st = run_problem(s, q, v, vdir, err);
    vibopt_problem_free(q);
    if (st == VIBOPT_EINTERRUPTED)
        return vo_set_error(msg, st, "interrupted");
    if (st != VIBOPT_OK)
        variant_failed(v, st, err);
    vibopt_status sv = vo_study_save_variant(vdir, v, hash, err);
    if (sv != VIBOPT_OK)
        return vo_set_error(msg, sv, "%s", err);
    return st == VIBOPT_EIO ? vo_set_error(msg, st, "%s", err) : VIBOPT_OK;
}

/* A variant's row: its entry's bytes (plain data but the name, set again from the study),
 * so that a variant run on another rank arrives bit for bit. */
#define VARIANT_WIDTH ((sizeof(vibopt_study_variant) + sizeof(double) - 1) / sizeof(double))
#define ROW_WIDTH (VARIANT_WIDTH + 1) /* and the item's status */

static vibopt_status variant_item(void *ctx, size_t i, int w, double *row, char *msg)
{
    vibopt_study *s = ctx;
    vibopt_study_variant v;
    (void)w;
    vo_study_variant_absent(&v, s->def->variants[i].name);
    vibopt_status st = vo_study_stopped(s) ? vo_set_error(msg, VIBOPT_EINTERRUPTED, "interrupted")
                                           : run_variant(s, i, &v, msg);
    memcpy(row, &v, sizeof v);
    row[VARIANT_WIDTH] = (double)st;
    return st;
}

/* The progress record of a finished variant (from its row). */
static void variant_done(void *ctx, size_t i, const double *row)
{
    vibopt_study *s = ctx;
    vibopt_study_variant v;
    memcpy(&v, row, sizeof v);
    if (vo_study_parallel(s)) {
        vo_study_begin_item(s, i, s->def->variants[i].name);
        s->prog.evaluations = v.evaluations;
        s->prog.best = v.objective_final;
    }
    s->prog.finished = 1;
    s->prog.skipped = v.skipped;
    vo_study_report(s);
}

/* Every variant, side by side over the threads and ranks; the table as the serial loop
 * leaves it: the variants up to the first that failed or was interrupted. */
static vibopt_status run_variants(vibopt_study *s)
{
    size_t n = s->def->nvariants;
    if (n == 0)
        return VIBOPT_OK;
    double *rows = calloc(n * ROW_WIDTH, sizeof *rows);
    if (!rows)
        return vo_set_error(s->errmsg, VIBOPT_ENOMEM, "out of memory");
    vo_exec ex = {s->cfg.jobs, s->cfg.dist};
    char msg[VO_ERRMSG_MAX] = "";
    vibopt_status st = vo_map_notify(&ex, n, ROW_WIDTH, variant_item, variant_done, s, rows, msg);
    for (size_t i = 0; i < n; i++) {
        vibopt_study_variant *v = &s->res.variants[i];
        memcpy(v, rows + i * ROW_WIDTH, sizeof *v);
        v->name = s->def->variants[i].name;
        if (rows[i * ROW_WIDTH + VARIANT_WIDTH] != VIBOPT_OK)
            break; /* the first failure: the serial loop ends here too */
    }
    free(rows);
    if (st != VIBOPT_OK)
        vo_set_error(s->errmsg, st, "%s", msg);
    return st;
}

/* The first variant that failed (by its place in the study, whatever ran first), as the
 * study's status: the study ends as its worst variant, OK when none failed. */
static vibopt_status first_failure(vibopt_study *s)
{
    for (size_t i = 0; i < s->res.nvariants; i++) {
        const vibopt_study_variant *v = &s->res.variants[i];
        if (v->status != VIBOPT_OK && v->status != VIBOPT_EINFEASIBLE)
            return vo_set_error(s->errmsg, v->status, "variant %s failed: %s", v->name,
                                v->message);
    }
    return VIBOPT_OK;
}

vibopt_status vibopt_study_run(vibopt_study *s)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(s, VIBOPT_EARG);
    char err[VO_ERRMSG_MAX] = "";
    /* the study directory itself may not be a link (as the results directory) */
    vibopt_status st = vo_mkdirs(s->cfg.dir, err);
    if (st == VIBOPT_OK)
        st = vo_mkdir_plain(s->cfg.dir, err);
    if (st != VIBOPT_OK)
        return vo_set_error(s->errmsg, st, "%s", err);
    vo_clean_stale_temporaries(s->cfg.dir);
    st = run_variants(s);
    if (st == VIBOPT_OK && s->def->has_pareto)
        st = vo_study_pareto(s);
    s->res.interrupted = st == VIBOPT_EINTERRUPTED;
    if (st == VIBOPT_EINTERRUPTED)
        vo_set_error(s->errmsg, st, "interrupted: the finished variants are written in %s",
                     s->cfg.dir);
    vo_exec ex = {1, s->cfg.dist};
    vibopt_status wst = VIBOPT_OK;
    if (vo_exec_writer(&ex))   /* an MPI run: rank 0 writes the pages */
        wst = vo_study_write_pages(&s->res, s->p, s->cfg.dir, !s->cfg.no_plots, err);
    wst = vo_exec_agree(&ex, wst, err);
    if (wst != VIBOPT_OK && st == VIBOPT_OK)
        st = vo_set_error(s->errmsg, wst, "%s", err);
    if (st == VIBOPT_OK)
        st = first_failure(s);
    return st;
}
