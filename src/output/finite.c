/* output/finite.c: one finiteness check of every computed output before any file is written
 * (issue 21 item 4): finite inputs whose products overflow give an error naming the
 * analysis, never nan or inf in the console, results.json (null) or a CSV. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "output/finite.h"
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/optimize.h"
#include "vibopt/robust.h"
#include "vibopt/shock.h"
#include "vibopt/static.h"
#include "vibopt/tra.h"
#include "model/problem_impl.h"
#include "solve/shock_impl.h"

/* The walk: which design (with an optimisation: "design as given: "), where the message goes. */
typedef struct fcheck {
    const char *design;
    char *err;
    size_t len;
    vibopt_status st;   /* VIBOPT_ENUMERIC, or VIBOPT_ENOMEM */
} fcheck;

static int fail(fcheck *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* "DESIGN" + the formatted text + " is not finite"; returns 1. */
static int fail(fcheck *c, const char *fmt, ...)
{
    int n = snprintf(c->err, c->len, "%s", c->design);
    size_t at = n > 0 && (size_t)n < c->len ? (size_t)n : 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err + at, c->len - at, fmt, ap);
    va_end(ap);
    return 1;
}

/* The index of the first entry of x[0..n) that is not finite, n when all are. */
static size_t first_bad(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return i;
    return n;
}

static const char AXES[] = "uvw";

/* ---- statics, modes, centres of stiffness, TRA ---------------------------------------- */

static int check_static_case(fcheck *c, const vibopt_problem *p, const vibopt_static_case *s,
                             const char *name)
{
    char lab[160];
    size_t n = 6 * p->nbodies, k;
    if ((k = first_bad(s->q, n)) < n || (k = first_bad(s->f, n)) < n) {
        vo_dof_label(p, k, lab, sizeof lab);
        return fail(c, "load case '%s': the load or deflection of %s is not finite", name, lab);
    }
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_static_body *r = &s->bodies[b];
        if (!isfinite(r->tilt) ||
            (r->has_center_of_rotation && first_bad(r->center_of_rotation, 3) < 3))
            return fail(c, "load case '%s': the tilt or centre of rotation of body %s is not "
                        "finite", name, p->bodies[b].name);
    }
    for (size_t m = 0; m < p->nmounts; m++) {
        const vibopt_static_mount *r = &s->mounts[m];
        for (int a = 0; a < 3; a++)
            /* travel_used is NaN on a side without a limit (results.json's null) */
            if (!isfinite(r->deflection[a]) || !isfinite(r->force[a]) ||
                !isfinite(r->tangent_stiffness[a]) || isinf(r->travel_used[a]))
                return fail(c, "load case '%s': mount %s's deflection, force or rate along %c "
                            "is not finite", name, p->mounts[m].name, AXES[a]);
    }
    return 0;
}

static int check_statics(fcheck *c, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_static *w = vibopt_analysis_static(a);
    if (!w || !(vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_STATIC))
        return 0;
    for (size_t i = 0; i < p->nloads; i++) {
        const vibopt_static_case *s = vibopt_static_get(w, i);
        if (s && check_static_case(c, p, s, p->loads[i].name))
            return 1;
    }
    return 0;
}

