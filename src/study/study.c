/* study/study.c: runs a trade study: each variant loaded, then optimised, analysed and reported
 * by the run pipeline (run.h). */
#include <stdlib.h>
#include <string.h>
#include "vibopt/run.h"
#include "core/fileio.h"
#include "core/sha256.h"
#include "study/study_impl.h"
#include "study/study_run_impl.h"

int vibopt_problem_has_study(const vibopt_problem *p)
{
    return p && p->study;
}

vibopt_study *vibopt_study_create(const vibopt_problem *p, const vibopt_study_cfg *cfg)
{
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
        s->res.variants[i].name = s->def->variants[i].name;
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

const vibopt_study_result *vibopt_study_get(const vibopt_study *s) { return &s->res; }
const char *vibopt_study_errmsg(const vibopt_study *s) { return s->errmsg; }

static void on_progress(void *user, size_t evals, double best)
{
    vibopt_study *s = user;
    s->prog.evaluations = evals;
    s->prog.best = best;
    vo_study_report(s);
    if (vo_study_stopped(s) && s->cur_run)
        vibopt_pipeline_request_stop(s->cur_run);
}

/* Optimise (when q has a design), analyse and write into vdir through the run pipeline, and
 * fill v's figures. */
static vibopt_status run_problem(vibopt_study *s, const vibopt_problem *q,
                                 vibopt_study_variant *v, const char *vdir, char *err)
{
    vibopt_pipeline_cfg pc = {0};
    pc.dir = vdir;
    pc.command_line = s->cfg.command_line;
    pc.problem_path = s->p->file;
    pc.no_plots = s->cfg.no_plots;
    pc.progress = on_progress;
    pc.progress_user = s;
    pc.progress_every = 100;
    v->optimised = vibopt_problem_has_design(q);
    vibopt_pipeline *h = vibopt_pipeline_create(q, &pc);
    if (!h)
        return vo_set_error(err, VIBOPT_ENOMEM, "out of memory");
    s->cur_run = h;
    vibopt_status st = vibopt_pipeline_run(h);
    s->cur_run = NULL;
    const vibopt_run *run = vibopt_pipeline_get(h);
    if (st == VIBOPT_EINFEASIBLE) /* a finished variant; its status says it */
        st = VIBOPT_OK;
    if (st != VIBOPT_OK)
        vo_set_error(err, st, "%s", vibopt_pipeline_errmsg(h));
    if (run) {
        vo_study_figures(v, run->final_design, run->final, run->opt);
        v->status = run->opt && !run->opt->feasible ? VIBOPT_EINFEASIBLE : VIBOPT_OK;
        if (st == VIBOPT_OK && vibopt_pipeline_interrupted(h))
            st = VIBOPT_EINTERRUPTED;
    }
    vibopt_pipeline_free(h);
    return st;
}

static vibopt_status run_variant(vibopt_study *s, size_t i)
{
    const vo_variant *var = &s->def->variants[i];
    vibopt_study_variant *v = &s->res.variants[i];
    char vdir[VO_PATH_MAX], hash[65], err[VO_ERRMSG_MAX] = "";
    snprintf(vdir, sizeof vdir, "%s/variants/%s", s->cfg.dir, var->name);
    snprintf(v->report, sizeof v->report, "variants/%s/report.html", var->name);
    vo_sha256_hex(var->text, var->len, hash);
    vo_study_begin_item(s, i, var->name);
    if (s->cfg.resume && vo_study_load_variant(vdir, v, hash)) {
        v->name = var->name;
        v->skipped = 1;
        s->prog.finished = s->prog.skipped = 1;
        vo_study_report(s);
        return VIBOPT_OK;
    }
    vibopt_problem *q = NULL;
    vibopt_status st = vo_mkdirs(vdir, err);
    if (st == VIBOPT_OK)
        st = vo_study_load(s, i, &q, err);
    if (st == VIBOPT_OK)
        st = run_problem(s, q, v, vdir, err);
    vibopt_problem_free(q);
    if (st == VIBOPT_EINTERRUPTED)
        return st;                 /* not finished: a resumed run does it again */
    if (st != VIBOPT_OK) {
        v->status = st;
        /* the variant keeps the message's head (err is longer than the field) */
        size_t len = strnlen(err, sizeof v->message - 1);
        memcpy(v->message, err, len);
        v->message[len] = '\0';
    }
    vibopt_status sv = vo_study_save_variant(vdir, v, hash, err);
    s->prog.finished = 1;
    vo_study_report(s);
    if (sv != VIBOPT_OK)
        return vo_set_error(s->errmsg, sv, "%s", err);
    return st == VIBOPT_EIO ? vo_set_error(s->errmsg, st, "%s", err) : VIBOPT_OK;
}

vibopt_status vibopt_study_run(vibopt_study *s)
{
    char err[VO_ERRMSG_MAX] = "";
    vibopt_status st = vo_mkdirs(s->cfg.dir, err);
    if (st != VIBOPT_OK)
        return vo_set_error(s->errmsg, st, "%s", err);
    for (size_t i = 0; st == VIBOPT_OK && i < s->def->nvariants; i++) {
        if (vo_study_stopped(s))
            st = VIBOPT_EINTERRUPTED;
        else
            st = run_variant(s, i);
    }
    if (st == VIBOPT_OK && s->def->has_pareto)
        st = vo_study_pareto(s);
    s->res.interrupted = st == VIBOPT_EINTERRUPTED;
    if (st == VIBOPT_EINTERRUPTED)
        vo_set_error(s->errmsg, st, "interrupted: the finished variants are written in %s",
                     s->cfg.dir);
    vibopt_status wst = vo_study_write_pages(&s->res, s->p, s->cfg.dir, !s->cfg.no_plots, err);
    if (wst != VIBOPT_OK && st == VIBOPT_OK)
        st = vo_set_error(s->errmsg, wst, "%s", err);
    return st;
}
