/* output/summary.c: the command's readable summary, laid out like the handbook's VIBRATIO tables,
 * every number in the file's units (model/display.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/summary.h"
#include "output/summary.h"
#include "solve/analysis_impl.h"
#include "solve/shock_impl.h"
#include "design/robust.h"
#include "output/summary_events.h"
#include "core/blas.h"

int vo_summary_decimals(const vibopt_problem *p, vo_quantity q, int si_decimals)
{
    double s = vo_show_value(p, q, 1.0); /* display units per SI unit */
    int d = si_decimals - (s > 0 ? (int)lround(log10(s)) : 0);
    return d > 0 ? d : 0;
}

double vo_summary_z(double v, int decimals)
{
    return fabs(v) < 0.5 * pow(10, -decimals) ? 0.0 : v;
}

/* Rounded to the printed precision, a tiny negative prints as "-0": show it as 0. */
static double z(double v, double unit) { return fabs(v) < 0.5 * unit ? 0.0 : v; }

/* One SI value in the file's unit of q, rounded to d decimals' zero. */
static double sv(const vibopt_problem *p, vo_quantity q, double si, int d)
{
    return vo_summary_z(vo_show_value(p, q, si), d);
}

/* The handbook's names for a single body's DOFs. */
static const char *const hb_names[6] = {"X", "Y", "Z", "alpha", "beta", "gamma"};

static void dof_name(const vibopt_problem *p, size_t k, char *buf, size_t len)
{
    if (p->nbodies == 1)
        snprintf(buf, len, "%s", hb_names[k]);
    else
        snprintf(buf, len, "%s %s", p->bodies[k / 6].name, hb_names[k % 6]);
}

/* Column heads: the DOF names, with a row of body names above them for several bodies. */
static void dof_heads(const vibopt_problem *p, size_t n, int width, FILE *out)
{
    if (p->nbodies > 1) {
        fprintf(out, "%-*s", width, "");
        for (size_t k = 0; k < n; k++)
            fprintf(out, " %8.8s", k % 6 == 0 ? p->bodies[k / 6].name : "");
        fputc('\n', out);
    }
    fprintf(out, "%-*s", width, "");
    for (size_t k = 0; k < n; k++)
        fprintf(out, " %8s", hb_names[k % 6]);
}

static void mode_head(const vibopt_problem *p, const vibopt_modes *r, size_t m, char *buf,
                      size_t len)
{
    char lab[160];
    dof_name(p, r->dominant[m], lab, sizeof lab);
    snprintf(buf, len, "Frequency in %s = %.2f Hz (%.0f CPM)", lab, r->freq_hz[m],
             r->freq_hz[m] * 60);
}

static int is_firing(const vibopt_problem *p, double order)
{
    const vo_engine *e = &p->engine;
    return e->strokes > 0 && fabs(order - e->cylinders * 2.0 / e->strokes) < 1e-9;
}

/* "IN idle firing band 21.3-32.6 Hz": the forbidden band (margin included) holding a mode. */
static void band_text(const vibopt_problem *p, const vo_band *b, char *buf, size_t len)
{
    static const char *const kinds[3] = {"idle", "cruise", "avoid"};
    char order[32] = "";
    if (b->kind == 2)
        order[0] = '\0';
    else if (is_firing(p, b->order))
        snprintf(order, sizeof order, " firing");
    else
        snprintf(order, sizeof order, " order-%g", b->order);
    snprintf(buf, len, "IN %s%s band %.1f-%.1f Hz", kinds[b->kind < 3 ? b->kind : 2], order,
             b->flo, b->fhi);
}

/* The mark after a mode's row: degenerate, inside a band. Returns 1 for a firing band. */
static int mode_marks(const vibopt_problem *p, const vibopt_modes *r, size_t m,
                      const vo_band *bands, size_t nb, FILE *out)
{
    size_t n = r->n, which = 0;
    if (r->cluster[m] != m || (m + 1 < n && r->cluster[m + 1] == m))
        fputs("  (degenerate)", out);
    if (!vo_band_containing(bands, nb, r->freq_hz[m], &which))
        return 0;
    char txt[128];
    band_text(p, &bands[which], txt, sizeof txt);
    fprintf(out, "  %s", txt);
    return bands[which].kind != 2 && is_firing(p, bands[which].order);
}