static int check_modes(fcheck *c, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_modes *r = vibopt_analysis_modes(a);
    if (!r || !(vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_MODES) || r->valid < 1)
        return 0;
    size_t n = r->n;
    for (size_t m = 0; m < n; m++) {
        const double *col[3] = {r->phi + m * n, r->valid >= 2 ? r->shape + m * n : NULL,
                                r->valid >= 2 ? r->ked + m * n : NULL};
        if (!isfinite(r->omega2[m]) || !isfinite(r->freq_hz[m]) ||
            (r->dynamic && !isfinite(r->static_rate_hz[m])))
            return fail(c, "modes: the frequency of mode %zu is not finite", m + 1);
        for (int k = 0; k < 3; k++)
            if (col[k] && first_bad(col[k], n) < n)
                return fail(c, "modes: the %s of mode %zu is not finite",
                            k == 0 ? "shape (phi)" : k == 1 ? "shape" : "kinetic energy",
                            m + 1);
        if (r->valid >= 2 && !isfinite(r->decoupling[m]))
            return fail(c, "modes: the decoupling of mode %zu is not finite", m + 1);
    }
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_stiffness_centre *s = vibopt_analysis_stiffness_centre(a, b);
        /* a singular body's centre is NaN by design (results.json notes it) */
        if (s && s->ok && (first_bad(s->position, 3) < 3 || !isfinite(s->distance)))
            return fail(c, "centre of stiffness of body %s: the position is not finite",
                        p->bodies[b].name);
    }
    return 0;
}

static int check_tra(fcheck *c, const vibopt_analysis *a)
{
    const vibopt_tra *t = vibopt_analysis_tra(a);
    if (!t || !(vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_MODES))
        return 0;
    const double v[] = {t->direction[0], t->direction[1], t->direction[2], t->angle_to_crank,
                        t->roll_mode_frequency_hz, t->torque_decoupling, t->mode_axis[0],
                        t->mode_axis[1], t->mode_axis[2], t->roll_mode_angle, t->axis_offset,
                        t->axis_point[0], t->axis_point[1], t->axis_point[2]};
    if (first_bad(v, sizeof v / sizeof v[0]) < sizeof v / sizeof v[0])
        return fail(c, "torque roll axis: a value is not finite");
    return 0;
}

/* ---- shocks and harmonics ---------------------------------------------------------------- */

static int check_shock(fcheck *c, const vibopt_problem *p, const vibopt_shock_result *r,
                       const char *name)
{
    if (!r || !r->valid)
        return 0;
    /* NaN: not available (no axis with travel); only an infinity is wrong */
    if (isinf(r->max_utilisation) || isinf(r->max_travel_used))
        return fail(c, "shock '%s': the travel use is not finite", name);
    for (size_t m = 0; m < r->nmounts; m++) {
        const vibopt_shock_mount_peak *k = &r->mounts[m];
        for (int a = 0; a < 3; a++) {
            const vo_mount *mt = &p->mounts[m];
            /* utilisation is NaN (not available) only on an axis without travel, the travel
             * used only where the axis has no limit */
            double u = mt->has_travel && mt->travel[a] > 0 ? k->utilisation[a] : 0;
            double used = isnan(k->peak_travel_used[a]) ? 0 : k->peak_travel_used[a];
            const double v[] = {k->peak_deflection[a], k->time_of_peak[a], k->max_deflection[a],
                                k->time_of_max[a], k->min_deflection[a], k->time_of_min[a],
                                u, used, k->peak_force[a], k->total_max[a], k->total_min[a]};
            if (first_bad(v, sizeof v / sizeof v[0]) < sizeof v / sizeof v[0])
                return fail(c, "shock '%s': mount %s's peak deflection or force along %c is "
                            "not finite", name, p->mounts[m].name, AXES[a]);
        }
    }
    for (size_t b = 0; b < r->nbodies; b++) {
        const vibopt_shock_body_peak *k = &r->bodies[b];
        if (first_bad(k->peak_translation, 3) < 3 || first_bad(k->peak_rotation, 3) < 3 ||
            first_bad(k->time_of_translation, 3) < 3 || first_bad(k->time_of_rotation, 3) < 3)
            return fail(c, "shock '%s': the peak motion of body %s is not finite", name,
                        p->bodies[b].name);
    }
    return 0;
}

/* The time history shock-NAME.csv holds (output/csv.c): every DOF and mount deflection and
 * force at each output step and at t_end. */
