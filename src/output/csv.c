/* output/csv.c: the CSV files of a run: shock time histories and harmonic sweeps (%.9g values). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include "output/csv.h"
#include "output/results_events.h"
#include "output/results_sensitivity.h"
#include "vibopt/analysis.h"
#include "model/problem_impl.h"
#include "model/spec.h"
#include "solve/assemble_impl.h"
#include "solve/shock_impl.h"
#include "core/fileio.h"

/* One ",value" cell; a zero of either sign is written 0 (never "-0"). */
static void cell(FILE *f, double v)
{
    fprintf(f, ",%.9g", v == 0 ? 0.0 : v);
}

/* The elastic force of every mount per local axis (N), after the deflections: -f(d) of
 * the axis' law at the total deflection (operating point + d), -k d for a linear axis
 * without an operating point; a snubber's knee shows in these columns. */
static void shock_forces(FILE *f, const vibopt_problem *p, const vibopt_shock *w,
                         const double *d)
{
    for (size_t m = 0; m < p->nmounts; m++)
        for (int a = 0; a < 3; a++)
            cell(f, -vo_shock_mount_force(w, p, m, a, d[3 * m + (size_t)a]));
}

/* Rows every dt_output from 0, then t_end unless the last row already sits on it. */
static void shock_rows(FILE *f, const vibopt_problem *p, const vibopt_shock *w, size_t idx,
                       const vibopt_shock_result *r, double *row, size_t n, size_t nout)
{
    size_t nrows = (size_t)floor(r->t_end / r->dt_output + 1e-9) + 1;
    for (size_t i = 0; i <= nrows; i++) {
        double t = i < nrows ? (double)i * r->dt_output : r->t_end;
        if (i == nrows && fabs(t - (double)(nrows - 1) * r->dt_output) < 1e-9 * r->t_end)
            break;
        vibopt_shock_response(w, idx, t, row, row + n);
        fprintf(f, "%.9g", t);
        for (size_t k = 0; k < nout; k++)
            cell(f, row[k]);
        shock_forces(f, p, w, row + n);
        fputc('\n', f);
    }
}

vibopt_status vo_csv_write_shock(const vibopt_problem *p, const vibopt_shock *w, size_t idx,
                                 const char *dir, char *err)
{
    const vibopt_shock_result *r = vibopt_shock_get(w, idx);
    size_t n = 6 * p->nbodies, nout = n + 3 * p->nmounts;
    if (!r || !r->valid || idx >= p->nshocks || vibopt_shock_response(w, idx, 0, NULL, NULL))
        return vo_set_error(err, VIBOPT_EARG, "shock: shock %zu has not been run", idx);
    w = vo_shock_of(w, idx);   /* its own operating point's forces (contract 11.1) */
    char name[VO_PATH_MAX];
    snprintf(name, sizeof name, "shock-%s.csv", p->shocks[idx].name);
    vibopt_status st = vo_mkdirs(dir, err);
    if (st != VIBOPT_OK)
        return st;
    double *row = malloc(nout * sizeof *row);
    if (!row)
        return vo_set_error(err, VIBOPT_ENOMEM, "%s/%s: out of memory", dir, name);
    vo_outfile o;
    st = vo_outfile_open(&o, dir, name, err);
    if (st == VIBOPT_OK) {
        vo_csv_time_header(o.f, p);
        shock_rows(o.f, p, w, idx, r, row, n, nout);
        st = vo_outfile_commit(&o, err);
    }
    free(row);
    return st;
}