static void modes_table(const vibopt_problem *p, const vibopt_modes *r, FILE *out)
{
    size_t n = r->n, nb = vo_bands(p, NULL, 0);
    vo_band *bands = nb ? malloc(nb * sizeof *bands) : NULL;
    nb = bands ? vo_bands(p, bands, nb) : 0;
    char head[256];
    int width = 36, firing = 0;
    for (size_t m = 0; m < n; m++) {
        mode_head(p, r, m, head, sizeof head);
        if ((int)strlen(head) > width)
            width = (int)strlen(head);
    }
    fprintf(out, "\nNatural frequencies and mode shapes (%zu DOFs; shapes max-normalised)\n", n);
    dof_heads(p, n, width, out);
    fprintf(out, "  decoupling\n");
    for (size_t m = 0; m < n; m++) {
        mode_head(p, r, m, head, sizeof head);
        fprintf(out, "%-*s", width, head);
        for (size_t k = 0; k < n; k++)
            fprintf(out, " %8.4f", z(r->shape[m * n + k], 1e-4));
        fprintf(out, "  %5.1f%%", 100 * r->decoupling[m]);
        firing |= mode_marks(p, r, m, bands, nb, out);
        fputc('\n', out);
    }
    free(bands);
    if (r->any_degenerate)
        fprintf(out, "Note: modes marked degenerate share a frequency; their shapes are one "
                     "choice of basis, aligned with the DOF axes.\n");
    if (r->dynamic) {   /* README 'Dynamic rates' */
        fprintf(out, "Note: modes at their own frequency's storage rates (dynamic rates); on "
                     "the static rates they would be at");
        for (size_t m = 0; m < n; m++)
            fprintf(out, "%s %.2f", m ? "," : "", r->static_rate_hz[m]);
        fprintf(out, " Hz.\n");
    }
    if (firing)
        fprintf(out, "Note: \"firing\" is the firing-frequency order, cylinders x 2 / strokes = "
                     "%g times the crank speed.\n",
                p->engine.cylinders * 2.0 / p->engine.strokes);
}

/* 1 when some body's inertia tensor has off-diagonal terms (products of inertia). */
static int has_products(const vibopt_problem *p)
{
    for (size_t b = 0; b < p->nbodies; b++) {
        const double *J = p->bodies[b].J;
        if (J[1] != 0 || J[2] != 0 || J[5] != 0)
            return 1;
    }
    return 0;
}

static void ked_table(const vibopt_problem *p, const vibopt_modes *r, FILE *out)
{
    size_t n = r->n;
    char lab[160];
    int negative = 0;
    fprintf(out, "\nKinetic energy distribution (%% of each mode's energy per DOF)\n%-14s", "DOF");
    for (size_t m = 0; m < n; m++)
        fprintf(out, " %7.2fHz", r->freq_hz[m]);
    fputc('\n', out);
    for (size_t k = 0; k < n; k++) {
        dof_name(p, k, lab, sizeof lab);
        fprintf(out, "%-14s", lab);
        for (size_t m = 0; m < n; m++) {
            double e = z(100 * r->ked[m * n + k], 0.1);
            negative |= e < 0;
            fprintf(out, " %9.1f", e);
        }
        fputc('\n', out);
    }
    if (negative || has_products(p))
        fprintf(out, "Note: with products of inertia a share can be slightly negative: they "
                     "couple the DOFs' kinetic energies; each column still sums to 100 %%.\n");
}

static void cos_lines(const vibopt_problem *p, const vibopt_analysis *a, FILE *out)
{
    const char *lu = vo_show_unit(p, VO_Q_LENGTH);
    int d = vo_summary_decimals(p, VO_Q_LENGTH, 4);
    fprintf(out, "\nCentre of stiffness\n");
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(a, b);
        if (!c->ok) {
            fprintf(out, "  %s: undefined (singular translational stiffness)\n", p->bodies[b].name);
            continue;
        }
        fprintf(out, "  %s: [%.*f, %.*f, %.*f] %s, %.*f %s from the COG\n", p->bodies[b].name, d,
                sv(p, VO_Q_LENGTH, c->position[0], d), d, sv(p, VO_Q_LENGTH, c->position[1], d),
                d, sv(p, VO_Q_LENGTH, c->position[2], d), lu, d,
                sv(p, VO_Q_LENGTH, c->distance, d), lu);
    }
}

