/* summary_opt.c: the optimiser's part of the console summary. */
#include <stdio.h>
#include "vibopt/summary.h"
#include "model/problem_impl.h"

#define DEG (180.0 / VO_PI)

/* Display factor and unit of a variable's parameter. */
static double var_scale(vo_param par, const char **unit)
{
    if (par <= VO_PARAM_POS_Z) {
        *unit = "mm";
        return 1e3;
    }
    if (par <= VO_PARAM_ORI_C) {
        *unit = "deg";
        return DEG;
    }
    if (par <= VO_PARAM_K_W) {
        *unit = "N/mm";
        return 1e-3;
    }
    *unit = "x";
    return 1;
}

static double check_scale(int cons, const char **unit)
{
    switch (cons) {
    case VIBOPT_CONS_FREQUENCY: *unit = "Hz"; return 1;
    case VIBOPT_CONS_STATIC_DEFLECTION: *unit = "mm"; return 1e3;
    case VIBOPT_CONS_TILT: *unit = "deg"; return DEG;
    default: *unit = "%"; return 100;
    }
}

static void summary_variables(FILE *out, const vibopt_problem *p, const vibopt_optimize_result *r)
{
    fprintf(out, "  variables:\n");
    for (size_t i = 0; i < r->nvars; i++) {
        const vibopt_opt_variable *v = &r->vars[i];
        const char *u;
        double s = var_scale(i < p->design.nvars ? p->design.vars[i].param : VO_PARAM_K_SCALE, &u);
        fprintf(out, "    %-20s %10.4g -> %-10.4g %-4s [%g, %g]", v->name, v->initial * s,
                v->final * s, u, v->min * s, v->max * s);
        if (r->has_catalogue)
            fprintf(out, "  (continuous %.4g)", v->continuous * s);
        fprintf(out, "%s%s\n", v->at_bound ? "  at bound" : "", v->fixed ? "  fixed" : "");
    }
}

static void summary_terms(FILE *out, const vibopt_optimize_result *r)
{
    fprintf(out, "  objective: %.6g -> %.6g\n", r->initial.objective, r->final.objective);
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        if (!r->enabled[t])
            continue;
        fprintf(out, "    %-20s weight %-6g %10.4g -> %.4g\n", vibopt_term_name(t), r->weights[t],
                r->initial.terms[t], r->final.terms[t]);
    }
}

static void summary_checks(FILE *out, const vibopt_optimize_result *r)
{
    if (r->final.nchecks)
        fprintf(out, "  constraints:\n");
    for (size_t k = 0; k < r->final.nchecks; k++) {
        const vibopt_check *a = &r->initial.checks[k], *b = &r->final.checks[k];
        const char *u;
        double s = check_scale(b->cons, &u);
        fprintf(out, "    %-17s %s %-4s %10.4g -> %-10.4g (limit %g) %s -> %s\n", b->name, b->bound,
                u, a->value * s, b->value * s, b->limit * s, a->satisfied ? "pass" : "FAIL",
                b->satisfied ? "pass" : "FAIL");
    }
}

void vibopt_optimize_summary(FILE *out, const vibopt_problem *p, const vibopt_optimize_result *r)
{
    fprintf(out, "optimisation: %s (requested %s), %zu starts + initial, %zu runs, %zu "
                 "evaluations, %.2f s; %s%s\n", r->algorithm, r->requested, r->starts, r->runs,
            r->evaluations, r->time_s, r->stop_reason ? r->stop_reason : "",
            r->interrupted ? " (interrupted: best design so far)" : "");
    summary_variables(out, p, r);
    summary_terms(out, r);
    summary_checks(out, r);
    const vibopt_tra *t = &r->final.tra;
    fprintf(out, "  torque roll axis [%.3f %.3f %.3f]; roll mode %zu (%.2f Hz) at %.2f deg "
                 "(initial %.2f deg)\n", t->direction[0], t->direction[1], t->direction[2],
            t->roll_mode + 1, t->roll_mode_frequency_hz, t->roll_mode_angle * DEG,
            r->initial.tra.roll_mode_angle * DEG);
    if (r->has_catalogue) {
        fprintf(out, "  catalogue (continuous optimum objective %.6g, %s):", r->continuous.objective,
                r->continuous.feasible ? "feasible" : "infeasible");
        for (size_t m = 0; m < r->nmounts && m < p->nmounts; m++)
            fprintf(out, " %s=%s", p->mounts[m].name, r->parts[m] ? r->parts[m] : "-");
        fputc('\n', out);
    }
    fprintf(out, "  result: %s\n", r->feasible ? "feasible" : "INFEASIBLE");
}