static void harmonic_header(FILE *f, const vibopt_problem *p, const vibopt_harmonic_result *r)
{
    fputs(r->is_order ? "frequency_hz,speed_rpm" : "frequency_hz", f);   /* an order sweep's */
    for (size_t k = 0; k < 6 * p->nbodies; k++) {
        char lab[160];
        vo_dof_label(p, k, lab, sizeof lab);
        fprintf(f, ",%s.amplitude,%s.phase", lab, lab);
    }
    for (size_t m = 0; m < p->nmounts; m++) {
        const char *nm = p->mounts[m].name;
        fprintf(f, ",%s.u,%s.v,%s.w,%s.force_u,%s.force_v,%s.force_w,%s.transmissibility", nm,
                nm, nm, nm, nm, nm, nm);
        fprintf(f, ",%s.force_u.phase,%s.force_v.phase,%s.force_w.phase", nm, nm, nm);
        if (r->isolation_db && p->mounts[m].att.present)   /* contract 10.6 */
            fprintf(f, ",%s.isolation_db_u,%s.isolation_db_v,%s.isolation_db_w", nm, nm, nm);
        for (int a = 0; a < 3; a++)   /* contract 10.2: where the axis' rate is by amplitude */
            if (p->mounts[m].dyn[a].kind == VO_DYN_AMPL)
                fprintf(f, ",%s.amplitude_%c", nm, "uvw"[a]);
    }
    fputs(",transmissibility\n", f);
}

/* A ratio cell: empty when there is none (no applied force: a pure moment). */
static void ratio_cell(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, ",%.9g", v == 0 ? 0.0 : v);
    else
        fputc(',', f);
}

/* Phase (rad) of mount m's transmitted force per local axis at frequency f: the DOF
 * response rebuilt from its amplitude and phase (xr, xi: scratch of n), mapped to the
 * mount's local deflection, times the axis' complex rate as the solver takes it: k g(f)
 * (a dynamic form, an amplitude list's at the converged |d|) or k (1 + i eta), + i omega c,
 * the series pair's with an attachment. */
static void force_phase(const vibopt_problem *p, const vibopt_harmonic_result *r, size_t i,
                        size_t m, double *xr, double *xi, double ph[3])
{
    size_t n = r->n;
    for (size_t k = 0; k < n; k++) {
        xr[k] = r->amplitude[i * n + k] * cos(r->phase[i * n + k]);
        xi[k] = r->amplitude[i * n + k] * sin(r->phase[i * n + k]);
    }
    const vo_mount *mt = &p->mounts[m];
    double dr[3], di[3];
    vo_mount_local(p, mt, xr, dr);
    vo_mount_local(p, mt, xi, di);
    for (int a = 0; a < 3; a++) {
        size_t k = (i * r->nmounts + m) * 3 + (size_t)a;
        double complex z = vo_attach_axis_z_amp(mt, a, r->freq_hz[i],
                                                r->own_deflection ? r->own_deflection[k] : 0);
        double complex fl = z * (dr[a] + I * di[a]);
        ph[a] = cabs(fl) > 0 ? carg(fl) : 0.0;
    }
}

static void harmonic_rows(FILE *f, const vibopt_problem *p, const vibopt_harmonic_result *r,
                          double *xr, double *xi)
{
    size_t n = r->n, nm = r->nmounts;
    for (size_t i = 0; i < r->npoints; i++) {
        fprintf(f, "%.9g", r->freq_hz[i]);
        if (r->is_order)
            fprintf(f, ",%.9g", 60 * r->speed[i]);
        for (size_t k = 0; k < n; k++) {
            cell(f, r->amplitude[i * n + k]);
            cell(f, r->phase[i * n + k]);
        }
        for (size_t m = 0; m < nm; m++) {
            double ph[3];
            for (size_t a = 0; a < 3; a++)
                cell(f, r->deflection[(i * nm + m) * 3 + a]);
            for (size_t a = 0; a < 3; a++)
                cell(f, r->force[(i * nm + m) * 3 + a]);
            ratio_cell(f, r->transmissibility[i * nm + m]);
            force_phase(p, r, i, m, xr, xi, ph);
            for (int a = 0; a < 3; a++)
                cell(f, ph[a]);
            for (size_t a = 0; r->isolation_db && p->mounts[m].att.present && a < 3; a++)
                cell(f, r->isolation_db[(i * nm + m) * 3 + a]);
            /* the amplitude the axis' rate belongs to: its converged |d|, the mount's own
             * (contract 10.2) */
            for (size_t a = 0; r->own_deflection && a < 3; a++)
                if (p->mounts[m].dyn[a].kind == VO_DYN_AMPL)
                    cell(f, r->own_deflection[(i * nm + m) * 3 + a]);
        }
        ratio_cell(f, r->total_transmissibility[i]);
        fputc('\n', f);
    }
}