static void static_body(const vibopt_problem *p, const vibopt_static_body *r, size_t b, FILE *out)
{
    const char *lu = vo_show_unit(p, VO_Q_LENGTH), *au = vo_show_unit(p, VO_Q_ANGLE);
    int dl = vo_summary_decimals(p, VO_Q_LENGTH, 6), da = vo_summary_decimals(p, VO_Q_ANGLE, 6);
    int dp = vo_summary_decimals(p, VO_Q_LENGTH, 4);
    fprintf(out, "  %s: x y z = %.*f %.*f %.*f %s, alpha beta gamma = %.*f %.*f %.*f %s, "
                 "tilt %.*f %s\n",
            p->bodies[b].name, dl, sv(p, VO_Q_LENGTH, r->translation[0], dl), dl,
            sv(p, VO_Q_LENGTH, r->translation[1], dl), dl,
            sv(p, VO_Q_LENGTH, r->translation[2], dl), lu, da,
            sv(p, VO_Q_ANGLE, r->rotation[0], da), da, sv(p, VO_Q_ANGLE, r->rotation[1], da), da,
            sv(p, VO_Q_ANGLE, r->rotation[2], da), au, da, sv(p, VO_Q_ANGLE, r->tilt, da), au);
    int pad = (int)strlen(p->bodies[b].name);
    if (r->has_center_of_rotation)
        fprintf(out, "  %*s  centre of rotation xc yc zc = %.*f %.*f %.*f %s\n", pad, "", dp,
                sv(p, VO_Q_LENGTH, r->center_of_rotation[0], dp), dp,
                sv(p, VO_Q_LENGTH, r->center_of_rotation[1], dp), dp,
                sv(p, VO_Q_LENGTH, r->center_of_rotation[2], dp), lu);
    else
        fprintf(out, "  %*s  centre of rotation: none (pure translation)\n", pad, "");
}

/* Room for a side's name on axis a: where some mount of p knows which side compresses. */
static int side_width(const vibopt_problem *p, int a)
{
    for (size_t m = 0; m < p->nmounts; m++)
        if (vo_mount_compression(&p->mounts[m], a))
            return 12;
    return 0;
}

/* One axis' travel used: signed % of the limit on the deflected side, then that side's name
 * where the mount knows which side compresses (contract part three, "Travel sides": the
 * sign alone says it elsewhere); a share that prints as 0 has no side. */
static void travel_cell(FILE *out, const vibopt_problem *p, const vo_mount *mt, int a, double u,
                        int has)
{
    int wid = a < 2 ? side_width(p, a) : 0; /* the last axis is not padded */
    if (!has) {
        fprintf(out, "       -%*s", wid, "");
        return;
    }
    double v = z(100 * u, 0.1);
    const char *side = vo_mount_compression(mt, a) && v != 0 ? vo_travel_side(mt, a, u) : "";
    char cell[16];
    snprintf(cell, sizeof cell, "%s%s", side[0] ? " " : "", side);
    fprintf(out, " %6.1f%%%-*s", v, wid, cell);
}

/* The travel used per axis of deflection d, "-" where that side has no limit, FAIL beyond
 * 100 %. */
static void travel_cells(const vibopt_problem *p, const vo_mount *mt, const double d[3],
                         int has_travel, FILE *out)
{
    if (!has_travel) {
        fputs("  no travel", out);
        return;
    }
    int fail = 0;
    fputc(' ', out);
    for (int a = 0; a < 3; a++) {
        int has = 0;
        double u = vo_travel_used(&mt->limits, a, d[a], &has);
        travel_cell(out, p, mt, a, u, has);
        fail |= has && fabs(u) > 1;
    }
    if (fail)
        fputs("  FAIL", out);
}