static int check_shock_history(fcheck *c, const vibopt_problem *p, const vibopt_shock *w,
                               size_t idx, const vibopt_shock_result *r)
{
    size_t n = 6 * p->nbodies, nout = n + 3 * p->nmounts;
    if (!(r->dt_output > 0) || !isfinite(r->t_end) || vibopt_shock_response(w, idx, 0, NULL, NULL))
        return 0;   /* the writer refuses such a shock itself */
    w = vo_shock_of(w, idx);   /* its own operating point's forces (contract 11.1) */
    double *row = malloc(nout * sizeof *row);
    if (!row) {
        c->st = VIBOPT_ENOMEM;
        return fail(c, "shock '%s': out of memory", p->shocks[idx].name);
    }
    size_t nrows = (size_t)floor(r->t_end / r->dt_output + 1e-9) + 1, bad = nout;
    double t = 0;
    for (size_t i = 0; i <= nrows && bad == nout; i++) {
        t = i < nrows ? (double)i * r->dt_output : r->t_end;
        vibopt_shock_response(w, idx, t, row, row + n);
        bad = first_bad(row, nout);
        for (size_t k = 0; bad == nout && k < 3 * p->nmounts; k++)
            if (!isfinite(vo_shock_mount_force(w, p, k / 3, (int)(k % 3), row[n + k])))
                bad = n + k;
    }
    free(row);
    if (bad == nout)
        return 0;
    if (bad < n) {
        char lab[160];
        vo_dof_label(p, bad, lab, sizeof lab);
        return fail(c, "shock '%s': the motion of %s is not finite at %.6g s", p->shocks[idx].name,
                    lab, t);
    }
    return fail(c, "shock '%s': mount %s's deflection or force along %c is not finite at %.6g s",
                p->shocks[idx].name, p->mounts[(bad - n) / 3].name, AXES[(bad - n) % 3], t);
}

/* The excitation keys of harmonic h, for the message: "force, crank_torque". */
static const char *excitation(const vo_harmonic *h, char *buf, size_t len)
{
    int n = snprintf(buf, len, "%s", h->kind == VO_HARM_UNBALANCE ? "unbalance" : "");
    if (h->kind == VO_HARM_FORCE) {
        int f = h->force[0] != 0 || h->force[1] != 0 || h->force[2] != 0;
        int m = h->moment[0] != 0 || h->moment[1] != 0 || h->moment[2] != 0;
        n = snprintf(buf, len, "%s%s%s", f ? "force" : "", f && m ? ", " : "", m ? "moment" : "");
    }
    if (h->ncrank && n >= 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n, "%scrank_torque", n > 0 ? ", " : "");
    return buf;
}

/* Point i of sweep r: a value that is not finite, named into what (NULL when all are). A
 * transmissibility is NaN where no force is applied (a pure moment): allowed there only. */
static const char *harmonic_point_bad(const vibopt_harmonic_result *r, size_t i, size_t *mount,
                                      size_t *dof)
{
    size_t n = r->n, nm = r->nmounts, k;
    *mount = *dof = (size_t)-1;
    if (!isfinite(r->freq_hz[i]) || !isfinite(r->applied[i]) ||
        (r->speed && !isfinite(r->speed[i])))
        return "the frequency or applied force";
    if ((k = first_bad(r->amplitude + i * n, n)) < n || (k = first_bad(r->phase + i * n, n)) < n) {
        *dof = k;
        return "amplitude or phase";
    }
    if ((k = first_bad(r->deflection + i * 3 * nm, 3 * nm)) < 3 * nm ||
        (k = first_bad(r->force + i * 3 * nm, 3 * nm)) < 3 * nm) {
        *mount = k / 3;
        return "deflection or force";
    }
    int none = !(r->applied[i] > 0);
    for (size_t m = 0; m < nm; m++)
        if (!isfinite(r->transmissibility[i * nm + m]) &&
            !(none && isnan(r->transmissibility[i * nm + m]))) {
            *mount = m;
            return "transmissibility";
        }
    if (!isfinite(r->total_transmissibility[i]) && !(none && isnan(r->total_transmissibility[i])))
        return "total transmissibility";
    return NULL;
}

