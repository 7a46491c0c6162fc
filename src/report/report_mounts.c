/* report/report_mounts.c: the mount specification sheet, one table per mount (mounts.csv in the report). */
#include <math.h>
#include <stdio.h>
#include "vibopt/static.h"
#include "solve/analysis_impl.h"
#include "output/csv.h"
#include "model/spec.h"
#include "report/report_impl.h"

static void row3(vo_doc *d, const vibopt_problem *p, const char *label, vo_quantity q,
                 const double *v, double res);

/* ---- the mount model per axis (contract 10.7) ---- */

void vo_rep_law_text(char *buf, size_t len, const vibopt_problem *p, const vo_law *L)
{
    char a[48], b[48], c[48];
    switch (L->kind) {
    case VO_LAW_LINEAR:
        snprintf(buf, len, "linear");
        return;
    case VO_LAW_TABLE:
        snprintf(buf, len, "table, %zu knots (listed below)", L->npts);
        return;
    case VO_LAW_SNUBBER:
        snprintf(buf, len, "snubber: gaps %s / %s, rate %s", vo_show(a, sizeof a, p, VO_Q_LENGTH,
                 L->gap_lo, 4), vo_show(b, sizeof b, p, VO_Q_LENGTH, L->gap_hi, 4),
                 vo_show(c, sizeof c, p, VO_Q_STIFFNESS, L->rate, 4));
        return;
    }
    snprintf(buf, len, "?");   /* not reached: every kind has its case above */
}

void vo_rep_dyn_text(char *buf, size_t len, const vibopt_problem *p, const vo_dyn *d)
{
    char a[48];
    switch (d->kind) {
    case VO_DYN_NONE:
        snprintf(buf, len, "none (static rate)");
        return;
    case VO_DYN_CONST:
        snprintf(buf, len, "constant: ratio %.4g, loss factor %.4g", d->ratio, d->eta);
        return;
    case VO_DYN_TABLE:
        snprintf(buf, len, "table, %zu rows %.4g-%.4g Hz (listed below)", d->nrows,
                 d->rows[0], d->rows[3 * (d->nrows - 1)]);
        return;
    case VO_DYN_HYDRO:
        snprintf(buf, len, "one-pole hydro: peak %.4g Hz at %s; r = %.4g, fc = %.4g Hz",
                 d->f_peak, vo_show(a, sizeof a, p, VO_Q_ANGLE, d->phi_max, 4), d->r, d->fc);
        return;
    case VO_DYN_TRACK:
        snprintf(buf, len, "inertia-track hydro: track %.4g Hz, damping %.4g, notch %.4g Hz, "
                 "r = %.4g; b = %.4g, rho = %.4g", d->ft, d->zeta, d->fn, d->r, d->b, d->rho);
        return;
    case VO_DYN_AMPL: {
        /* the modes' and shocks' amplitudes: the end entries, or dynamic_amplitude's values */
        char lo[64], hi[64], am[64] = "the first", as[64] = "the last";
        if (d->a_modes != d->ampl[0])
            vo_show(am, sizeof am, p, VO_Q_LENGTH, d->a_modes, 4);
        if (d->a_shock != d->ampl[d->nampl - 1])
            vo_show(as, sizeof as, p, VO_Q_LENGTH, d->a_shock, 4);
        snprintf(buf, len, "by amplitude: %zu entries, %s to %s (modes at %s, shocks at %s)",
                 d->nampl, vo_show(lo, sizeof lo, p, VO_Q_LENGTH, d->ampl[0], 4),
                 vo_show(hi, sizeof hi, p, VO_Q_LENGTH, d->ampl[d->nampl - 1], 4), am, as);
        return;
    }
    }
    snprintf(buf, len, "?");   /* not reached: every kind has its case above */
}

/* A row of three text cells, one per axis. */
static void text_row(vo_doc *d, const char *label, const char *const cell[3])
{
    vo_doc_cell(d, "%s", label);
    for (int x = 0; x < 3; x++)
        vo_doc_cell(d, "%s", cell[x]);
    vo_doc_row(d);
}