/* The torque roll axis (README, "Torque roll axis"), with an engine block only. */
static void tra_lines(const vibopt_problem *p, const vibopt_analysis *a, FILE *out)
{
    const vibopt_tra *t = vibopt_analysis_tra(a);
    if (!t)
        return;
    char ang[48], off[48], rma[48];
    fprintf(out, "\nTorque roll axis of %s (crank axis [%.3f, %.3f, %.3f])\n",
            p->bodies[t->body].name, z(t->crank_axis[0], 1e-3), z(t->crank_axis[1], 1e-3),
            z(t->crank_axis[2], 1e-3));
    fprintf(out, "  direction [%.3f, %.3f, %.3f], %s from the crank axis\n",
            z(t->direction[0], 1e-3), z(t->direction[1], 1e-3), z(t->direction[2], 1e-3),
            vo_show(ang, sizeof ang, p, VO_Q_ANGLE, t->angle_to_crank, 3));
    fprintf(out, "  roll mode %zu (%.2f Hz) takes %.1f%% of a crank torque's energy; its axis is "
                 "%s off the TRA and passes %s from the COG\n",
            t->roll_mode, t->roll_mode_frequency_hz, 100 * t->torque_decoupling,
            vo_show(rma, sizeof rma, p, VO_Q_ANGLE, t->roll_mode_angle, 3),
            vo_show(off, sizeof off, p, VO_Q_LENGTH, t->axis_offset, 3));
}

/* The tangent rates of the mounts with a force-deflection curve at this equilibrium, and
 * the Newton steps it took (nothing for a linear model: its rates are the table's). */
static void static_tangents(const vibopt_problem *p, const vibopt_static_case *c, FILE *out)
{
    const char *ku = vo_show_unit(p, VO_Q_STIFFNESS);
    int dk = vo_summary_decimals(p, VO_Q_STIFFNESS, 0), any = 0;
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        if (!mt->nonlinear)
            continue;
        if (!any++)
            fprintf(out, "  Tangent rates u v w (%s), nonlinear equilibrium in %zu Newton step%s\n",
                    ku, c->iterations, c->iterations == 1 ? "" : "s");
        fprintf(out, "  %-16.16s", mt->name);
        for (int a = 0; a < 3; a++)
            fprintf(out, " %9.*f", dk, sv(p, VO_Q_STIFFNESS, c->mounts[m].tangent_stiffness[a], dk));
        fputc('\n', out);
    }
}

static void static_case(const vibopt_problem *p, const vibopt_static_case *c, size_t i, FILE *out)
{
    const char *lu = vo_show_unit(p, VO_Q_LENGTH), *fu = vo_show_unit(p, VO_Q_FORCE);
    int dl = vo_summary_decimals(p, VO_Q_LENGTH, 6), dp = vo_summary_decimals(p, VO_Q_LENGTH, 4);
    int df = vo_summary_decimals(p, VO_Q_FORCE, 0);
    char hp[64], hd[64], hf[64];
    fprintf(out, "\nStatic deflection: %s\n", p->loads[i].name);
    for (size_t b = 0; b < p->nbodies; b++)
        static_body(p, &c->bodies[b], b, out);
    snprintf(hp, sizeof hp, "Position x y z (%s)", lu);
    snprintf(hd, sizeof hd, "Deflection u v w (%s)", lu);
    snprintf(hf, sizeof hf, "Force u v w (%s)", fu);
    fprintf(out, "  %-16s%30s %30s %30s   %s\n", "Mount", hp, hd, hf, "Travel used u v w");
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        const vibopt_static_mount *d = &c->mounts[m];
        fprintf(out, "  %-16.16s", mt->name);
        for (int a = 0; a < 3; a++)
            fprintf(out, " %9.*f", dp, sv(p, VO_Q_LENGTH, mt->pos[a], dp));
        fputc(' ', out);
        for (int a = 0; a < 3; a++)
            fprintf(out, " %9.*f", dl, sv(p, VO_Q_LENGTH, d->deflection[a], dl));
        fputc(' ', out);
        for (int a = 0; a < 3; a++)
            fprintf(out, " %9.*f", df, sv(p, VO_Q_FORCE, d->force[a], df));
        travel_cells(p, mt, d->deflection, d->has_travel, out);
        fputc('\n', out);
    }
    static_tangents(p, c, out);
}

/* ---- dynamics ------------------------------------------------------------------------ */

