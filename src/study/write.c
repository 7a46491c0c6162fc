/* study/write.c: study.csv (SI) and study.html / study.md comparing the variants. */
#include <math.h>
#include <string.h>
#include "vibopt/objective.h"
#include "report/report_impl.h"
#include "study/study_impl.h"

/* A variant that ran and failed: no figures, no report. */
static int failed(const vibopt_study_variant *v)
{
    return v->status != VIBOPT_OK && v->status != VIBOPT_EINFEASIBLE;
}

static const char *status_text(const vibopt_study_variant *v)
{
    if (v->status == VIBOPT_OK)
        return v->feasible ? "feasible" : "infeasible";
    if (v->status == VIBOPT_EINFEASIBLE)
        return "infeasible";
    return "failed";
}

/* A CSV text field, quoted when it holds a comma or a quote. */
static void csv_text(FILE *f, const char *t)
{
    if (!strpbrk(t, ",\"\n")) {
        fputs(t, f);
        return;
    }
    fputc('"', f);
    for (; *t; t++) {
        if (*t == '"')
            fputc('"', f);
        fputc(*t, f);
    }
    fputc('"', f);
}

/* A CSV number field with prec significant digits, empty when the figure does not apply
 * (no shock, no harmonic, no binding constraint, a variant that failed). */
static void csv_numf(FILE *f, const char *sep, double v, int prec)
{
    if (isfinite(v))
        fprintf(f, "%s%.*g", sep, prec, v);
    else
        fputs(sep, f);
}

static void csv_num(FILE *f, const char *sep, double v) { csv_numf(f, sep, v, 6); }

static vibopt_status write_csv(const vibopt_study_result *r, const char *dir, char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, "study.csv", err);
    if (st != VIBOPT_OK)
        return st;
    fprintf(o.f, "variant,status,optimised,feasible,objective_initial,objective_final,"
            "evaluations,binding,binding_margin,f_min_hz,f_max_hz,min_decoupling,"
            "max_static_deflection_m,static_deflection_load,max_tilt_rad,tilt_load,"
            "shock_utilisation,shock,transmissibility,isolation_rms_force_n,isolation_harmonic,"
            "peak_mount_force_n,peak_force_mount,worse_because,resumed,report,failure\n");
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        fprintf(o.f, "%s,%s,%d,%d", v->name, status_text(v), v->optimised, v->feasible);
        csv_numf(o.f, ",", v->objective_initial, 10);
        csv_numf(o.f, ",", v->objective_final, 10);
        if (failed(v)) /* no figures: empty cells */
            fprintf(o.f, ",,%s", v->binding);
        else
            fprintf(o.f, ",%zu,%s", v->evaluations, v->binding[0] ? v->binding : "-");
        csv_num(o.f, ",", v->binding_margin);
        csv_numf(o.f, ",", v->f_min_hz, 10);
        csv_numf(o.f, ",", v->f_max_hz, 10);
        csv_num(o.f, ",", v->min_decoupling);
        csv_num(o.f, ",", v->max_deflection);
        fprintf(o.f, ",%s", v->deflection_load);
        csv_num(o.f, ",", v->max_tilt);
        fprintf(o.f, ",%s", v->tilt_load);
        csv_num(o.f, ",", v->shock_utilisation);
        fprintf(o.f, ",%s", v->shock_name);
        csv_num(o.f, ",", v->transmissibility);
        csv_num(o.f, ",", v->isolation_rms_force);
        fprintf(o.f, ",%s", v->isolation_harmonic);
        csv_num(o.f, ",", v->peak_mount_force);
        fprintf(o.f, ",%s", v->peak_force_mount);
        fputc(',', o.f);
        csv_text(o.f, v->worse);
        fprintf(o.f, ",%d,%s,", v->skipped, v->report);
        csv_text(o.f, v->message);
        fputc('\n', o.f);
    }
    return vo_outfile_commit(&o, err);
}

/* A number cell, "-" when not applicable. */
static void num(vo_doc *d, const char *fmt, double v)
{
    if (isfinite(v))
        vo_doc_cell(d, fmt, v);
    else
        vo_doc_cell(d, "-");
}

/* A number with the case it comes from: "0.876 (weight)". */
static void num_of(vo_doc *d, int decimals, double v, const char *what)
{
    if (isfinite(v) && what[0])
        vo_doc_cell(d, "%.*f (%s)", decimals, v, what);
    else if (isfinite(v))
        vo_doc_cell(d, "%.*f", decimals, v);
    else
        vo_doc_cell(d, "-");
}

