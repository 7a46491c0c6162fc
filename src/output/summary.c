/* summary.c: the command's readable summary, laid out like the handbook's VIBRATIO tables. */
#include <math.h>
#include <string.h>
#include "vibopt/summary.h"
#include "output/summary.h"
#include "solve/analysis_impl.h"

/* Rounded to the printed precision, a tiny negative prints as "-0": show it as 0. */
static double z(double v, double unit) { return fabs(v) < 0.5 * unit ? 0.0 : v; }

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

static void modes_table(const vibopt_problem *p, const vibopt_modes *r, FILE *out)
{
    size_t n = r->n;
    char head[256];
    int width = 36;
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
        fprintf(out, "  %5.1f%%%s\n", 100 * r->decoupling[m],
                r->cluster[m] != m || (m + 1 < n && r->cluster[m + 1] == m) ? "  (degenerate)"
                                                                             : "");
    }
    if (r->any_degenerate)
        fprintf(out, "Note: modes marked degenerate share a frequency; their shapes are one "
                     "choice of basis, aligned with the DOF axes.\n");
}

static void ked_table(const vibopt_problem *p, const vibopt_modes *r, FILE *out)
{
    size_t n = r->n;
    char lab[160];
    fprintf(out, "\nKinetic energy distribution (%% of each mode's energy per DOF)\n%-14s", "DOF");
    for (size_t m = 0; m < n; m++)
        fprintf(out, " %7.2fHz", r->freq_hz[m]);
    fputc('\n', out);
    for (size_t k = 0; k < n; k++) {
        dof_name(p, k, lab, sizeof lab);
        fprintf(out, "%-14s", lab);
        for (size_t m = 0; m < n; m++)
            fprintf(out, " %9.1f", z(100 * r->ked[m * n + k], 0.1));
        fputc('\n', out);
    }
}

static void cos_lines(const vibopt_problem *p, const vibopt_analysis *a, FILE *out)
{
    fprintf(out, "\nCentre of stiffness\n");
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_cos *c = vibopt_analysis_cos(a, b);
        if (!c->ok) {
            fprintf(out, "  %s: undefined (singular translational stiffness)\n", p->bodies[b].name);
            continue;
        }
        fprintf(out, "  %s: [%.1f, %.1f, %.1f] mm, %.1f mm from the COG\n", p->bodies[b].name,
                1e3 * c->position[0], 1e3 * c->position[1], 1e3 * c->position[2],
                1e3 * c->distance);
    }
}

/* The torque roll axis (problem-format 7.3), with an engine block only. */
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
            t->roll_mode + 1, t->roll_mode_frequency_hz, 100 * t->torque_decoupling,
            vo_show(rma, sizeof rma, p, VO_Q_ANGLE, t->roll_mode_angle, 3),
            vo_show(off, sizeof off, p, VO_Q_LENGTH, t->axis_offset, 3));
}

static void static_case(const vibopt_problem *p, const vibopt_static_case *c, size_t i, FILE *out)
{
    fprintf(out, "\nStatic deflection: %s\n", p->loads[i].name);
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_static_body *r = &c->bodies[b];
        fprintf(out, "  %s: x y z = %.3f %.3f %.3f mm, alpha beta gamma = %.5f %.5f %.5f rad, "
                     "tilt %.5f rad\n",
                p->bodies[b].name, z(1e3 * r->translation[0], 1e-3),
                z(1e3 * r->translation[1], 1e-3), z(1e3 * r->translation[2], 1e-3),
                z(r->rotation[0], 1e-5), z(r->rotation[1], 1e-5), z(r->rotation[2], 1e-5),
                r->tilt);
        if (r->has_center_of_rotation)
            fprintf(out, "  %*s  centre of rotation xc yc zc = %.1f %.1f %.1f mm\n",
                    (int)strlen(p->bodies[b].name), "", 1e3 * r->center_of_rotation[0],
                    1e3 * r->center_of_rotation[1], 1e3 * r->center_of_rotation[2]);
    }
    fprintf(out, "  %-16s %26s %27s %24s\n", "Mount", "Position x y z (mm)",
            "Deflection u v w (mm)", "Force u v w (N)");
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        const vibopt_static_mount *d = &c->mounts[m];
        fprintf(out, "  %-16.16s %8.1f %8.1f %8.1f  %8.3f %8.3f %8.3f  %7.0f %7.0f %7.0f\n",
                mt->name, 1e3 * mt->pos[0], 1e3 * mt->pos[1], 1e3 * mt->pos[2],
                z(1e3 * d->deflection[0], 1e-3), z(1e3 * d->deflection[1], 1e-3),
                z(1e3 * d->deflection[2], 1e-3), z(d->force[0], 1), z(d->force[1], 1),
                z(d->force[2], 1));
    }
}

/* ---- dynamics ------------------------------------------------------------------------ */