void vo_shock_extreme_get(const vibopt_problem *p, const vibopt_shock *w, size_t idx, size_t m,
                          vo_shock_extreme *e)
{
    const vibopt_shock_mount_peak *mp = &vibopt_shock_get(w, idx)->mounts[m];
    const vo_mount *mt = &p->mounts[m];
    w = vo_shock_of(w, idx);   /* its own operating point's forces (contract 11.1) */
    e->fail = 0;
    for (int a = 0; a < 3; a++) {
        int hi = mp->total_max[a] >= -mp->total_min[a];
        e->deflection[a] = hi ? mp->total_max[a] : mp->total_min[a];
        e->force[a] = vo_shock_mount_force(w, p, m, a,
                                           hi ? mp->max_deflection[a] : mp->min_deflection[a]);
        e->has[a] = e->other_has[a] = 0;
        e->used[a] = e->other_used[a] = 0;
        if (!mt->has_travel)
            continue;
        e->used[a] = vo_travel_used(&mt->limits, a, e->deflection[a], &e->has[a]);
        e->other_used[a] = vo_travel_used(&mt->limits, a, hi ? mp->total_min[a] : mp->total_max[a],
                                          &e->other_has[a]);
        e->fail |= (e->has[a] && fabs(e->used[a]) > 1) ||
                   (e->other_has[a] && fabs(e->other_used[a]) > 1);
    }
}

/* One mount's shock line: per axis the extreme of the total deflection, the force and the
 * travel used at that instant and side (contract part three, "One reference state per
 * line"); a larger share of the other side's travel is named after it. */
static void shock_mount(FILE *out, const vibopt_problem *p, const vibopt_shock *w, size_t idx,
                        size_t m)
{
    vo_shock_extreme e;
    vo_shock_extreme_get(p, w, idx, m, &e);
    const vo_mount *mt = &p->mounts[m];
    int dl = vo_summary_decimals(p, VO_Q_LENGTH, 6), df = vo_summary_decimals(p, VO_Q_FORCE, 0);
    fprintf(out, "  %-16s u v w =", mt->name);
    for (int a = 0; a < 3; a++)
        fprintf(out, " %7.*f", dl, sv(p, VO_Q_LENGTH, e.deflection[a], dl));
    fprintf(out, " %s  force", vo_show_unit(p, VO_Q_LENGTH));
    for (int a = 0; a < 3; a++)
        fprintf(out, " %6.*f", df, sv(p, VO_Q_FORCE, e.force[a], df));
    fprintf(out, " %s", vo_show_unit(p, VO_Q_FORCE));
    if (!mt->has_travel)
        return;
    fputs("  travel used", out);
    for (int a = 0; a < 3; a++)
        travel_cell(out, p, mt, a, e.used[a], e.has[a]);
    for (int a = 0; a < 3; a++)
        if (e.other_has[a] && fabs(e.other_used[a]) > fabs(e.used[a]))
            fprintf(out, "; %c on the %s side %.1f%%", "uvw"[a],
                    vo_travel_side(mt, a, e.other_used[a]), z(100 * e.other_used[a], 0.1));
    if (e.fail)
        fputs("  FAIL (exceeds travel)", out);
}

void vo_summary_shock(FILE *out, const vibopt_problem *p, const vibopt_shock *w, size_t idx)
{
    const vibopt_shock_result *r = vibopt_shock_get(w, idx);
    if (!out || !r || !r->valid)
        return;
    const char *lu = vo_show_unit(p, VO_Q_LENGTH), *au = vo_show_unit(p, VO_Q_ANGLE);
    int dl = vo_summary_decimals(p, VO_Q_LENGTH, 6), da = vo_summary_decimals(p, VO_Q_ANGLE, 6);
    fprintf(out, "shock %s (t_end %.4g s%s): per mount axis the extreme total deflection, "
                 "the force and the travel used there\n", p->shocks[idx].name, r->t_end,
            r->integrated ? ", integrated in time: nonlinear mounts" : "");
    for (size_t m = 0; m < r->nmounts; m++) {
        shock_mount(out, p, w, idx, m);
        fputc('\n', out);
    }
    for (size_t b = 0; b < r->nbodies; b++) {
        const vibopt_shock_body_peak *bp = &r->bodies[b];
        fprintf(out, "  %-16s peak x y z = %7.*f %7.*f %7.*f %s, rx ry rz = %.*f %.*f %.*f %s\n",
                p->bodies[b].name, dl, sv(p, VO_Q_LENGTH, bp->peak_translation[0], dl), dl,
                sv(p, VO_Q_LENGTH, bp->peak_translation[1], dl), dl,
                sv(p, VO_Q_LENGTH, bp->peak_translation[2], dl), lu, da,
                sv(p, VO_Q_ANGLE, bp->peak_rotation[0], da), da,
                sv(p, VO_Q_ANGLE, bp->peak_rotation[1], da), da,
                sv(p, VO_Q_ANGLE, bp->peak_rotation[2], da), au);
    }
}