static void variants_table(vo_doc *d, const vibopt_study_result *r, const vibopt_problem *p)
{
    char hd[64], hi[80], hf[64];
    snprintf(hd, sizeof hd, "static deflection |d|, worst load (%s)",
             vo_show_unit(p, VO_Q_LENGTH));
    snprintf(hi, sizeof hi, "isolation: rms ground force, worst harmonic (%s)",
             vo_show_unit(p, VO_Q_FORCE));
    snprintf(hf, sizeof hf, "peak mount force (%s)", vo_show_unit(p, VO_Q_FORCE));
    const char *const h[] = {"variant", "feasible", "objective as given",
                             "objective optimised", "why worse", "evaluations", "binds",
                             "margin (%)", "f min (Hz)", "f max (Hz)",
                             "min decoupling (%)", hd, "tilt, worst load (deg)",
                             "shock peak / travel, worst shock (%)", "transmissibility",
                             hi, hf, "report", NULL};
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        vo_doc_cell(d, "%s", v->name);
        vo_doc_cell(d, "%s", v->status == VIBOPT_OK || v->status == VIBOPT_EINFEASIBLE
                                 ? (v->feasible ? "yes" : "no") : "failed");
        num(d, "%.4g", v->objective_initial);
        num(d, "%.4g", v->objective_final);
        vo_doc_cell(d, "%s", v->worse[0] ? v->worse : "-");
        if (failed(v))
            vo_doc_cell(d, "-");
        else
            vo_doc_cell(d, "%zu", v->evaluations);
        vo_doc_cell(d, "%s", v->binding[0] || failed(v) ? v->binding : "-");
        num(d, "%.1f", 100 * v->binding_margin);
        num(d, "%.2f", v->f_min_hz);
        num(d, "%.2f", v->f_max_hz);
        num(d, "%.1f", 100 * v->min_decoupling);
        num_of(d, 3, vo_show_value(p, VO_Q_LENGTH, v->max_deflection), v->deflection_load);
        num_of(d, 3, vo_show_value(p, VO_Q_ANGLE, v->max_tilt), v->tilt_load);
        num_of(d, 1, 100 * v->shock_utilisation, v->shock_name);
        num(d, "%.3f", v->transmissibility);
        num_of(d, 1, vo_show_value(p, VO_Q_FORCE, v->isolation_rms_force), v->isolation_harmonic);
        num_of(d, 0, vo_show_value(p, VO_Q_FORCE, v->peak_mount_force), v->peak_force_mount);
        vo_doc_cell(d, "%s", v->report[0] ? v->report : "-"); /* a failed one has none */
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        char text[160];
        snprintf(text, sizeof text, "Report of variant %s%s", v->name,
                 v->skipped ? " (from an earlier run)" : "");
        if (v->message[0])
            vo_doc_para(d, "%s: %s", v->name, v->message);
        else if (v->report[0]) /* never a link to a report that was not written */
            vo_doc_link(d, v->report, text);
    }
}

/* The quantity of design variable j of p (a factor has none). */
static vo_quantity var_quantity(const vibopt_problem *p, size_t j)
{
    switch (p->design.vars[j].param) {
    case VO_PARAM_POS_X: case VO_PARAM_POS_Y: case VO_PARAM_POS_Z: return VO_Q_LENGTH;
    case VO_PARAM_ORI_A: case VO_PARAM_ORI_B: case VO_PARAM_ORI_C: return VO_Q_ANGLE;
    case VO_PARAM_K_U: case VO_PARAM_K_V: case VO_PARAM_K_W: return VO_Q_STIFFNESS;
    default: return VO_Q_NONE;
    }
}

