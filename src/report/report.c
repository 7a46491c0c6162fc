/* report/report.c: vibopt_report_write: report.html + report.md with their plots, section order. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/optimize.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "solve/analysis_impl.h"
#include "report/report_impl.h"
#include "output/summary.h"
#include "vibopt/robust.h"
#include "core/blas.h"

/* Shock and harmonic responses of each design, for the tables and plots: the analysis has
 * computed them already; the plots re-run a shock (same design) for its time history. */
static void run_responses(vo_rep *r)
{
    for (size_t d = 0; d < r->ndesigns; d++) {
        const vibopt_problem *p = r->p[d];
        r->shock[d] = p->nshocks ? r->a[d]->shock : NULL;
        r->shock_ok[d] = r->shock[d] != NULL;
        for (size_t i = 0; r->shock_ok[d] && i < p->nshocks; i++)
            r->shock_ok[d] = vibopt_shock_get(r->shock[d], i)->valid;
        r->harm[d] = p->nharmonics ? r->a[d]->harm : NULL;
        r->harm_ok[d] = r->harm[d] != NULL;
        for (size_t i = 0; r->harm_ok[d] && i < p->nharmonics; i++)
            r->harm_ok[d] = vibopt_harmonic_get(r->harm[d], i)->valid;
    }
}

static void rep_init(vo_rep *r, const vibopt_run *run, const char *dir,
                     const vibopt_report_cfg *cfg, char *err)
{
    memset(r, 0, sizeof *r);
    r->run = run;
    r->cfg = cfg;
    r->opt = run->opt;
    r->dir = dir;
    r->err = err;
    r->plots = !(cfg && cfg->no_plots);
    if (run->initial) {
        r->ndesigns = 2;
        r->p[0] = run->problem;
        r->a[0] = run->initial;
        r->label[0] = "as given";
        r->p[1] = run->final_design;
        r->a[1] = run->final;
        r->label[1] = "optimised";
    } else {
        r->ndesigns = 1;
        r->p[0] = run->final_design ? run->final_design : run->problem;
        r->a[0] = run->final;
        r->label[0] = "design";
    }
    r->nbands = vo_bands(r->p[0], r->bands, VO_REP_MAXBANDS);
    if (r->nbands > VO_REP_MAXBANDS)
        r->nbands = VO_REP_MAXBANDS;
}

static void nav(const vo_rep *r, vo_doc *d)
{
    static const char *const ids[][2] = {
        {"problem", "Problem"}, {"design", "Design"}, {"modes", "Modes"},
        {"cos", "Centre of stiffness"}, {"static", "Static"}, {"shock", "Shock"},
        {"harmonic", "Harmonic"}, {"mounts", "Mounts"}, {"objective", "Objective"}, {"optimizer", "Optimiser"},
        {"layout", "Layout"}, {"reproducibility", "Reproducibility"}};
    fputs("<nav>", d->html);
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++)
        fprintf(d->html, "<a href=\"#%s\">%s</a>", ids[i][0], ids[i][1]);
    if (r->p[0]->nevents)
        fputs("<a href=\"#events\">Events</a>", d->html);
    if (r->run->robustness)
        fputs("<a href=\"#robustness\">Robustness</a>", d->html);
    if (r->run->sensitivity)
        fputs("<a href=\"#sensitivity\">Sensitivity</a>", d->html);
    if (r->run->doe)
        fputs("<a href=\"#doe\">DOE</a>", d->html);
    if (r->run->correlation)
        fputs("<a href=\"#correlation\">Correlation</a>", d->html);
    fputs("</nav>\n", d->html);
}

static void verdict(const vo_rep *r, vo_doc *d)
{
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    const vibopt_optimize_result *o = r->opt;
    const vibopt_robustness *rb = r->run->robustness;
    if (o && rb && rb->optimised) /* the nominal objective leads (contract, "Headlines") */
        vo_doc_para(d, "Optimised design of %s: %s; objective (nominal terms) %.4g -> %.4g, "
                    "robust objective (%s) %.4g -> %.4g after %zu evaluations (%s).", p->name,
                    r->run->feasible ? "feasible" : "INFEASIBLE",
                    vo_opt_nominal_objective(o, &o->initial), vo_opt_nominal_objective(o, &o->final),
                    rb->objective, o->initial.objective, o->final.objective, o->evaluations,
                    o->algorithm);
    else if (o)
        vo_doc_para(d, "Optimised design of %s: %s; objective %.4g -> %.4g after %zu "
                    "evaluations (%s).", p->name, r->run->feasible ? "feasible" : "INFEASIBLE",
                    o->initial.objective, o->final.objective, o->evaluations, o->algorithm);
    else
        vo_doc_para(d, "Analysis of %s as written (%zu bodies, %zu mounts).", p->name,
                    p->nbodies, p->nmounts);
    if (p->operating_point < p->nloads && !vo_problem_has_states(p))
        vo_doc_para(d, "Operating point: load case %s. Modes, centres of stiffness, TRA and "
                    "harmonics are linearised about its equilibrium (each mount axis at its "
                    "tangent rate); shocks start from that equilibrium and obey the "
                    "force-deflection curves, their travel measured on the total deflection.",
                    p->loads[p->operating_point].name);
    if (vo_problem_has_states(p)) {   /* each analysis' own (contract 11.1) */
        static const char *const h[] = {"Analysis", "Operating point", NULL};
        vo_doc_para(d, "Operating points of the analyses (top level: %s). At a load case the "
                    "modes, centres of stiffness, TRA and harmonics are linearised about its "
                    "equilibrium (each mount axis at its tangent rate), shocks start from "
                    "that equilibrium and obey the force-deflection curves, their travel "
                    "measured on the total deflection; none: the mounts as written, rates at "
                    "zero deflection.", vo_state_name(p, p->operating_point));
        vo_doc_table_head(d, h);
        vo_doc_cell(d, "modes, centres of stiffness, TRA");
        vo_doc_cell(d, "%s", vo_state_name(p, vo_state_of(p, &p->modes_op)));
        vo_doc_row(d);
        for (size_t i = 0; i < p->nshocks; i++) {
            vo_doc_cell(d, "shock %s", p->shocks[i].name);
            vo_doc_cell(d, "%s", vo_state_name(p, vo_state_of(p, &p->shocks[i].op)));
            vo_doc_row(d);
        }
        for (size_t i = 0; i < p->nharmonics; i++) {
            vo_doc_cell(d, "harmonic %s", p->harmonics[i].name);
            vo_doc_cell(d, "%s", vo_state_name(p, vo_state_of(p, &p->harmonics[i].op)));
            vo_doc_row(d);
        }
        vo_doc_table_end(d);
    }
}