vibopt_status vo_csv_write_harmonic(const vibopt_problem *p, const vibopt_harmonic *w,
                                    size_t idx, const char *dir, char *err)
{
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, idx);
    if (!r || !r->valid || idx >= p->nharmonics)
        return vo_set_error(err, VIBOPT_EARG, "harmonic: case %zu has not been run", idx);
    char name[VO_PATH_MAX];
    snprintf(name, sizeof name, "harmonic-%s.csv", p->harmonics[idx].name);
    vibopt_status st = vo_mkdirs(dir, err);
    if (st != VIBOPT_OK)
        return st;
    double *x = malloc(2 * (r->n ? r->n : 1) * sizeof *x);
    if (!x)
        return vo_set_error(err, VIBOPT_ENOMEM, "%s/%s: out of memory", dir, name);
    vo_outfile o;
    st = vo_outfile_open(&o, dir, name, err);
    if (st == VIBOPT_OK) {
        harmonic_header(o.f, p, r);
        harmonic_rows(o.f, p, r, x, x + r->n);
        st = vo_outfile_commit(&o, err);
    }
    free(x);
    return st;
}

/* ---- the mount specification sheet (mounts.csv; the report's table reads it too) ---- */

/* Side shares of a signed deflection d on axis x into the running maxima. */
static void note_sides(const vo_mount *mt, int x, double d, vo_mount_spec *sp)
{
    int has = 0;
    double u = vo_travel_used(&mt->limits, x, d, &has);
    if (!mt->has_travel || !has)
        return;
    if (d >= 0)
        sp->used_pos[x] = fmax(sp->used_pos[x], u);
    else
        sp->used_neg[x] = fmax(sp->used_neg[x], -u);
}

void vo_mount_spec_get(const vibopt_problem *p, const vibopt_analysis *a, size_t m,
                       vo_mount_spec *sp)
{
    const vibopt_shock *w = vibopt_analysis_shock(a);
    const vibopt_problem *lp = vo_shock_law_problem(w, p);
    const vo_mount *mt = &p->mounts[m], *lm = &lp->mounts[m];
    const double *dop = vo_shock_operating_deflection(w, m);
    const vibopt_static *st = (vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_STATIC)
                                  ? vibopt_analysis_static(a) : NULL;
    int shocks = (vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_SHOCK) != 0;
    for (int x = 0; x < 3; x++) {
        sp->k[x] = lm->k[x];
        double dm;   /* the mount's own share of the deflection (an attachment's pair) */
        vo_attach_force(lm, x, dop[x], NULL, &dm);
        vo_law_force(&lm->law[x], lm->k[x], dm, &sp->kt[x]);
        sp->peak_force[x] = 0;
        /* a side without a limit has no share (NAN: an empty cell, "-") */
        sp->used_pos[x] = mt->has_travel && mt->limits.hi[x] > 0 ? 0 : NAN;
        sp->used_neg[x] = mt->has_travel && mt->limits.lo[x] < 0 ? 0 : NAN;
        for (size_t i = 0; st && i < p->nloads; i++) {
            const vibopt_static_mount *sm = &vibopt_static_get(st, i)->mounts[m];
            sp->peak_force[x] = fmax(sp->peak_force[x], fabs(sm->force[x]));
            note_sides(mt, x, sm->deflection[x], sp);
        }
        for (size_t i = 0; shocks && i < p->nshocks; i++) {
            const vibopt_shock_result *r = vibopt_shock_get(w, i);
            if (!r || !r->valid)
                continue;
            const vibopt_shock_mount_peak *mp = &r->mounts[m];
            sp->peak_force[x] = fmax(sp->peak_force[x], mp->peak_force[x]);
            note_sides(mt, x, mp->total_max[x], sp);
            note_sides(mt, x, mp->total_min[x], sp);
        }
    }
}