static int check_harmonic_peaks(fcheck *c, const vibopt_problem *p,
                                const vibopt_harmonic_result *r, const char *name,
                                const char *exc)
{
    for (size_t k = 0; k < r->n; k++)
        if (!isfinite(r->peaks[k].amplitude) || !isfinite(r->peaks[k].frequency_hz))
            return fail(c, "harmonic '%s': a peak amplitude is not finite (excitation: %s)",
                        name, exc);
    for (size_t m = 0; m < r->nmounts; m++) {
        const vibopt_harmonic_mount_peak *k = &r->mounts[m];
        int bad = first_bad(k->peak_deflection, 3) < 3 || first_bad(k->peak_force, 3) < 3 ||
                  first_bad(k->frequency_of_peak, 3) < 3 || first_bad(k->frequency_of_force, 3) < 3 ||
                  isinf(k->peak_transmissibility);
        if (bad)
            return fail(c, "harmonic '%s': mount %s's peak is not finite (excitation: %s)", name,
                        p->mounts[m].name, exc);
    }
    if (isinf(r->peak_transmissibility))
        return fail(c, "harmonic '%s': the peak transmissibility is not finite (excitation: %s)",
                    name, exc);
    return 0;
}

static int check_harmonic(fcheck *c, const vibopt_problem *p, const vibopt_harmonic_result *r,
                          const vo_harmonic *h)
{
    if (!r || !r->valid)
        return 0;
    char exc[64];
    excitation(h, exc, sizeof exc);
    for (size_t i = 0; i < r->npoints; i++) {
        size_t m, d;
        const char *what = harmonic_point_bad(r, i, &m, &d);
        if (!what)
            continue;
        char lab[160];
        if (d != (size_t)-1) {
            vo_dof_label(p, d, lab, sizeof lab);
            return fail(c, "harmonic '%s': %s's %s is not finite at %.6g Hz (excitation: %s)",
                        h->name, lab, what, r->freq_hz[i], exc);
        }
        if (m != (size_t)-1)
            return fail(c, "harmonic '%s': mount %s's %s is not finite at %.6g Hz (excitation: "
                        "%s)", h->name, p->mounts[m].name, what, r->freq_hz[i], exc);
        return fail(c, "harmonic '%s': %s is not finite at %.6g Hz (excitation: %s)", h->name,
                    what, r->freq_hz[i], exc);
    }
    for (size_t k = 0; k < r->nnatural; k++)
        if (!isfinite(r->natural_hz[k]))
            return fail(c, "harmonic '%s': a natural frequency is not finite", h->name);
    return check_harmonic_peaks(c, p, r, h->name, exc);
}

static int check_dynamics(fcheck *c, const vibopt_problem *p, const vibopt_analysis *a)
{
    unsigned valid = vibopt_analysis_valid(a);
    const vibopt_shock *sw = vibopt_analysis_shock(a);
    const vibopt_harmonic *hw = vibopt_analysis_harmonic(a);
    for (size_t i = 0; sw && (valid & VIBOPT_ANALYSIS_SHOCK) && i < p->nshocks; i++)
        if (check_shock(c, p, vibopt_shock_get(sw, i), p->shocks[i].name) ||
            (vibopt_shock_get(sw, i)->valid &&
             check_shock_history(c, p, sw, i, vibopt_shock_get(sw, i))))
            return 1;
    for (size_t i = 0; hw && (valid & VIBOPT_ANALYSIS_HARMONIC) && i < p->nharmonics; i++)
        if (check_harmonic(c, p, vibopt_harmonic_get(hw, i), &p->harmonics[i]))
            return 1;
    return 0;
}

static int check_analysis(fcheck *c, const vibopt_problem *p, const vibopt_analysis *a)
{
    if (!a || !p)
        return 0;
    return check_statics(c, p, a) || check_modes(c, p, a) || check_tra(c, a) ||
           check_dynamics(c, p, a);
}