void vo_summary_shock(FILE *out, const vibopt_problem *p, const vibopt_shock *w, size_t idx)
{
    const vibopt_shock_result *r = vibopt_shock_result_get(w, idx);
    if (!out || !r || !r->valid)
        return;
    fprintf(out, "shock %s (t_end %.4g s):\n", p->shocks[idx].name, r->t_end);
    for (size_t m = 0; m < r->nmounts; m++) {
        const vibopt_shock_mount_peak *mp = &r->mounts[m];
        fprintf(out, "  %-16s peak u v w = %7.3f %7.3f %7.3f mm", p->mounts[m].name,
                1e3 * mp->peak_deflection[0], 1e3 * mp->peak_deflection[1],
                1e3 * mp->peak_deflection[2]);
        if (mp->has_travel) {
            fputs("  travel used", out);
            for (int a = 0; a < 3; a++) {
                if (mp->utilisation[a] >= 0)
                    fprintf(out, " %5.1f%%", 100 * mp->utilisation[a]);
                else
                    fputs("     -", out);
            }
            double u = fmax(mp->utilisation[0], fmax(mp->utilisation[1], mp->utilisation[2]));
            if (u > 1)
                fputs("  EXCEEDS TRAVEL", out);
        }
        fputc('\n', out);
    }
    for (size_t b = 0; b < r->nbodies; b++) {
        const vibopt_shock_body_peak *bp = &r->bodies[b];
        fprintf(out, "  %-16s peak x y z = %7.3f %7.3f %7.3f mm, rx ry rz = %.3g %.3g %.3g deg\n",
                p->bodies[b].name, 1e3 * bp->peak_translation[0], 1e3 * bp->peak_translation[1],
                1e3 * bp->peak_translation[2], bp->peak_rotation[0] * 180 / VO_PI,
                bp->peak_rotation[1] * 180 / VO_PI, bp->peak_rotation[2] * 180 / VO_PI);
    }
}

void vo_summary_harmonic(FILE *out, const vibopt_problem *p, const vibopt_harmonic *w,
                         size_t idx)
{
    const vibopt_harmonic_result *r = vibopt_harmonic_result_get(w, idx);
    if (!out || !r || !r->valid)
        return;
    const vo_harmonic *h = &p->harmonics[idx];
    fprintf(out, "harmonic %s (%.4g-%.4g Hz, %zu points):\n", h->name, h->range[0], h->range[1],
            r->npoints);
    for (size_t k = 0; k < r->n; k++) {
        char lab[160];
        vo_dof_label(p, k, lab, sizeof lab);
        double scale = k % 6 < 3 ? 1e3 : 180 / VO_PI;
        fprintf(out, "  %-20s peak %9.4g %s at %7.3f Hz\n", lab, scale * r->peaks[k].amplitude,
                k % 6 < 3 ? "mm " : "deg", r->peaks[k].frequency_hz);
    }
    for (size_t m = 0; m < r->nmounts; m++) {
        const vibopt_harmonic_mount_peak *mp = &r->mounts[m];
        fprintf(out, "  %-16s peak u v w = %.4g %.4g %.4g mm, force %.4g %.4g %.4g N\n",
                p->mounts[m].name, 1e3 * mp->peak_deflection[0], 1e3 * mp->peak_deflection[1],
                1e3 * mp->peak_deflection[2], mp->peak_force[0], mp->peak_force[1],
                mp->peak_force[2]);
    }
    if (isfinite(r->peak_transmissibility))
        fprintf(out, "  peak transmissibility %.4g at %.3f Hz\n", r->peak_transmissibility,
                r->frequency_of_peak_transmissibility);
}

/* ---- the whole run -------------------------------------------------------------------- */

void vibopt_summary_fprint(const vibopt_run *run, FILE *out)
{
    const vibopt_problem *p = run->final_design;
    const vibopt_analysis *a = run->final;
    fprintf(out, "vibopt %s: %s (%s)%s\n", vibopt_version(), p->name, p->file,
            run->initial ? " - optimised design" : "");
    modes_table(p, vibopt_analysis_modes(a), out);
    ked_table(p, vibopt_analysis_modes(a), out);
    cos_lines(p, a, out);
    tra_lines(p, a, out);
    for (size_t i = 0; i < p->nloads; i++)
        static_case(p, vibopt_static_case_get(vibopt_analysis_static(a), i), i, out);
    for (size_t i = 0; i < p->nshocks; i++) {
        fputc('\n', out);
        vo_summary_shock(out, p, vibopt_analysis_shock(a), i);
    }
    for (size_t i = 0; i < p->nharmonics; i++) {
        fputc('\n', out);
        vo_summary_harmonic(out, p, vibopt_analysis_harmonic(a), i);
    }
    if (run->opt) {
        fputc('\n', out);
        vibopt_optimize_summary(out, run->problem, (const vibopt_optimize_result *)run->opt);
    }
}

void vibopt_problem_describe(const vibopt_problem *p, FILE *out)
{
    fprintf(out, "%s: %s: ok: %zu bodies, %zu mounts, %zu load cases, %zu shocks, %zu harmonics%s\n",
            p->file, p->name, p->nbodies, p->nmounts, p->nloads, p->nshocks, p->nharmonics,
            p->design.present ? ", design section" : "");
}