/* The mount model's columns (contract 10.7): per side the travel limit and the snubber
 * gap, then the storage rate and loss angle at each spec frequency. */
static void spec_header(FILE *f, const vibopt_problem *p)
{
    static const char *const ax = "uvw", *const side[2] = {"neg", "pos"};
    double fs[VO_SPEC_MAX];
    size_t nf = vo_spec_frequencies(p, fs);
    for (int s = 0; s < 2; s++)
        for (int x = 0; x < 3; x++)
            fprintf(f, ",travel_%s_%c [m]", side[s], ax[x]);
    for (int s = 0; s < 2; s++)
        for (int x = 0; x < 3; x++)
            fprintf(f, ",gap_%s_%c [m]", side[s], ax[x]);
    for (size_t i = 0; i < nf; i++) {
        for (int x = 0; x < 3; x++)
            fprintf(f, ",storage_rate_%c_%.6gHz [N/m]", ax[x], fs[i]);
        for (int x = 0; x < 3; x++)
            fprintf(f, ",loss_angle_%c_%.6gHz [rad]", ax[x], fs[i]);
    }
}

/* One mount's cells of spec_header: an empty cell where a side has no limit or an axis no
 * snubber; the rates about the tangent rates kt (N/m) at the operating point. */
static void spec_row(FILE *f, const vibopt_problem *p, const vo_mount *mt, const double *kt)
{
    double fs[VO_SPEC_MAX];
    size_t nf = vo_spec_frequencies(p, fs);
    for (int x = 0; x < 3; x++)
        ratio_cell(f, mt->has_travel && mt->limits.lo[x] < 0 ? mt->limits.lo[x] : NAN);
    for (int x = 0; x < 3; x++)
        ratio_cell(f, mt->has_travel && mt->limits.hi[x] > 0 ? mt->limits.hi[x] : NAN);
    for (int x = 0; x < 3; x++)
        ratio_cell(f, mt->law[x].kind == VO_LAW_SNUBBER ? mt->law[x].gap_lo : NAN);
    for (int x = 0; x < 3; x++)
        ratio_cell(f, mt->law[x].kind == VO_LAW_SNUBBER ? mt->law[x].gap_hi : NAN);
    for (size_t i = 0; i < nf; i++) {
        vo_axis_rate r[3];
        for (int x = 0; x < 3; x++)
            vo_axis_rate_at(mt, x, kt[x], fs[i], &r[x]);
        for (int x = 0; x < 3; x++)
            cell(f, r[x].storage);
        for (int x = 0; x < 3; x++)
            ratio_cell(f, r[x].angle);
    }
}

static void mounts_header(FILE *f, const vibopt_problem *p)
{
    static const char *const ax = "uvw";
    fputs("mount,body,to,x [m],y [m],z [m],a [rad],b [rad],c [rad]", f);
    for (int x = 0; x < 3; x++)
        fprintf(f, ",k_%c [N/m]", ax[x]);
    for (int x = 0; x < 3; x++)
        fprintf(f, ",tangent_%c [N/m]", ax[x]);
    for (size_t i = 0; i < p->nloads; i++)
        for (int x = 0; x < 3; x++)
            fprintf(f, ",%s.preload_%c [N]", p->loads[i].name, ax[x]);
    for (int x = 0; x < 3; x++)
        fprintf(f, ",peak_force_%c [N]", ax[x]);
    spec_header(f, p);
    /* the sides by the deflection's sign, and which one compresses (contract part three) */
    for (int x = 0; x < 3; x++)
        fprintf(f, ",travel_used_neg_%c [1]", ax[x]);
    for (int x = 0; x < 3; x++)
        fprintf(f, ",travel_used_pos_%c [1]", ax[x]);
    for (int x = 0; x < 3; x++)
        fprintf(f, ",compression_%c", ax[x]);
    fputs(",part\n", f);
}