/* The travel limit of one side (sign < 0: the negative) per axis, "-" where none, named
 * compression/extension where known. */
static void travel_row(vo_doc *d, const vibopt_problem *p, const vo_mount *mt, double sign)
{
    char lab[96];
    vo_rep_unitstr(lab, sizeof lab, p, sign < 0 ? "travel, - side (@L)" : "travel, + side (@L)");
    vo_doc_cell(d, "%s", lab);
    for (int x = 0; x < 3; x++) {
        double t = sign < 0 ? mt->limits.lo[x] : mt->limits.hi[x];
        char num[48];
        if (!mt->has_travel || t == 0)
            vo_doc_cell(d, "-");
        else if (vo_mount_compression(mt, x))
            vo_doc_cell(d, "%s %s", vo_rep_num(num, sizeof num, p, VO_Q_LENGTH, t, VO_RES_LEN),
                        vo_travel_side(mt, x, sign));
        else
            vo_rep_cell(d, p, VO_Q_LENGTH, t, VO_RES_LEN);
    }
    vo_doc_row(d);
}

/* k' and the loss angle of every axis at f (Hz), about the tangent rates kt. */
static void rate_rows(vo_doc *d, const vibopt_problem *p, const vo_mount *mt, const double *kt,
                      double f, const char *what)
{
    vo_axis_rate ar[3];
    double k[3];
    char lab[128], fl[96];
    for (int x = 0; x < 3; x++) {
        vo_axis_rate_at(mt, x, kt[x], f, &ar[x]);
        k[x] = ar[x].storage;
    }
    snprintf(fl, sizeof fl, "k' at %s%.4g Hz (@K)", what, f);
    vo_rep_unitstr(lab, sizeof lab, p, fl);
    vo_doc_cell(d, "%s", lab);
    vo_rep_cells3(d, p, VO_Q_STIFFNESS, k, VO_RES_K);
    vo_doc_row(d);
    vo_doc_cell(d, "loss angle at %s%.4g Hz (deg)", what, f);
    for (int x = 0; x < 3; x++) {
        if (isnan(ar[x].angle))
            vo_doc_cell(d, "-");
        else
            vo_doc_cell(d, "%.2f", ar[x].angle * 180 / VO_PI);
    }
    vo_doc_row(d);
}

/* Three numbers %.4g in SI with their unit in the label (rotational rates, which the units:
 * block does not name). */
static void si_row(vo_doc *d, const char *label, const double v[3])
{
    vo_doc_cell(d, "%s", label);
    for (int x = 0; x < 3; x++)
        vo_doc_cell(d, "%.4g", v[x] == 0 ? 0.0 : v[x]);
    vo_doc_row(d);
}

/* The rest of the mount's model: its rotational rates (contract 10.4) and the attachment in
 * series with it (10.6), a catalogue part's included, where it has them. */
static void more_rows(vo_doc *d, const vibopt_problem *p, const vo_mount *mt)
{
    if (mt->rotational) {
        si_row(d, "rotational rate about u v w (N*m/rad)", mt->kr);
        si_row(d, "rotational damping about u v w (N*m*s/rad)", mt->cr);
    }
    if (!mt->att.present)
        return;
    char t[3][VO_DOC_CELL];
    const char *cell[3] = {t[0], t[1], t[2]};
    row3(d, p, "attachment rate (@K)", VO_Q_STIFFNESS, mt->att.k, VO_RES_K);
    row3(d, p, "attachment damping (@C)", VO_Q_DAMPING, mt->att.c, VO_RES_C);
    for (int x = 0; x < 3; x++)
        vo_rep_dyn_text(t[x], sizeof t[x], p, &mt->att.dyn[x]);
    text_row(d, "attachment dynamic form", cell);
}

/* The mount model's rows of the sheet: law, travel per side, dynamic form, rotational rates
 * and attachment, k' and loss angle at the idle firing frequency and at each spec
 * frequency. */