static void pareto_table(vo_doc *d, const vibopt_study_result *r, const vibopt_problem *p)
{
    int shown = p->design.nvars == r->nvars; /* the sweep's variant has p's variables */
    vo_doc_table(d);
    vo_doc_cell(d, "sweep point");
    vo_doc_cell(d, "epsilon");
    vo_doc_cell(d, "%s", vo_pareto_axis_label(r->pareto_x));
    vo_doc_cell(d, "%s", vo_pareto_axis_label(r->pareto_y));
    for (size_t j = 0; j < r->nvars; j++) {
        const char *u = shown ? vo_show_unit(p, var_quantity(p, j)) : "SI";
        if (u[0])
            vo_doc_cell(d, "%s (%s)", r->var_names[j], u);
        else
            vo_doc_cell(d, "%s", r->var_names[j]);
    }
    vo_doc_row(d);
    for (size_t i = 0; i < r->npoints; i++) {
        const vibopt_study_point *pt = &r->points[i];
        vo_doc_cell(d, "%zu", pt->index);
        vo_doc_cell(d, "%.4g", pt->epsilon);
        vo_doc_cell(d, "%.4g", pt->x);
        vo_doc_cell(d, "%.4g", pt->y);
        for (size_t j = 0; j < r->nvars; j++) {
            double v = shown ? vo_show_value(p, var_quantity(p, j), pt->vars[j]) : pt->vars[j];
            vo_doc_cell(d, "%.5g", v == 0 ? 0.0 : v);   /* never -0 */
        }
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void plot(vo_doc *d, vibopt_status st, const char *file, const char *caption,
                 const char *err, vibopt_status *first)
{
    if (st == VIBOPT_OK) {
        vo_doc_plot(d, file, caption);
        return;
    }
    vo_doc_para(d, "(plot %s could not be drawn: %s)", file, err);
    if (*first == VIBOPT_OK)
        *first = st;
}

static void pareto_section(vo_doc *d, const vibopt_study_result *r, const vibopt_problem *p,
                           const char *dir, int plots, vibopt_status *pst, char *err)
{
    const vibopt_pareto_counts *c = &r->pareto_counts;
    vo_doc_heading(d, 1, "pareto", "Pareto sweep");
    vo_doc_para(d, "Epsilon-constraint method on variant %s: minimise %s subject to every "
                "constraint of the file and %s <= epsilon. Only feasible, distinct and "
                "non-dominated points are kept; pareto.csv lists every swept point with the "
                "reason it was kept or dropped, in SI.", r->pareto_variant, vibopt_term_name(r->pareto_x),
                vibopt_term_name(r->pareto_y));
    vo_doc_para(d, "Result: %s. Of %zu swept points %zu %s kept; dropped: %zu infeasible, "
                "%zu the same design as another, %zu dominated.",
                vibopt_pareto_status_text(r->pareto_status), c->swept, c->kept,
                c->kept == 1 ? "is" : "are", c->infeasible, c->duplicates, c->dominated);
    if (r->npoints)
        pareto_table(d, r, p);
    if (plots && r->npoints)
        plot(d, vo_plot_pareto(r, dir, "plot-pareto.svg", err), "plot-pareto.svg",
             r->npoints > 1 ? "The Pareto front: the kept points, by increasing minimised term."
                            : "The one kept design (no front to draw).", err, pst);
}

static void body(vo_doc *d, const vibopt_study_result *r, const vibopt_problem *p,
                 const char *dir, int plots, vibopt_status *pst, char *err)
{
    vo_doc_begin(d, "vibopt trade study");
    if (r->interrupted)
        vo_doc_para(d, "Interrupted: only the variants listed as finished ran; rerun with "
                    "--resume to complete the study.");
    vo_doc_heading(d, 1, "variants", "Variants");
    vo_doc_para(d, "Each variant is the problem file with its overrides, optimised when it "
                "has a design section. 'binds' is the constraint with the least margin; 'why "
                "worse' says why an optimised objective is above the one as given. The static "
                "deflection is the largest |d| of a mount and the tilt the largest of a body "
                "over every load case (the case in brackets), as the static_deflection and tilt "
                "constraints measure them; the shock figure is the largest peak deflection over "
                "the travel (10 mm where a mount has none) over every shock, as the "
                "shock_deflection constraint measures it.");
    variants_table(d, r, p);
    if (plots && r->nvariants)
        plot(d, vo_plot_study_variants(r, dir, "plot-study-variants.svg", err),
             "plot-study-variants.svg", "Objective and natural-frequency span per variant.",
             err, pst);
    if (r->has_pareto)
        pareto_section(d, r, p, dir, plots, pst, err);
}

vibopt_status vo_study_write_pages(const vibopt_study_result *r, const vibopt_problem *p,
                                   const char *dir, int plots, char *err)
{
    vibopt_status st = write_csv(r, dir, err), pst = VIBOPT_OK;
    vo_doc d;
    vo_doc_files f;
    if (st != VIBOPT_OK || (st = vo_doc_open(&d, &f, dir, "study", err)) != VIBOPT_OK)
        return st;
    char perr[VO_ERRMSG_MAX] = "";
    body(&d, r, p, dir, plots, &pst, perr);
    vo_doc_end(&d);
    if ((st = vo_doc_commit(&f, err)) != VIBOPT_OK)
        return st;
    if (pst != VIBOPT_OK)
        snprintf(err, VO_ERRMSG_MAX, "%s", perr);
    return pst;
}