/* Where a DOF's peak lies: a resonance, or the range's start or end for a response that
 * only falls or rises over the range (no resonance inside it). */
static void peak_where(const vibopt_harmonic_result *r, size_t k, char *buf, size_t len)
{
    double f = r->peaks[k].frequency_hz;
    char at[48];
    if (r->is_order)   /* an order sweep's point is an engine speed */
        snprintf(at, sizeof at, "%.0f rpm, %.3f Hz", 60 * f / r->order, f);
    else
        snprintf(at, sizeof at, "%.3f Hz", f);
    if (!(r->peaks[k].amplitude > 0))
        snprintf(buf, len, "(not excited)");
    else if (f <= r->freq_hz[0])
        snprintf(buf, len, "at the range start (%s): no resonance in the range", at);
    else if (f >= r->freq_hz[r->npoints - 1])
        snprintf(buf, len, "at the range end (%s): no resonance in the range", at);
    else
        snprintf(buf, len, "at %s", at);
}

/* An order sweep's mount forces: each axis' peak in dB re 1 N and the speed of the peak. */
static void order_force_lines(FILE *out, const vibopt_problem *p,
                              const vibopt_harmonic_result *r)
{
    for (size_t m = 0; m < r->nmounts; m++) {
        const vibopt_harmonic_mount_peak *mp = &r->mounts[m];
        fprintf(out, "  %-16s peak force u v w =", p->mounts[m].name);
        for (int a = 0; a < 3; a++)
            if (mp->peak_force[a] > 0)
                fprintf(out, " %.1f dB at %.0f rpm%s", 20 * log10(mp->peak_force[a]),
                        60 * mp->frequency_of_force[a] / r->order, a < 2 ? "," : "\n");
            else
                fprintf(out, " - (none)%s", a < 2 ? "," : "\n");
    }
}

void vo_summary_harmonic(FILE *out, const vibopt_problem *p, const vibopt_harmonic *w,
                         size_t idx)
{
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, idx);
    if (!out || !r || !r->valid || !r->npoints)
        return;
    const vo_harmonic *h = &p->harmonics[idx];
    const char *lu = vo_show_unit(p, VO_Q_LENGTH), *fu = vo_show_unit(p, VO_Q_FORCE);
    if (h->is_order)
        fprintf(out, "harmonic %s (order %g, %.4g-%.4g rpm = %.4g-%.4g Hz, %zu points):\n",
                h->name, h->order, 60 * h->speed[0], 60 * h->speed[1], h->range[0],
                h->range[1], r->npoints);
    else
        fprintf(out, "harmonic %s (%.4g-%.4g Hz, %zu points):\n", h->name, h->range[0],
                h->range[1], r->npoints);
    for (size_t k = 0; k < r->n; k++) {
        char lab[160], where[96];
        vo_dof_label(p, k, lab, sizeof lab);
        vo_quantity q = k % 6 < 3 ? VO_Q_LENGTH : VO_Q_ANGLE;
        peak_where(r, k, where, sizeof where);
        fprintf(out, "  %-20s peak %9.4g %-3s %s\n", lab,
                vo_show_value(p, q, r->peaks[k].amplitude), vo_show_unit(p, q), where);
    }
    for (size_t m = 0; m < r->nmounts; m++) {
        const vibopt_harmonic_mount_peak *mp = &r->mounts[m];
        fprintf(out, "  %-16s peak u v w = %.4g %.4g %.4g %s, force %.4g %.4g %.4g %s\n",
                p->mounts[m].name, vo_show_value(p, VO_Q_LENGTH, mp->peak_deflection[0]),
                vo_show_value(p, VO_Q_LENGTH, mp->peak_deflection[1]),
                vo_show_value(p, VO_Q_LENGTH, mp->peak_deflection[2]), lu,
                vo_show_value(p, VO_Q_FORCE, mp->peak_force[0]),
                vo_show_value(p, VO_Q_FORCE, mp->peak_force[1]),
                vo_show_value(p, VO_Q_FORCE, mp->peak_force[2]), fu);
    }
    if (h->is_order)
        order_force_lines(out, p, r);
    if (isfinite(r->peak_transmissibility))
        fprintf(out, "  peak transmissibility %.4g at %.3f Hz\n", r->peak_transmissibility,
                r->frequency_of_peak_transmissibility);
    else
        fputs("  peak transmissibility n/a (no applied force: a pure moment)\n", out);
}

