/* report/report_opt.c: report sections on objective terms, constraints and the optimiser. */
#include <math.h>
#include <string.h>
#include "vibopt/objective.h"
#include "vibopt/optimize.h"
#include "vibopt/robust.h"
#include "design/robust.h"
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

/* The terms and checks of one design, from the optimiser or a fresh evaluation. */
typedef struct stage {
    const double *terms;
    double objective;
    int feasible;
    size_t nchecks;
    const vibopt_check *checks;
} stage;

/* The quantity of a constraint's value: Hz for frequencies and band depths, the file's
 * length and angle units, percent for the fractions (decoupling, travel, shock). */
static vo_quantity cons_quantity(int cons)
{
    switch (cons) {
    case VIBOPT_CONS_FREQUENCY:
    case VIBOPT_CONS_BANDS: return VO_Q_NONE;
    case VIBOPT_CONS_STATIC_DEFLECTION: return VO_Q_LENGTH;
    case VIBOPT_CONS_TILT: return VO_Q_ANGLE;
    case VIBOPT_CONS_TRANSMITTED_FORCE: return VO_Q_FORCE;
    case VIBOPT_CONS_ISOLATION_DB: return VO_Q_NONE;   /* dB */
    default: return VO_Q_PERCENT;
    }
}

static void cons_value(vo_doc *d, const vibopt_problem *p, int cons, double si)
{
    vo_doc_cell(d, "%.4g", vo_show_value(p, cons_quantity(cons), si));
}

/* The terms, their weighted values and the objective; with robust (the robust objective's
 * name) the objective row is the nominal one (the weighted terms' sum) and the robust
 * objective follows by its name (contract part three, "Headlines"). */