/* ---- the optimiser and the Monte Carlo ----------------------------------------------------- */

static int check_stage(fcheck *c, const vibopt_optimize_result *r, const vibopt_opt_stage *s,
                       const char *stage)
{
    if (!isfinite(s->objective) || !isfinite(s->max_violation))
        return fail(c, "optimisation: the %s design's objective is not finite", stage);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        if (r->enabled[t] && !isfinite(s->terms[t]))
            return fail(c, "optimisation: the %s design's term %s is not finite", stage,
                        vibopt_term_name(t));
    for (size_t k = 0; k < s->nchecks; k++)
        if (!isfinite(s->checks[k].value) || !isfinite(s->checks[k].limit))
            return fail(c, "optimisation: the %s design's constraint %s %s%s%s is not finite",
                        stage, s->checks[k].name, s->checks[k].bound,
                        s->checks[k].subject ? " of " : "",
                        s->checks[k].subject ? s->checks[k].subject : "");
    return 0;
}

static int check_optimisation(fcheck *c, const vibopt_optimize_result *r)
{
    if (!r || !r->valid)
        return 0;
    if (check_stage(c, r, &r->initial, "initial") || check_stage(c, r, &r->final, "final") ||
        (r->has_catalogue && check_stage(c, r, &r->continuous, "continuous")))
        return 1;
    for (size_t i = 0; i < r->nvars; i++) {
        const vibopt_opt_variable *v = &r->vars[i];
        const double x[] = {v->initial, v->final, v->min, v->max, v->continuous};
        if (first_bad(x, 5) < 5)
            return fail(c, "optimisation: variable %s is not finite", v->name);
    }
    for (size_t i = 0; i < r->nhistory; i++)
        if (!isfinite(r->history[i].objective) || !isfinite(r->history[i].max_violation))
            return fail(c, "optimisation: the history's objective after %zu evaluations is not "
                        "finite", r->history[i].evaluation);
    return 0;
}

static int check_robustness(fcheck *c, const vibopt_robustness *r)
{
    if (!r)
        return 0;
    for (size_t i = 0; i < r->nmetrics; i++) {
        const vibopt_robust_metric *m = &r->metrics[i];
        const double x[] = {m->mean, m->sd, m->min, m->max, m->p01, m->p99};
        if (first_bad(x, 6) < 6 || (m->has_limit && !isfinite(m->limit)) ||
            (m->values && first_bad(m->values, r->samples) < r->samples))
            return fail(c, "tolerances: metric %s is not finite", m->name);
    }
    for (size_t i = 0; i < r->nyields; i++) {
        const vibopt_robust_yield *y = &r->yields[i];
        /* fresh and det are NaN where not estimated (no robust optimisation, no
         * deterministic optimum): only the estimated ones must be finite */
        const double x[] = {y->yield, y->fresh, y->det, y->det_fresh};
        size_t nx = r->optimised ? (r->has_det ? 4 : 2) : 1;
        if (first_bad(x, nx) < nx)
            return fail(c, "tolerances: the yield of %s is not finite", y->name);
    }
    if (r->optimised && (!isfinite(r->robust_objective) ||
                         (r->has_det && !isfinite(r->det_robust_objective))))
        return fail(c, "robust: the robust objective is not finite");
    return 0;
}

vibopt_status vo_finite_check_run(const vibopt_run *run, char *err, size_t len)
{
    fcheck c = {"", err, len, VIBOPT_ENUMERIC};
    if (!run)
        return VIBOPT_OK;
    if (run->initial) {
        c.design = "design as given: ";
        if (check_analysis(&c, run->problem, run->initial))
            return c.st;
        c.design = "optimised design: ";
    }
    if (check_analysis(&c, run->final_design, run->final))
        return c.st;
    c.design = "";
    if (check_optimisation(&c, run->opt) || check_robustness(&c, run->robustness))
        return c.st;
    return VIBOPT_OK;
}