static void model_rows(vo_doc *d, const vibopt_problem *p, const vo_mount *mt, const double *kt)
{
    char t[3][VO_DOC_CELL];
    const char *cell[3] = {t[0], t[1], t[2]};
    for (int x = 0; x < 3; x++)
        vo_rep_law_text(t[x], sizeof t[x], p, &mt->law[x]);
    text_row(d, "law", cell);
    travel_row(d, p, mt, -1);
    travel_row(d, p, mt, 1);
    for (int x = 0; x < 3; x++)
        vo_rep_dyn_text(t[x], sizeof t[x], p, &mt->dyn[x]);
    text_row(d, "dynamic form", cell);
    more_rows(d, p, mt);
    double fi = 0, fs[VO_SPEC_MAX];
    int idle = vo_idle_firing_hz(p, &fi);
    if (idle)
        rate_rows(d, p, mt, kt, fi, "idle firing ");
    size_t nf = vo_spec_frequencies(p, fs);
    for (size_t i = 0; i < nf; i++)
        if (!idle || fs[i] != fi)
            rate_rows(d, p, mt, kt, fs[i], "");
}

/* The rows of a dynamic table D (ratio and loss factor as the model holds them: a storage
 * rate over the axis' stiffness, a loss angle as its tangent). */
static void dyn_rows(vo_doc *d, const vibopt_problem *p, const vo_dyn *D, const char *what)
{
    static const char *const h[] = {"row", "frequency (Hz)", "ratio", "loss factor", NULL};
    vo_doc_para(d, "Rows of %s:", what);
    vo_rep_head(d, p, h);
    for (size_t i = 0; i < D->nrows; i++) {
        vo_doc_cell(d, "%zu", i + 1);
        vo_doc_cell(d, "%.4g", D->rows[3 * i]);
        vo_doc_cell(d, "%.4g", D->rows[3 * i + 1]);
        vo_doc_cell(d, "%.4g", D->angle ? tan(D->rows[3 * i + 2]) : D->rows[3 * i + 2]);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

/* The entries of an amplitude list D (contract 10.2): each amplitude with its form and the
 * form's derived values, then the rows of the entries that are tables. */
static void ampl_entries(vo_doc *d, const vibopt_problem *p, const vo_dyn *D, const char *ax,
                         const char *mount)
{
    static const char *const h[] = {"entry", "amplitude (@L)", "form", NULL};
    char lo[64], hi[64];
    vo_doc_para(d, "Entries of the %s amplitude list of %s (Re g and Im g linear in "
                   "log(amplitude) between them; the modes and the rates above at %s, the "
                   "shocks at %s):", ax, mount,
                vo_show(lo, sizeof lo, p, VO_Q_LENGTH, D->a_modes, 4),
                vo_show(hi, sizeof hi, p, VO_Q_LENGTH, D->a_shock, 4));
    vo_rep_head(d, p, h);
    for (size_t e = 0; e < D->nampl; e++) {
        char form[VO_DOC_CELL];
        vo_rep_dyn_text(form, sizeof form, p, &D->entry[e]);
        vo_doc_cell(d, "%zu", e + 1);
        vo_rep_cell(d, p, VO_Q_LENGTH, D->ampl[e], 1e-6);
        vo_doc_cell(d, "%s", form);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
    for (size_t e = 0; e < D->nampl; e++) {
        char what[128];
        snprintf(what, sizeof what, "entry %zu of the %s amplitude list of %s", e + 1, ax, mount);
        if (D->entry[e].kind == VO_DYN_TABLE)
            dyn_rows(d, p, &D->entry[e], what);
    }
}

/* The knots of each table law and the rows of each dynamic table, one small table each. */
static void model_tables(vo_doc *d, const vibopt_problem *p, const vo_mount *mt)
{
    static const char *const ax[3] = {"u", "v", "w"};
    for (int x = 0; x < 3; x++) {
        const vo_law *L = &mt->law[x];
        if (L->kind != VO_LAW_TABLE)
            continue;
        static const char *const h[] = {"knot", "deflection (@L)", "force (@F)", NULL};
        vo_doc_para(d, "Knots of the %s law of %s:", ax[x], mt->name);
        vo_rep_head(d, p, h);
        for (size_t i = 0; i < L->npts; i++) {
            vo_doc_cell(d, "%zu", i + 1);
            vo_rep_cell(d, p, VO_Q_LENGTH, L->d[i], VO_RES_LEN);
            vo_rep_cell(d, p, VO_Q_FORCE, L->f[i], 1.0);
            vo_doc_row(d);
        }
        vo_doc_table_end(d);
    }
    for (int x = 0; x < 3; x++) {
        const vo_dyn *D = &mt->dyn[x];
        char what[96];
        snprintf(what, sizeof what, "the %s dynamic table of %s", ax[x], mt->name);
        if (D->kind == VO_DYN_TABLE)
            dyn_rows(d, p, D, what);
        if (D->kind == VO_DYN_AMPL)
            ampl_entries(d, p, D, ax[x], mt->name);
    }
    for (int x = 0; x < 3; x++) {
        char what[96];
        snprintf(what, sizeof what, "the %s dynamic table of %s's attachment", ax[x], mt->name);
        if (mt->att.present && mt->att.dyn[x].kind == VO_DYN_TABLE)
            dyn_rows(d, p, &mt->att.dyn[x], what);
    }
}

static void row3(vo_doc *d, const vibopt_problem *p, const char *label, vo_quantity q,
                 const double *v, double res)
{
    char lab[128];
    vo_rep_unitstr(lab, sizeof lab, p, label);
    vo_doc_cell(d, "%s", lab);
    vo_rep_cells3(d, p, q, v, res);
    vo_doc_row(d);
}

/* Travel shares of one side (sign < 0: the negative) in %, "-" where that side has no
 * limit, each named "compression" or "extension" where the mount knows which side
 * compresses (contract part three, "Travel sides"). */
static void share_row(vo_doc *d, const vibopt_problem *p, const vo_mount *mt, double sign,
                      const double *v)
{
    vo_doc_cell(d, "travel used, %s side (%%)", sign < 0 ? "-" : "+");
    for (int x = 0; x < 3; x++) {
        char num[48];
        if (isnan(v[x]))
            vo_doc_cell(d, "-");
        else if (vo_mount_compression(mt, x))
            vo_doc_cell(d, "%s %s", vo_rep_num(num, sizeof num, p, VO_Q_PERCENT, v[x], 1e-3),
                        vo_travel_side(mt, x, sign));
        else
            vo_rep_cell(d, p, VO_Q_PERCENT, v[x], 1e-3);
    }
    vo_doc_row(d);
}

static void mount_sheet(vo_rep *r, vo_doc *d, size_t m)
{
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    const vibopt_analysis *a = r->a[r->ndesigns - 1];
    const vo_mount *mt = &p->mounts[m];
    static const char *const h[] = {"item", "x / u", "y / v", "z / w", NULL};
    vo_mount_spec sp;
    vo_mount_spec_get(p, a, m, &sp);
    char id[32];
    snprintf(id, sizeof id, "mount-%zu", m + 1);
    vo_doc_heading(d, 2, id, mt->name);
    vo_doc_para(d, "%s to %s; catalogue part: %s.", p->bodies[mt->body].name,
                mt->to == VO_GROUND ? "ground" : p->bodies[mt->to].name,
                mt->part ? mt->part : "none");
    vo_doc_table_head(d, h);
    row3(d, p, "position (@L)", VO_Q_LENGTH, mt->pos, VO_RES_LEN);
    row3(d, p, "orientation a b c (@A)", VO_Q_ANGLE, mt->orient, VO_RES_ANGLE_DESIGN);
    row3(d, p, "rate u v w (@K)", VO_Q_STIFFNESS, sp.k, VO_RES_K);
    row3(d, p, mt->att.present ? "tangent rate at the operating point, the mount's own "
                                 "without its attachment (@K)"
                               : "tangent rate at the operating point (@K)",
         VO_Q_STIFFNESS, sp.kt, VO_RES_K);
    if (vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_STATIC)
        for (size_t i = 0; i < p->nloads; i++) {
            char lab[96];
            snprintf(lab, sizeof lab, "preload %s (@F)", p->loads[i].name);
            row3(d, p, lab, VO_Q_FORCE,
                 vibopt_static_get(vibopt_analysis_static(a), i)->mounts[m].force, 1.0);
        }
    row3(d, p, "peak force, every case and shock (@F)", VO_Q_FORCE, sp.peak_force, 1.0);
    share_row(d, p, mt, -1, sp.used_neg);
    share_row(d, p, mt, 1, sp.used_pos);
    model_rows(d, p, mt, sp.kt);
    vo_doc_table_end(d);
    model_tables(d, p, mt);
    for (int x = 0; x < 3; x++) {
        char file[64], cap[288];
        if (mt->dyn[x].kind == VO_DYN_NONE)
            continue;
        if (!(sp.kt[x] > 0)) {  /* k* = 0 at every f: nothing to draw, no loss angle */
            vo_doc_para(d, "Axis %c of %s has no rate (k_t = 0): no rate plot.", "uvw"[x],
                        mt->name);
            continue;
        }
        snprintf(file, sizeof file, "plot-rate-%zu-%c.svg", m + 1, "uvw"[x]);
        snprintf(cap, sizeof cap, "Mount %s, axis %c: |k*| = k_t |g(f)| (N/mm) and the loss "
                 "angle arg g(f) (deg) against frequency, k_t the tangent rate at the "
                 "operating point%s.", mt->name, "uvw"[x], mt->dyn[x].kind == VO_DYN_AMPL ?
                 "; one curve per entry of the amplitude list (the title names them)" : "");
        vo_rep_plot(r, d, vo_plot_dyn_rate, 3 * m + (size_t)x, file, cap);
    }
}

void vo_rep_mounts(vo_rep *r, vo_doc *d)
{
    vo_doc_heading(d, 1, "mounts", "Mount specification sheet");
    vo_doc_para(d, "Per mount of the %s: where it sits, its rates (as designed and the "
                "tangent of its force-deflection law at the operating point), the force it "
                "carries in each load case, the largest force over every load case and shock, "
                "its rotational rates and its attachment in series where it has them, "
                "and the largest share of each side's travel used (total deflection); then "
                "its model (contract 10.7): each axis' force-deflection law, the travel of "
                "each side, the dynamic form with its derived values (an amplitude list's "
                "entries listed below the sheet), the rotational rates and the attachment "
                "where the mount has them, and the storage rate "
                "k' = k_t Re g(f) and loss angle arg g(f) at the idle firing frequency and "
                "at the spec frequencies, k_t the tangent rate (an axis without a dynamic "
                "form: k_t (1 + i loss factor); an amplitude list at the modes' amplitude). "
                "mounts.csv holds the rates and angles in SI.",
                r->ndesigns > 1 ? "optimised design" : "design");
    double fi;
    if (!vo_idle_firing_hz(r->p[r->ndesigns - 1], &fi))
        vo_doc_para(d, "No idle firing frequency (the file has no engine block with an idle "
                       "speed): the rates are given at the spec frequencies only.");
    else
        vo_doc_para(d, "Idle firing frequency: %.4g Hz (the firing order cylinders x 2 / "
                       "strokes = %g times the idle speed %.4g rpm).", fi,
                    vo_rep_firing_order(&r->p[r->ndesigns - 1]->engine),
                    60 * r->p[r->ndesigns - 1]->engine.idle[0]);
    for (size_t m = 0; m < r->p[r->ndesigns - 1]->nmounts; m++)
        mount_sheet(r, d, m);
}