static void terms_table(vo_doc *d, const int *enabled, const double *weights, const stage *s,
                        size_t ns, const char *const *labels, const char *robust)
{
    vo_doc_table(d);
    vo_doc_cell(d, "term");
    vo_doc_cell(d, "weight");
    for (size_t k = 0; k < ns; k++)
        vo_doc_cell(d, "%s", labels[k]);
    for (size_t k = 0; k < ns; k++)
        vo_doc_cell(d, "weighted, %s", labels[k]);
    vo_doc_row(d);
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        if (!enabled[t])
            continue;
        vo_doc_cell(d, "%s", vibopt_term_name(t));
        vo_doc_cell(d, "%.4g", weights[t]);
        for (size_t k = 0; k < ns; k++)
            vo_doc_cell(d, "%.4g", s[k].terms[t]);
        for (size_t k = 0; k < ns; k++)
            vo_doc_cell(d, "%.4g", weights[t] * s[k].terms[t]);
        vo_doc_row(d);
    }
    vo_doc_cell(d, robust ? "objective (nominal)" : "objective");
    vo_doc_cell(d, "-");
    for (size_t k = 0; k < ns; k++) {
        double f = 0;
        for (int t = 0; robust && t < VIBOPT_NTERMS; t++)
            f += enabled[t] ? weights[t] * s[k].terms[t] : 0;
        vo_doc_cell(d, "%.4g", robust ? f : s[k].objective);
    }
    for (size_t k = 0; k < ns; k++)
        vo_doc_cell(d, "-");
    vo_doc_row(d);
    if (robust) {
        vo_doc_cell(d, "robust objective (%s)", robust);
        vo_doc_cell(d, "-");
        for (size_t k = 0; k < ns; k++)
            vo_doc_cell(d, "%.4g", s[k].objective);
        for (size_t k = 0; k < ns; k++)
            vo_doc_cell(d, "-");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void checks_table(vo_doc *d, const vibopt_problem *p, const stage *s, size_t ns,
                         const char *const *labels)
{
    if (!s[0].nchecks) {
        vo_doc_para(d, "No constraints.");
        return;
    }
    vo_doc_table(d);
    vo_doc_cell(d, "constraint");
    vo_doc_cell(d, "of");
    vo_doc_cell(d, "bound");
    vo_doc_cell(d, "limit");
    vo_doc_cell(d, "unit");
    for (size_t k = 0; k < ns; k++) {
        vo_doc_cell(d, "%s", labels[k]);
        vo_doc_cell(d, "pass/fail");
    }
    vo_doc_row(d);
    for (size_t i = 0; i < s[0].nchecks; i++) {
        const vibopt_check *c = &s[0].checks[i];
        vo_quantity q = cons_quantity(c->cons);
        vo_doc_cell(d, "%s", c->name);
        vo_doc_cell(d, "%s", c->subject ? c->subject : "-");
        vo_doc_cell(d, "%s", c->bound);
        cons_value(d, p, c->cons, c->limit);
        vo_doc_cell(d, "%s", c->cons == VIBOPT_CONS_ISOLATION_DB ? "dB"
                             : q == VO_Q_NONE ? "Hz" : vo_show_unit(p, q));
        for (size_t k = 0; k < ns; k++) {
            const vibopt_check *ck = i < s[k].nchecks ? &s[k].checks[i] : c;
            cons_value(d, p, c->cons, ck->value);
            vo_doc_cell(d, "%s", ck->satisfied ? "pass" : "FAIL");
        }
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static stage from_opt(const vibopt_opt_stage *o)
{
    stage s = {o->terms, o->objective, o->feasible, o->nchecks, o->checks};
    return s;
}

/* Without an optimiser result: evaluate the design as written. */
static void evaluated(vo_rep *r, vo_doc *d)
{
    vibopt_objective *o = vibopt_objective_create(r->run->problem);
    if (o) /* a robust objective's sample: as many points as the Monte Carlo's */
        vibopt_objective_set_jobs(o, r->run->jobs);
    if (!o || vibopt_objective_run(o, NULL) != VIBOPT_OK) {
        vo_doc_para(d, "The objective could not be evaluated: %s",
                    o ? vibopt_objective_errmsg(o) : "out of memory");
        vibopt_objective_free(o);
        return;
    }
    const vibopt_objective_result *x = vibopt_objective_get(o);
    double w[VIBOPT_NTERMS];
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        w[t] = r->run->problem->design.terms[t].weight;
    stage s = {x->terms, x->objective, x->feasible, x->nchecks, x->checks};
    const char *lab[1] = {"as given"};
    vo_doc_heading(d, 2, "terms", "Objective terms");
    char form[48];
    vo_robust_form_text(&r->run->problem->robust, form, sizeof form);
    terms_table(d, x->enabled, w, &s, 1, lab, r->run->problem->robust.present ? form : NULL);
    vo_doc_heading(d, 2, "constraints", "Constraints");
    checks_table(d, r->run->problem, &s, 1, lab);
    vibopt_objective_free(o);
}

void vo_rep_objective(vo_rep *r, vo_doc *d)
{
    const vibopt_optimize_result *o = r->opt;
    vo_doc_heading(d, 1, "objective", "Objective terms and constraints");
    if (!r->run->problem->design.present) {
        vo_doc_para(d, "No design section: nothing to optimise.");
        return;
    }
    if (!o) {
        evaluated(r, d);
        return;
    }
    stage s[3] = {from_opt(&o->initial), from_opt(&o->final), from_opt(&o->continuous)};
    const char *lab[3] = {"as given", "optimised", "continuous optimum"};
    size_t ns = o->has_catalogue ? 3 : 2;
    vo_doc_heading(d, 2, "terms", "Objective terms");
    const vibopt_robustness *rb = r->run->robustness;
    terms_table(d, o->enabled, o->weights, s, ns, lab, rb && rb->optimised ? rb->objective : NULL);
    vo_doc_heading(d, 2, "constraints", "Constraints");
    checks_table(d, r->run->problem, s, ns, lab);
    if (rb && rb->optimised)
        vo_doc_para(d, "The constraint values are the robust ones (mean +/- %.3g sd over the "
                    "sample).", rb->z);
    vo_doc_para(d, "The optimised design is %s%s.", r->run->feasible ? "feasible" : "INFEASIBLE",
                !r->run->feasible && o->feasible ? ": a constraint's fresh-sample yield is short"
                                                 : "");
}

void vo_rep_optimizer(vo_rep *r, vo_doc *d)
{
    const vibopt_optimize_result *o = r->opt;
    vo_doc_heading(d, 1, "optimizer", "Optimiser");
    if (!o) {
        vo_doc_para(d, "Not optimised in this run.");
        return;
    }
    vo_doc_table(d);
    vo_doc_cell(d, "item");
    vo_doc_cell(d, "value");
    vo_doc_row(d);
#define ROW(k, ...) (vo_doc_cell(d, "%s", k), vo_doc_cell(d, __VA_ARGS__), vo_doc_row(d))
    ROW("algorithm", "%s (requested: %s)", o->algorithm, o->requested);
    ROW("starts", "%zu", o->starts);
    ROW("local runs", "%zu", o->runs);
    ROW("evaluations", "%zu", o->evaluations);
    ROW("seed", "%lu", o->seed);
    ROW("stop reason", "%s", o->stop_reason ? o->stop_reason : "-");
    ROW("interrupted", "%s", o->interrupted ? "yes (best design so far)" : "-");
    ROW("catalogue", "%s", o->has_catalogue ? "parts snapped, rest re-optimised" : "-");
    if (o->has_catalogue)
        ROW("part combinations (could not be evaluated)", "%zu (%zu)", o->catalogue_tried,
            o->catalogue_failed);
#undef ROW
    vo_doc_table_end(d);
    if (o->nhistory > 1)
        vo_rep_plot(r, d, vo_plot_convergence, 0, "plot-convergence.svg",
                    o->has_catalogue
                        ? "Best objective found against design evaluations (green: the "
                          "best feasible design so far; orange: the best before any design was "
                          "feasible); it never rises. The hollow square is the final "
                          "catalogue design: the continuous optimum's mounts snapped to "
                          "catalogue parts and the rest re-optimised, which may score above "
                          "the continuous best."
                        : "Best objective found against design evaluations (green: the best "
                          "feasible design so far; orange: the best before any design was "
                          "feasible); it never rises.");
}
