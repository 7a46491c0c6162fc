/* report/report_sections.c: the report's input sections: the problem as read (bodies, mounts,
 * loads, shocks, harmonics, forbidden bands) and the design variables. */
#include <math.h>
#include <string.h>
#include "vibopt/optimize.h"
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

#define MM 1e3
#define DEG (180.0 / VO_PI)

static const char *const pulse_names[] = {"half-sine", "rectangular", "triangular", "sawtooth",
                                          "table"};
static const char *const param_names[VO_NPARAMS] = {
    "position.x", "position.y", "position.z", "orientation.a", "orientation.b",
    "orientation.c", "stiffness.u", "stiffness.v", "stiffness.w", "stiffness.scale"};

static void cells3(vo_doc *d, const double *v, double scale, const char *fmt)
{
    for (int i = 0; i < 3; i++)
        vo_doc_cell(d, fmt, scale * v[i]);
}

/* ---- problem ---- */

static void bodies_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"body", "mass (kg)", "COG x (mm)", "y", "z",
                                    "Ixx (kg m^2)", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", NULL};
    vo_doc_table_head(d, h);
    for (size_t b = 0; b < p->nbodies; b++) {
        const vo_body *y = &p->bodies[b];
        vo_doc_cell(d, "%s", y->name);
        vo_doc_cell(d, "%.3f", y->mass);
        cells3(d, y->cog, MM, "%.1f");
        vo_doc_cell(d, "%.4g", y->J[0]);
        vo_doc_cell(d, "%.4g", y->J[4]);
        vo_doc_cell(d, "%.4g", y->J[8]);
        /* the tensor holds -Ixy etc. (CAD products of inertia) */
        vo_doc_cell(d, "%.4g", -y->J[1]);
        vo_doc_cell(d, "%.4g", -y->J[2]);
        vo_doc_cell(d, "%.4g", -y->J[5]);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void mounts_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"mount", "body", "to", "ku (N/mm)", "kv", "kw",
                                    "cu (N s/mm)", "cv", "cw", "loss factor", "travel u (mm)",
                                    "v", "w", NULL};
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        vo_doc_cell(d, "%s", m->name);
        vo_doc_cell(d, "%s", p->bodies[m->body].name);
        vo_doc_cell(d, "%s", m->to == VO_GROUND ? "ground" : p->bodies[m->to].name);
        cells3(d, m->k, 1e-3, "%.1f");
        cells3(d, m->c, 1e-3, "%.3f");
        vo_doc_cell(d, "%.3g", m->eta);
        if (m->has_travel)
            cells3(d, m->travel, MM, "%.1f");
        else
            for (int k = 0; k < 3; k++)
                vo_doc_cell(d, "-");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void loads_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"load case", "gravity", "body", "Fx (N)", "Fy", "Fz",
                                    "Mx (N m)", "My", "Mz", NULL};
    if (!p->nloads)
        return;
    vo_doc_heading(d, 2, "loads", "Static load cases");
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < p->nloads; i++) {
        const vo_load *l = &p->loads[i];
        vo_doc_cell(d, "%s", l->name);
        vo_doc_cell(d, "%s", l->gravity ? "m g" : "-");
        vo_doc_cell(d, "%s", l->body == VO_NONE ? "-" : p->bodies[l->body].name);
        cells3(d, l->force, 1, "%.1f");
        cells3(d, l->moment, 1, "%.1f");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void shocks_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"shock", "pulse", "peak (g)", "duration (ms)",
                                    "direction", "input", NULL};
    if (!p->nshocks)
        return;
    vo_doc_heading(d, 2, "shocks", "Shock pulses");
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < p->nshocks; i++) {
        const vo_shock *s = &p->shocks[i];
        vo_doc_cell(d, "%s", s->name);
        vo_doc_cell(d, "%s", pulse_names[s->pulse]);
        vo_doc_cell(d, "%.2f", s->peak / 9.80665);
        vo_doc_cell(d, "%.2f", 1e3 * s->duration);
        vo_doc_cell(d, "[%.3g, %.3g, %.3g]", s->dir[0], s->dir[1], s->dir[2]);
        vo_doc_cell(d, "%s", s->input_force ? "force" : "base");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void harmonics_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"excitation", "body", "kind", "amplitude", "from (Hz)",
                                    "to (Hz)", "points", NULL};
    if (!p->nharmonics)
        return;
    vo_doc_heading(d, 2, "excitations", "Harmonic excitations");
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < p->nharmonics; i++) {
        const vo_harmonic *x = &p->harmonics[i];
        vo_doc_cell(d, "%s", x->name);
        vo_doc_cell(d, "%s", p->bodies[x->body].name);
        vo_doc_cell(d, "%s", x->kind == VO_HARM_UNBALANCE ? "unbalance" : "force/moment");
        if (x->kind == VO_HARM_UNBALANCE)
            vo_doc_cell(d, "%.4g..%.4g kg m", x->unbalance[0], x->unbalance[1]);
        else
            vo_doc_cell(d, "F [%.3g %.3g %.3g] N, M [%.3g %.3g %.3g] N m", x->force[0],
                        x->force[1], x->force[2], x->moment[0], x->moment[1], x->moment[2]);
        vo_doc_cell(d, "%.2f", x->range[0]);
        vo_doc_cell(d, "%.2f", x->range[1]);
        vo_doc_cell(d, "%zu", x->points);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void bands_table(const vo_rep *r, vo_doc *d)
{
    static const char *const names[3] = {"idle", "cruise", "avoid"};
    static const char *const h[] = {"band", "order", "excitation (Hz)", "forbidden (Hz)", NULL};
    const vo_engine *e = &r->p[0]->engine;
    const vo_constraint *c = vo_design_constraint(&r->p[0]->design, VIBOPT_CONS_FREQUENCY);
    if (!r->nbands && !c)
        return;
    vo_doc_heading(d, 2, "bands", "Excitation bands and frequency window");
    if (e->present)
        vo_doc_para(d, "Engine: %d cylinders, %d strokes, margin %.0f%%.", e->cylinders,
                    e->strokes, 100 * e->margin);
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < r->nbands; i++) {
        const vo_band *b = &r->bands[i];
        vo_doc_cell(d, "%s", names[b->kind]);
        if (b->kind == 2)
            vo_doc_cell(d, "-");
        else
            vo_doc_cell(d, "%g", b->order);
        vo_doc_cell(d, "%.2f - %.2f", b->lo, b->hi);
        vo_doc_cell(d, "%.2f - %.2f", b->flo, b->fhi);
        vo_doc_row(d);
    }
    if (c) {
        vo_doc_cell(d, "frequency window");
        vo_doc_cell(d, "-");
        vo_doc_cell(d, "%s", "every mode inside");
        vo_doc_cell(d, "%.2f - %.2f", c->has_min ? c->min : 0.0,
                    c->has_max ? c->max : INFINITY);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_problem(vo_rep *r, vo_doc *d)
{
    const vibopt_problem *p = r->p[0];
    vo_doc_heading(d, 1, "problem", "The problem");
    vo_doc_para(d, "%s (%s): %zu bodies, %zu mounts, %zu load cases, %zu shocks, "
                "%zu harmonic excitations. Units: mm, N, N/mm, deg, Hz unless stated.",
                p->name, p->file ? p->file : "", p->nbodies, p->nmounts, p->nloads,
                p->nshocks, p->nharmonics);
    for (size_t k = 0; k < r->ndesigns; k++)
        for (size_t i = 0; i < vibopt_analysis_warning_count(r->a[k]); i++)
            vo_doc_para(d, "Warning (%s): %s", r->label[k], vibopt_analysis_warning(r->a[k], i));
    vo_doc_heading(d, 2, "bodies", "Bodies");
    bodies_table(p, d);
    vo_doc_heading(d, 2, "mounts", "Mounts");
    mounts_table(p, d);
    loads_table(p, d);
    shocks_table(p, d);
    harmonics_table(p, d);
    bands_table(r, d);
}

/* ---- design before and after ---- */

static void design_rows(const vo_rep *r, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "x (mm)", "y", "z", "a (deg)", "b",
                                    "c", "ku (N/mm)", "kv", "kw", "part", NULL};
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < r->p[0]->nmounts; i++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vo_mount *m = &r->p[k]->mounts[i];
            vo_doc_cell(d, "%s", m->name);
            vo_doc_cell(d, "%s", r->label[k]);
            cells3(d, m->pos, MM, "%.1f");
            cells3(d, m->orient, DEG, "%.2f");
            cells3(d, m->k, 1e-3, "%.1f");
            vo_doc_cell(d, "%s", m->part ? m->part : "-");
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

/* Display scale and unit of a variable's parameter. */
static double param_scale(vo_param q, const char **unit)
{
    if (q <= VO_PARAM_POS_Z) {
        *unit = "mm";
        return MM;
    }
    if (q <= VO_PARAM_ORI_C) {
        *unit = "deg";
        return DEG;
    }
    if (q <= VO_PARAM_K_W) {
        *unit = "N/mm";
        return 1e-3;
    }
    *unit = "x";
    return 1;
}

static void variables_table(const vo_rep *r, vo_doc *d)
{
    static const char *const h[] = {"variable", "parameter", "mounts", "unit", "min", "max",
                                    "initial", "final", "on a bound", NULL};
    const vo_design *ds = &r->p[0]->design;
    const vibopt_optimize_result *o = r->opt;
    vo_doc_heading(d, 2, "variables", "Design variables");
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < ds->nvars; i++) {
        const vo_variable *v = &ds->vars[i];
        const char *unit;
        double s = param_scale(v->param, &unit);
        char ms[VO_DOC_CELL] = "";
        for (size_t k = 0; k < v->nmounts; k++) {
            size_t used = strlen(ms);
            snprintf(ms + used, sizeof ms - used, "%s%s", k ? ", " : "",
                     r->p[0]->mounts[v->mounts[k]].name);
        }
        const vibopt_opt_variable *ov = o && i < o->nvars ? &o->vars[i] : NULL;
        vo_doc_cell(d, "%s", v->name);
        vo_doc_cell(d, "%s", param_names[v->param]);
        vo_doc_cell(d, "%s", ms);
        vo_doc_cell(d, "%s", unit);
        vo_doc_cell(d, "%.4g", s * v->min);
        vo_doc_cell(d, "%.4g", s * v->max);
        vo_doc_cell(d, "%.4g", s * (ov ? ov->initial : v->initial));
        if (ov) {
            vo_doc_cell(d, "%.4g", s * ov->final);
            vo_doc_cell(d, "%s", ov->fixed ? "fixed" : ov->at_bound ? "at bound" : "-");
        } else {
            vo_doc_cell(d, "-");
            vo_doc_cell(d, "-");
        }
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_design(vo_rep *r, vo_doc *d)
{
    vo_doc_heading(d, 1, "design", r->ndesigns == 2 ? "The design before and after"
                                                    : "The design");
    design_rows(r, d);
    if (r->p[0]->design.present && r->p[0]->design.nvars)
        variables_table(r, d);
    if (r->p[0]->design.present && !r->opt)
        vo_doc_para(d, "The design section was not optimised in this run (analysis only).");
}