/* ---- the whole run -------------------------------------------------------------------- */

/* One line per analysis naming its operating point, when they are not all the top-level
 * one (contract 11.1). */
static void state_lines(const vibopt_problem *p, FILE *out)
{
    if (!vo_problem_has_states(p))
        return;
    fprintf(out, "Operating points of the analyses (top level: %s; at a load case the modes, "
                 "centres of stiffness, TRA and harmonics use the tangent rates of its "
                 "equilibrium, shocks start from it on the curves, travel on the total "
                 "deflection; none: the mounts as written, rates at zero deflection):\n",
            vo_state_name(p, p->operating_point));
    fprintf(out, "  modes, centres of stiffness, TRA: %s\n",
            vo_state_name(p, vo_state_of(p, &p->modes_op)));
    for (size_t i = 0; i < p->nshocks; i++)
        fprintf(out, "  shock %s: %s\n", p->shocks[i].name,
                vo_state_name(p, vo_state_of(p, &p->shocks[i].op)));
    for (size_t i = 0; i < p->nharmonics; i++)
        fprintf(out, "  harmonic %s: %s\n", p->harmonics[i].name,
                vo_state_name(p, vo_state_of(p, &p->harmonics[i].op)));
}

void vibopt_summary_fprint(const vibopt_run *run, FILE *out)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG_VOID(run && run->final_design && run->final && out);
    const vibopt_problem *p = run->final_design;
    const vibopt_analysis *a = run->final;
    fprintf(out, "vibopt %s: %s (%s)%s", vibopt_version(), p->name, p->file,
            run->initial ? " - optimised design" : "");
    const vibopt_optimize_result *o = run->opt;
    const vibopt_robustness *rb = run->robustness;
    if (o && rb && rb->optimised) /* the headline: nominal first (contract, "Headlines") */
        fprintf(out, ", %s: objective (nominal terms) %.6g -> %.6g, robust objective (%s) "
                     "%.6g -> %.6g", run->feasible ? "feasible" : "INFEASIBLE",
                vo_opt_nominal_objective(o, &o->initial), vo_opt_nominal_objective(o, &o->final),
                rb->objective, o->initial.objective, o->final.objective);
    fputc('\n', out);
    if (p->operating_point < p->nloads && !vo_problem_has_states(p))
        fprintf(out, "Operating point: load case %s (modes, centres of stiffness, TRA and "
                     "harmonics at its tangent rates; shocks from its equilibrium on the curves, "
                     "travel on the total deflection)\n",
                p->loads[p->operating_point].name);
    state_lines(p, out);
    modes_table(p, vibopt_analysis_modes(a), out);
    ked_table(p, vibopt_analysis_modes(a), out);
    cos_lines(p, a, out);
    tra_lines(p, a, out);
    for (size_t i = 0; i < p->nloads; i++)
        static_case(p, vibopt_static_get(vibopt_analysis_static(a), i), i, out);
    for (size_t i = 0; i < p->nshocks; i++) {
        fputc('\n', out);
        vo_summary_shock(out, p, vibopt_analysis_shock(a), i);
    }
    for (size_t i = 0; i < p->nharmonics; i++) {
        fputc('\n', out);
        vo_summary_harmonic(out, p, vibopt_analysis_harmonic(a), i);
    }
    vo_summary_events(out, p, a);
    if (run->opt) {
        char ys[512];
        vo_robust_short_text(rb, ys, sizeof ys);
        fputc('\n', out);
        vo_optimize_summary(out, run->problem, (const vibopt_optimize_result *)run->opt,
                            run->feasible, rb && rb->optimised ? rb->objective : NULL, ys);
    }
    if (run->robustness) {
        fputc('\n', out);
        vo_summary_robust(out, p, run->robustness);
    }
}

void vibopt_problem_describe(const vibopt_problem *p, FILE *out)
{
    VO_ARG_VOID(p && out);
    fprintf(out, "%s: %s: ok: %zu bodies, %zu mounts, %zu load cases, %zu shocks, %zu harmonics",
            p->file, p->name, p->nbodies, p->nmounts, p->nloads, p->nshocks, p->nharmonics);
    if (p->nevents)
        fprintf(out, ", %zu events", p->nevents);
    fprintf(out, "%s\n", p->design.present ? ", design section" : "");
}