static void reproducibility(vo_rep *r, vo_doc *d)
{
    const vibopt_report_cfg *c = r->cfg;
    const char *path = c && c->problem_path ? c->problem_path : r->run->problem->file;
    char hex[65] = "unavailable";
    if (!path || vo_sha256_file(path, hex) != 0)
        snprintf(hex, sizeof hex, "unavailable");
    vo_doc_heading(d, 1, "reproducibility", "Reproducibility");
    vo_doc_table(d);
    vo_doc_cell(d, "item");
    vo_doc_cell(d, "value");
    vo_doc_row(d);
    vo_doc_cell(d, "vibopt version");
    vo_doc_cell(d, "%s", vibopt_version());
    vo_doc_row(d);
    vo_doc_cell(d, "problem file");
    vo_doc_cell(d, "%s", path ? path : "");
    vo_doc_row(d);
    vo_doc_cell(d, "SHA-256");
    vo_doc_cell(d, "%s", hex);
    vo_doc_row(d);
    vo_doc_cell(d, "command line");
    vo_doc_cell(d, "%s", c && c->command_line ? c->command_line : "");
    vo_doc_row(d);
    vo_doc_table_end(d);
    vo_doc_para(d, "vibopt %s, problem sha256 %s, command: %s", vibopt_version(), hex,
                c && c->command_line ? c->command_line : "");
}

static void write_body(vo_rep *r, vo_doc *d)
{
    char title[256];
    snprintf(title, sizeof title, "vibopt report: %s", r->p[0]->name);
    vo_doc_begin(d, title);
    nav(r, d);
    verdict(r, d);
    vo_rep_summary(r, d);
    if (r->cfg && r->cfg->summary_only) { /* --summary-only: one page, no plots */
        reproducibility(r, d);
        vo_doc_end(d);
        return;
    }
    vo_rep_problem(r, d);
    vo_rep_design(r, d);
    vo_rep_modes(r, d);
    vo_rep_stiffness_centres(r, d);
    vo_rep_tra(r, d);
    vo_rep_static(r, d);
    vo_rep_shock(r, d);
    vo_rep_harmonic(r, d);
    vo_rep_events(r, d);
    vo_rep_mounts(r, d);
    vo_rep_orders(r, d);   /* only with an order sweep */
    vo_rep_objective(r, d);
    vo_rep_optimizer(r, d);
    vo_rep_robust(r, d);
    vo_rep_sensitivity(r, d);
    vo_rep_doe(r, d);
    vo_rep_correlation(r, d);
    vo_doc_heading(d, 1, "layout", "Layout: top and side views");
    vo_rep_plot(r, d, vo_plot_layout, 0, "plot-layout.svg",
                "Mount positions, COG and centre of stiffness seen from above and from the "
                "side, in the file's length unit.");
    reproducibility(r, d);
    vo_doc_end(d);
}

static vibopt_status write_files(vo_rep *r, char *err)
{
    vo_doc d;
    vo_doc_files f;
    vibopt_status st = vo_doc_open(&d, &f, r->dir, "report", err);
    if (st != VIBOPT_OK)
        return st;
    write_body(r, &d);
    return vo_doc_commit(&f, err);
}

vibopt_status vibopt_report_write(const vibopt_run *run, const char *dir,
                                  const vibopt_report_cfg *cfg)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    char err[VO_ERRMSG_MAX] = "";
    vo_rep *r = calloc(1, sizeof *r);
    vibopt_status st = r ? VIBOPT_OK : VIBOPT_ENOMEM;
    if (!r)
        snprintf(err, sizeof err, "out of memory");
    if (st == VIBOPT_OK && (!run || !run->problem || !run->final || !dir))
        st = vo_set_error(err, VIBOPT_EARG, "vibopt_report_write: run, problem, final and dir "
                          "needed");
    if (st == VIBOPT_OK)
        st = vo_mkdirs(dir, err);
    if (st == VIBOPT_OK) {
        rep_init(r, run, dir, cfg, err);
        run_responses(r);
        st = write_files(r, err);
        if (st == VIBOPT_OK)
            st = r->plot_status;
    }
    free(r);
    if (st != VIBOPT_OK && cfg && cfg->errbuf && cfg->errlen)
        snprintf(cfg->errbuf, cfg->errlen, "%s", err);
    return st;
}