static void mounts_row(FILE *f, const vibopt_problem *p, const vibopt_analysis *a, size_t m)
{
    const vo_mount *mt = &p->mounts[m];
    vo_mount_spec sp;
    vo_mount_spec_get(p, a, m, &sp);
    const vibopt_static *st = (vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_STATIC)
                                  ? vibopt_analysis_static(a) : NULL;
    fprintf(f, "%s,%s,%s", mt->name, p->bodies[mt->body].name,
            mt->to == VO_GROUND ? "ground" : p->bodies[mt->to].name);
    for (int x = 0; x < 3; x++)
        cell(f, mt->pos[x]);
    for (int x = 0; x < 3; x++)
        cell(f, mt->orient[x]);
    for (int x = 0; x < 3; x++)
        cell(f, sp.k[x]);
    for (int x = 0; x < 3; x++)
        cell(f, sp.kt[x]);
    for (size_t i = 0; i < p->nloads; i++)
        for (int x = 0; x < 3; x++) {
            if (st)
                cell(f, vibopt_static_get(st, i)->mounts[m].force[x]);
            else
                fputc(',', f);
        }
    for (int x = 0; x < 3; x++)
        cell(f, sp.peak_force[x]);
    spec_row(f, p, mt, sp.kt);
    for (int x = 0; x < 3; x++)
        ratio_cell(f, sp.used_neg[x]);
    for (int x = 0; x < 3; x++)
        ratio_cell(f, sp.used_pos[x]);
    for (int x = 0; x < 3; x++) {
        int c = vo_mount_compression(mt, x);
        fprintf(f, ",%s", c < 0 ? "negative" : c > 0 ? "positive" : "");
    }
    fprintf(f, ",%s\n", mt->part ? mt->part : "");
}

vibopt_status vo_csv_write_mounts(const vibopt_problem *p, const vibopt_analysis *a,
                                  const char *dir, char *err)
{
    vibopt_status st = vo_mkdirs(dir, err);
    if (st != VIBOPT_OK)
        return st;
    vo_outfile o;
    if ((st = vo_outfile_open(&o, dir, "mounts.csv", err)) != VIBOPT_OK)
        return st;
    mounts_header(o.f, p);
    for (size_t m = 0; m < p->nmounts; m++)
        mounts_row(o.f, p, a, m);
    return vo_outfile_commit(&o, err);
}

vibopt_status vo_csv_write(const vibopt_run *run, const char *dir, char *err)
{
    const vibopt_problem *p = run->final_design;
    const vibopt_analysis *a = run->final;
    vibopt_status st;
    for (size_t i = 0; i < p->nshocks; i++)
        if ((st = vo_csv_write_shock(p, vibopt_analysis_shock(a), i, dir, err)) != VIBOPT_OK)
            return st;
    for (size_t i = 0; i < p->nharmonics; i++)
        if ((st = vo_csv_write_harmonic(p, vibopt_analysis_harmonic(a), i, dir, err)) !=
            VIBOPT_OK)
            return st;
    if ((st = vo_csv_write_events(p, a, dir, err)) != VIBOPT_OK)
        return st;
    if (run->sensitivity &&
        (st = vo_csv_write_sensitivity(run->sensitivity, dir, err)) != VIBOPT_OK)
        return st;
    if (run->doe && (st = vo_csv_write_doe(run->problem, run->doe, dir, err)) != VIBOPT_OK)
        return st;
    return vo_csv_write_mounts(p, a, dir, err);
}
