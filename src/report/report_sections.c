/* report/report_sections.c: the report's input sections: the problem as read (bodies, mounts,
 * loads, shocks, harmonics, forbidden bands) and the design variables. */
#include <math.h>
#include <string.h>
#include "vibopt/optimize.h"
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

static const char *const pulse_names[] = {"half-sine", "rectangular", "triangular", "sawtooth",
                                          "table"};
static const char *const param_names[VO_NPARAMS] = {
    "position.x", "position.y", "position.z", "orientation.a", "orientation.b",
    "orientation.c", "stiffness.u", "stiffness.v", "stiffness.w", "stiffness.scale"};

/* A number of quantity q in p's unit with sig significant digits. */
static void cell_g(vo_doc *d, const vibopt_problem *p, vo_quantity q, double si, int sig)
{
    vo_doc_cell(d, "%.*g", sig, vo_show_value(p, q, si));
}

/* A mount axis' travel: the negative / positive side's limits, each named "compression" or
 * "extension" where the mount knows which side compresses; "-" without any. */
static void travel_cell(vo_doc *d, const vibopt_problem *p, const vo_mount *m, int a)
{
    const vo_travel *t = &m->limits;
    char lo[32], hi[32];
    if (t->lo[a] == 0 && t->hi[a] == 0) {
        vo_doc_cell(d, "-");
        return;
    }
    int named = vo_mount_compression(m, a) != 0;
    vo_doc_cell(d, "%s%s%s / %s%s%s", named ? vo_travel_side(m, a, -1) : "", named ? " " : "",
                t->lo[a] != 0 ? vo_rep_num(lo, sizeof lo, p, VO_Q_LENGTH, t->lo[a], VO_RES_LEN) : "-",
                named ? vo_travel_side(m, a, 1) : "", named ? " " : "",
                t->hi[a] != 0 ? vo_rep_num(hi, sizeof hi, p, VO_Q_LENGTH, t->hi[a], VO_RES_LEN) : "-");
}

/* ---- problem ---- */

