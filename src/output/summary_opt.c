/* output/summary_opt.c: the optimiser's part of the console summary. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "vibopt/summary.h"
#include "output/summary.h"
#include "model/problem_impl.h"
#include "design/check_text.h"

#define DEG (180.0 / VO_PI)

/* A direction component to 3 decimals, 0 rather than "-0.000". */
static double z3(double v) { return fabs(v) < 5e-4 ? 0.0 : v; }

/* The file's quantity of a variable's parameter (VO_Q_NONE: a factor). */
static vo_quantity var_quantity(vo_param par)
{
    if (par <= VO_PARAM_POS_Z)
        return VO_Q_LENGTH;
    if (par <= VO_PARAM_ORI_C)
        return VO_Q_ANGLE;
    if (par <= VO_PARAM_K_W)
        return VO_Q_STIFFNESS;
    return VO_Q_NONE;
}

static void summary_variables(FILE *out, const vibopt_problem *p, const vibopt_optimize_result *r)
{
    fprintf(out, "  variables:\n");
    for (size_t i = 0; i < r->nvars; i++) {
        const vibopt_opt_variable *v = &r->vars[i];
        vo_quantity q =
            var_quantity(i < p->design.nvars ? p->design.vars[i].param : VO_PARAM_K_SCALE);
        const char *u = q == VO_Q_NONE ? "x" : vo_show_unit(p, q);
        fprintf(out, "    %-20s %10.4g -> %-10.4g %-4s [%g, %g]", v->name,
                vo_show_value(p, q, v->initial), vo_show_value(p, q, v->final), u,
                vo_show_value(p, q, v->min), vo_show_value(p, q, v->max));
        if (r->has_catalogue)
            fprintf(out, "  (continuous %.4g)", vo_show_value(p, q, v->continuous));
        fprintf(out, "%s%s\n", v->at_bound ? "  at bound" : "", v->fixed ? "  fixed" : "");
    }
}

double vo_opt_nominal_objective(const vibopt_optimize_result *r, const vibopt_opt_stage *s)
{
    double f = 0;
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        if (r->enabled[t])
            f += r->weights[t] * s->terms[t];
    return f;
}

/* The objective line: with robust: the nominal objective (the weighted nominal terms below
 * it) leads, the robust one follows by its name (contract part three, "Headlines"). */
static void summary_terms(FILE *out, const vibopt_optimize_result *r, const char *robust)
{
    if (robust)
        fprintf(out, "  objective (nominal terms): %.6g -> %.6g; robust objective (%s): %.6g -> "
                     "%.6g\n", vo_opt_nominal_objective(r, &r->initial),
                vo_opt_nominal_objective(r, &r->final), robust, r->initial.objective,
                r->final.objective);
    else
        fprintf(out, "  objective: %.6g -> %.6g\n", r->initial.objective, r->final.objective);
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        if (!r->enabled[t])
            continue;
        fprintf(out, "    %-20s weight %-6g %10.4g -> %.4g\n", vibopt_term_name(t), r->weights[t],
                r->initial.terms[t], r->final.terms[t]);
    }
}

static void summary_checks(FILE *out, const vibopt_problem *p, const vibopt_optimize_result *r)
{
    if (r->final.nchecks)
        fprintf(out, "  constraints:\n");
    int width = 17;
    for (size_t k = 0; k < r->final.nchecks; k++) {
        char lab[160];
        vo_check_label(&r->final.checks[k], lab, sizeof lab);
        if ((int)strlen(lab) > width)
            width = (int)strlen(lab);
    }
    for (size_t k = 0; k < r->final.nchecks; k++) {
        const vibopt_check *a = &r->initial.checks[k], *b = &r->final.checks[k];
        char lab[160];
        vo_check_label(b, lab, sizeof lab);
        fprintf(out, "    %-*s %s %-4s %10.4g -> %-10.4g (limit %g) %s -> %s\n", width, lab, b->bound,
                vo_check_unit(p, b->cons), vo_check_show(p, a->cons, a->value),
                vo_check_show(p, b->cons, b->value), vo_check_show(p, b->cons, b->limit),
                a->satisfied ? "pass" : "FAIL", b->satisfied ? "pass" : "FAIL");
    }
}

void vo_optimize_summary(FILE *out, const vibopt_problem *p, const vibopt_optimize_result *r,
                         int feasible, const char *robust, const char *yield_short)
{
    VO_ARG_VOID(out && p && r);
    fprintf(out, "optimisation: %s (requested %s), %zu starts + initial, %zu runs, %zu "
                 "evaluations, %.2f s; %s%s\n", r->algorithm, r->requested, r->starts, r->runs,
            r->evaluations, r->time_s, r->stop_reason ? r->stop_reason : "",
            r->interrupted ? " (interrupted: best design so far)" : "");
    summary_variables(out, p, r);
    summary_terms(out, r, robust);
    summary_checks(out, p, r);
    const vibopt_tra *t = &r->final.tra;
    fprintf(out, "  torque roll axis [%.3f %.3f %.3f]; roll mode %zu (%.2f Hz) at %.2f deg "
                 "(initial %.2f deg)\n", z3(t->direction[0]), z3(t->direction[1]),
            z3(t->direction[2]), t->roll_mode, t->roll_mode_frequency_hz,
            t->roll_mode_angle * DEG, r->initial.tra.roll_mode_angle * DEG);
    if (r->has_catalogue) {
        fprintf(out, "  catalogue (continuous optimum objective %.6g, %s):", r->continuous.objective,
                r->continuous.feasible ? "feasible" : "infeasible");
        for (size_t m = 0; m < r->nmounts && m < p->nmounts; m++)
            fprintf(out, " %s=%s", p->mounts[m].name, r->parts[m] ? r->parts[m] : "-");
        fputc('\n', out);
    }
    fprintf(out, "  result: %s%s%s\n", feasible ? "feasible" : "INFEASIBLE",
            yield_short && yield_short[0] ? ": " : "", yield_short ? yield_short : "");
}

void vibopt_optimize_summary(FILE *out, const vibopt_problem *p, const vibopt_optimize_result *r)
{
    VO_ARG_VOID(out && p && r);
    vo_optimize_summary(out, p, r, r->feasible, NULL, NULL);
}
