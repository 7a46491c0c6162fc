/* study/print.c: a study's variant table and Pareto status as text, for the caller's console
 * (the library itself never prints; the CLI calls this after a study). */
#include <math.h>
#include <stdio.h>
#include "vibopt/study.h"
#include "vibopt/terms.h"
#include "model/problem_impl.h"

/* "0.876 mm" or "-" into buf. */
static const char *shown(char *buf, size_t len, const vibopt_problem *p, vo_quantity q,
                         double si)
{
    if (!isfinite(si))
        snprintf(buf, len, "-");
    else
        vo_show(buf, len, p, q, si, 3);
    return buf;
}

/* A variant that ran and failed: no figures (its reason follows the table). */
static int failed(const vibopt_study_variant *v)
{
    return v->status != VIBOPT_OK && v->status != VIBOPT_EINFEASIBLE;
}

static void variant_row(const vibopt_study_variant *v, const vibopt_problem *p, FILE *out)
{
    char obj[48], defl[112], tilt[48], shock[32], iso[48], pf[112];
    if (failed(v)) {
        fprintf(out, "  %-14.14s %-8s (no figures: the reason is below the table)\n", v->name,
                "failed");
        return;
    }
    if (isfinite(v->objective_initial) && isfinite(v->objective_final) && v->optimised)
        snprintf(obj, sizeof obj, "%.4g -> %.4g", v->objective_initial, v->objective_final);
    else if (isfinite(v->objective_final))
        snprintf(obj, sizeof obj, "%.4g", v->objective_final);
    else
        snprintf(obj, sizeof obj, "-");
    char d[32];
    snprintf(defl, sizeof defl, "%s%s%s%s", shown(d, sizeof d, p, VO_Q_LENGTH, v->max_deflection),
             v->deflection_load[0] ? " (" : "", v->deflection_load,
             v->deflection_load[0] ? ")" : "");
    if (isfinite(v->max_tilt)) /* tilts are tiny or a fraction of a degree: fixed decimals */
        snprintf(tilt, sizeof tilt, "%.3f %s", vo_show_value(p, VO_Q_ANGLE, v->max_tilt),
                 vo_show_unit(p, VO_Q_ANGLE));
    else
        snprintf(tilt, sizeof tilt, "-");
    if (isfinite(v->shock_utilisation))
        snprintf(shock, sizeof shock, "%.1f%%", 100 * v->shock_utilisation);
    else
        snprintf(shock, sizeof shock, "-");
    shown(iso, sizeof iso, p, VO_Q_FORCE, v->isolation_rms_force);
    snprintf(pf, sizeof pf, "%s%s%s%s", shown(d, sizeof d, p, VO_Q_FORCE, v->peak_mount_force),
             v->peak_force_mount[0] ? " (" : "", v->peak_force_mount,
             v->peak_force_mount[0] ? ")" : "");
    const char *feas = v->status == VIBOPT_OK || v->status == VIBOPT_EINFEASIBLE
                           ? (v->feasible ? "yes" : "no") : "failed";
    fprintf(out, "  %-14.14s %-8s %-19s %-30.30s %6.2f-%-6.2f %-20s %-10s %-12s %-12s %s\n",
            v->name, feas, obj, v->binding[0] ? v->binding : "-", v->f_min_hz, v->f_max_hz, defl, tilt, shock, iso, pf);
}

static void pareto_lines(const vibopt_study_result *r, FILE *out)
{
    const vibopt_pareto_counts *c = &r->pareto_counts;
    fprintf(out, "Pareto sweep on %s, %s against %s: %s.\n", r->pareto_variant,
            vibopt_term_name(r->pareto_x), vibopt_term_name(r->pareto_y),
            vibopt_pareto_status_text(r->pareto_status));
    fprintf(out, "  %zu of %zu swept points kept; dropped %zu infeasible, %zu duplicate, "
            "%zu dominated\n", c->kept, c->swept, c->infeasible, c->duplicates, c->dominated);
    for (size_t i = 0; i < r->npoints; i++)
        fprintf(out, "  point %zu: %s %.4g, %s %.4g\n", r->points[i].index,
                vibopt_term_name(r->pareto_x), r->points[i].x, vibopt_term_name(r->pareto_y),
                r->points[i].y);
}

void vibopt_study_fprint(const vibopt_study_result *r, const vibopt_problem *p, FILE *out)
{
    if (!r || !p || !out)
        return;
    fprintf(out, "Study: %zu variant%s%s\n", r->nvariants, r->nvariants == 1 ? "" : "s",
            r->interrupted ? " (interrupted: the unfinished ones are not listed)" : "");
    fprintf(out, "  %-14s %-8s %-19s %-30s %-13s %-20s %-10s %-12s %-12s %s\n", "variant",
            "feasible", "objective", "binds", "f (Hz)", "static |d| (load)", "tilt",
            "shock/travel", "isolation", "peak force (mount)");
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        if (r->interrupted && !v->report[0] && !failed(v))
            continue; /* not finished */
        variant_row(v, p, out);
    }
    fprintf(out, "  (static |d| and tilt: the worst mount and load case; shock: peak / travel of the "
            "worst mount, axis and shock; isolation: rms ground-mount force over the worst "
            "harmonic's grid; peak force: the largest mount axis force over the load cases and "
            "shocks)\n");
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        if (v->worse[0])
            fprintf(out, "  %s: optimised objective above the one as given: %s\n", v->name,
                    v->worse);
        if (v->message[0])
            fprintf(out, "  %s: %s\n", v->name, v->message);
    }
    if (r->has_pareto)
        pareto_lines(r, out);
}