static void bodies_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"body", "mass (@m)", "COG x (@L)", "y", "z",
                                    "Ixx (@I)", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", NULL};
    vo_rep_head(d, p, h);
    for (size_t b = 0; b < p->nbodies; b++) {
        const vo_body *y = &p->bodies[b];
        vo_doc_cell(d, "%s", y->name);
        vo_rep_cell(d, p, VO_Q_MASS, y->mass, 1e-3);
        vo_rep_cells3(d, p, VO_Q_LENGTH, y->cog, VO_RES_LEN);
        cell_g(d, p, VO_Q_INERTIA, y->J[0], 4);
        cell_g(d, p, VO_Q_INERTIA, y->J[4], 4);
        cell_g(d, p, VO_Q_INERTIA, y->J[8], 4);
        /* the tensor holds -Ixy etc. (CAD products of inertia) */
        cell_g(d, p, VO_Q_INERTIA, -y->J[1], 4);
        cell_g(d, p, VO_Q_INERTIA, -y->J[2], 4);
        cell_g(d, p, VO_Q_INERTIA, -y->J[5], 4);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void mounts_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"mount", "body", "to", "ku (@K)", "kv", "kw",
                                    "cu (@C)", "cv", "cw", "loss factor",
                                    "travel u, - / + side (@L)", "v", "w", NULL};
    vo_rep_head(d, p, h);
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        vo_doc_cell(d, "%s", m->name);
        vo_doc_cell(d, "%s", p->bodies[m->body].name);
        vo_doc_cell(d, "%s", m->to == VO_GROUND ? "ground" : p->bodies[m->to].name);
        vo_rep_cells3(d, p, VO_Q_STIFFNESS, m->k, VO_RES_K);
        vo_rep_cells3(d, p, VO_Q_DAMPING, m->c, VO_RES_C);
        vo_doc_cell(d, "%.3g", m->eta);
        for (int k = 0; k < 3; k++)
            if (m->has_travel)
                travel_cell(d, p, m, k);
            else
                vo_doc_cell(d, "-");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void loads_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"load case", "gravity", "body", "Fx (@F)", "Fy", "Fz",
                                    "Mx (@M)", "My", "Mz", NULL};
    if (!p->nloads)
        return;
    vo_doc_heading(d, 2, "loads", "Static load cases");
    vo_rep_head(d, p, h);
    for (size_t i = 0; i < p->nloads; i++) {
        const vo_load *l = &p->loads[i];
        vo_doc_cell(d, "%s", l->name);
        vo_doc_cell(d, "%s", l->gravity ? "m g" : "-");
        vo_doc_cell(d, "%s", l->body == VO_NONE ? "-" : p->bodies[l->body].name);
        vo_rep_cells3(d, p, VO_Q_FORCE, l->force, 0.1);
        vo_rep_cells3(d, p, VO_Q_MOMENT, l->moment, 0.1);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void shocks_table(const vibopt_problem *p, vo_doc *d)
{
    static const char *const h[] = {"shock", "pulse", "peak (@a)", "duration (@T)",
                                    "direction", "input", NULL};
    if (!p->nshocks)
        return;
    vo_doc_heading(d, 2, "shocks", "Shock pulses");
    vo_rep_head(d, p, h);
    for (size_t i = 0; i < p->nshocks; i++) {
        const vo_shock *s = &p->shocks[i];
        vo_doc_cell(d, "%s", s->name);
        vo_doc_cell(d, "%s", pulse_names[s->pulse]);
        vo_rep_cell(d, p, VO_Q_ACCELERATION, s->peak, 0.01);
        vo_rep_cell(d, p, VO_Q_TIME, s->duration, 1e-5);
        vo_doc_cell(d, "[%.3g, %.3g, %.3g]", s->dir[0], s->dir[1], s->dir[2]);
        vo_doc_cell(d, "%s", s->input_force ? "force" : "base");
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void harmonic_amplitude(const vibopt_problem *p, const vo_harmonic *x, vo_doc *d)
{
    char text[VO_DOC_CELL];
    if (x->kind == VO_HARM_UNBALANCE) {
        snprintf(text, sizeof text, "%.4g..%.4g @U", vo_show_value(p, VO_Q_UNBALANCE,
                 x->unbalance[0]), vo_show_value(p, VO_Q_UNBALANCE, x->unbalance[1]));
    } else if (x->ncrank && !vo_harmonic_has_vector(x)) {   /* a crank torque alone */
        snprintf(text, sizeof text, "crank torque %.4g..%.4g @M",
                 vo_show_value(p, VO_Q_MOMENT, x->crank_torque[0]),
                 vo_show_value(p, VO_Q_MOMENT, x->crank_torque[x->ncrank - 1]));
    } else {
        double f[3], m[3];
        for (int i = 0; i < 3; i++) {
            f[i] = vo_show_value(p, VO_Q_FORCE, x->force[i]);
            m[i] = vo_show_value(p, VO_Q_MOMENT, x->moment[i]);
        }
        snprintf(text, sizeof text, "F [%.3g %.3g %.3g] @F, M [%.3g %.3g %.3g] @M%s", f[0], f[1],
                 f[2], m[0], m[1], m[2], x->ncrank ? " + crank torque" : "");
    }
    char out[VO_DOC_CELL];
    vo_rep_unitstr(out, sizeof out, p, text);
    vo_doc_cell(d, "%s", out);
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
        char ord[32] = "";
        if (x->is_order)
            vo_rep_order_text(x, ord, sizeof ord);
        const char *kind = x->kind == VO_HARM_UNBALANCE ? "unbalance"
                           : vo_harmonic_has_vector(x) ? "force/moment"
                                                       : "crank torque";
        vo_doc_cell(d, "%s%s%s", kind, x->is_order ? ", order " : "", ord);
        harmonic_amplitude(p, x, d);
        for (int e = 0; e < 2; e++)   /* an order sweep's ends are engine speeds */
            if (x->is_order)
                vo_doc_cell(d, "%.2f (%.0f rpm)", x->range[e], 60 * x->speed[e]);
            else
                vo_doc_cell(d, "%.2f", x->range[e]);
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
        vo_doc_para(d, "Engine: %d cylinders, %d strokes, margin %.0f%%. The order \"firing\" "
                    "is the firing-frequency order, cylinders x 2 / strokes = %g (the number "
                    "of firings per crank revolution), not the cylinders' firing sequence.",
                    e->cylinders, e->strokes, 100 * e->margin, vo_rep_firing_order(e));
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < r->nbands; i++) {
        const vo_band *b = &r->bands[i];
        vo_doc_cell(d, "%s", names[b->kind]);
        if (b->kind == 2)
            vo_doc_cell(d, "-");
        else if (b->order == vo_rep_firing_order(e))
            vo_doc_cell(d, "%g (firing frequency)", b->order);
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
        if (c->has_max)
            vo_doc_cell(d, "%.2f - %.2f", c->has_min ? c->min : 0.0, c->max);
        else   /* no upper limit: say so, never "inf" */
            vo_doc_cell(d, "%.2f and above", c->min);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_problem(vo_rep *r, vo_doc *d)
{
    const vibopt_problem *p = r->p[0];
    vo_doc_heading(d, 1, "problem", "The problem");
    char units[160];
    vo_rep_unitstr(units, sizeof units, p, "@L, @F, @K, @A, Hz");
    vo_doc_para(d, "%s (%s): %zu bodies, %zu mounts, %zu load cases, %zu shocks, "
                "%zu harmonic excitations. Units: %s unless stated (the file's units).",
                p->name, p->file ? p->file : "", p->nbodies, p->nmounts, p->nloads,
                p->nshocks, p->nharmonics, units);
    for (size_t i = 0; i < vibopt_problem_warning_count(p); i++)   /* the reader's */
        vo_doc_para(d, "Input warning: %s", vibopt_problem_warning(p, i));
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
    static const char *const h[] = {"mount", "design", "x (@L)", "y", "z", "a (@A)", "b",
                                    "c", "ku (@K)", "kv", "kw", "part", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t i = 0; i < r->p[0]->nmounts; i++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vo_mount *m = &r->p[k]->mounts[i];
            vo_doc_cell(d, "%s", m->name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_LENGTH, m->pos, VO_RES_LEN);
            vo_rep_cells3(d, p, VO_Q_ANGLE, m->orient, VO_RES_ANGLE_DESIGN);
            vo_rep_cells3(d, p, VO_Q_STIFFNESS, m->k, VO_RES_K);
            vo_doc_cell(d, "%s", m->part ? m->part : "-");
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

/* The quantity of a variable's parameter (a stiffness factor has none). */
static vo_quantity param_quantity(vo_param q)
{
    return q <= VO_PARAM_POS_Z ? VO_Q_LENGTH : q <= VO_PARAM_ORI_C ? VO_Q_ANGLE
                                             : q <= VO_PARAM_K_W ? VO_Q_STIFFNESS : VO_Q_NONE;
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
        vo_quantity q = param_quantity(v->param);
        const vibopt_problem *p = r->p[0];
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
        vo_doc_cell(d, "%s", q == VO_Q_NONE ? "x" : vo_show_unit(p, q));
        cell_g(d, p, q, v->min, 4);
        cell_g(d, p, q, v->max, 4);
        cell_g(d, p, q, ov ? ov->initial : v->initial, 4);
        if (ov) {
            cell_g(d, p, q, ov->final, 4);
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
