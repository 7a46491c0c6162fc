/* study/figures.c: a variant's key figures, and their record for resuming a study. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/objective.h"
#include "vibopt/optimize.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "solve/analysis_impl.h"
#include "design/objective_impl.h"
#include "solve/harmonic_impl.h"
#include "output/csv.h"
#include "core/fileio.h"
#include "study/study_impl.h"

/* The check with the least margin (fraction of its limit; < 0 when violated), named with
 * its subject. A satisfied check whose limit is 0 (the bands check: no mode inside a band,
 * depth 0 against limit 0) has no margin as a fraction of its limit and does not bind. */
static void binding(vibopt_study_variant *v, const vibopt_check *c, size_t n)
{
    v->binding_margin = NAN;
    v->binding[0] = '\0'; /* none ("" ; the pages print "-") */
    for (size_t i = 0; i < n; i++) {
        if (c[i].limit == 0 && c[i].satisfied)
            continue;
        double scale = fabs(c[i].limit) > 0 ? fabs(c[i].limit) : 1;
        double m = (strcmp(c[i].bound, "min") == 0 ? c[i].value - c[i].limit
                                                   : c[i].limit - c[i].value) / scale;
        if (isnan(v->binding_margin) || m < v->binding_margin) {
            v->binding_margin = m;
            if (c[i].subject)
                snprintf(v->binding, sizeof v->binding, "%s %s (%s)", c[i].name, c[i].bound,
                         c[i].subject);
            else
                snprintf(v->binding, sizeof v->binding, "%s %s", c[i].name, c[i].bound);
        }
    }
}

/* The largest mount force over the load cases and shocks (the specification sheet's peak
 * force) and its mount. */
static void peak_force(vibopt_study_variant *v, const vibopt_problem *p, const vibopt_analysis *a)
{
    v->peak_mount_force = p->nmounts && (p->nloads || p->nshocks) ? 0 : NAN;
    v->peak_force_mount[0] = '\0';
    for (size_t m = 0; m < p->nmounts && isfinite(v->peak_mount_force); m++) {
        vo_mount_spec sp;
        vo_mount_spec_get(p, a, m, &sp);
        for (int x = 0; x < 3; x++)
            if (sp.peak_force[x] > v->peak_mount_force || !v->peak_force_mount[0]) {
                v->peak_mount_force = fmax(v->peak_mount_force, sp.peak_force[x]);
                snprintf(v->peak_force_mount, sizeof v->peak_force_mount, "%s",
                         p->mounts[m].name);
            }
    }
}

/* The largest static figures over the load cases, as the constraints define them:
 * |d| of each mount (static_deflection) and the body tilt (tilt). */
static void statics(vibopt_study_variant *v, const vibopt_problem *p, const vibopt_analysis *a)
{
    v->max_deflection = p->nloads ? 0 : NAN;
    v->max_tilt = p->nloads ? 0 : NAN;
    for (size_t l = 0; l < p->nloads; l++) {
        const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), l);
        for (size_t k = 0; k < p->nmounts; k++) {
            double d = vo_mount_deflection(c, k);
            if (d > v->max_deflection || !v->deflection_load[0]) {
                v->max_deflection = fmax(v->max_deflection, d);
                snprintf(v->deflection_load, sizeof v->deflection_load, "%s", p->loads[l].name);
            }
        }
        double t = vo_max_tilt(p, c);
        if (t > v->max_tilt || !v->tilt_load[0]) {
            v->max_tilt = fmax(v->max_tilt, t);
            snprintf(v->tilt_load, sizeof v->tilt_load, "%s", p->loads[l].name);
        }
    }
}

static void modal_static(vibopt_study_variant *v, const vibopt_problem *p,
                         const vibopt_analysis *a)
{
    const vibopt_modes *m = vibopt_analysis_modes(a);
    v->f_min_hz = m->n ? m->freq_hz[0] : NAN;
    v->f_max_hz = m->n ? m->freq_hz[m->n - 1] : NAN;
    v->min_decoupling = INFINITY;
    for (size_t i = 0; i < m->n; i++)
        v->min_decoupling = fmin(v->min_decoupling, m->decoupling[i]);
    statics(v, p, a);
}

/* Peak / travel of shock i as the shock_deflection constraint has it (10 mm for a mount
 * without travel); the largest over the shocks is kept with the shock's name. */
static void shock_ratio(vibopt_study_variant *v, const vibopt_problem *p,
                        const vibopt_shock_result *r, size_t i)
{
    for (size_t m = 0; m < p->nmounts; m++)
        for (int ax = 0; ax < 3; ax++) {
            const vo_mount *mt = &p->mounts[m];
            double tr = mt->has_travel && mt->travel[ax] > 0 ? mt->travel[ax] : VO_DEFAULT_TRAVEL;
            double u = r->mounts[m].peak_deflection[ax] / tr;
            if (u > v->shock_utilisation || !v->shock_name[0]) {
                v->shock_utilisation = fmax(v->shock_utilisation, u);
                snprintf(v->shock_name, sizeof v->shock_name, "%s", p->shocks[i].name);
            }
        }
}

static void dynamics(vibopt_study_variant *v, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_system *s = vibopt_analysis_system(a);
    v->shock_utilisation = NAN;
    v->transmissibility = NAN;
    vibopt_shock *w = p->nshocks ? vibopt_shock_create(p) : NULL;
    if (w && vibopt_shock_plan(w, p, s) == VIBOPT_OK) {
        v->shock_utilisation = 0;
        for (size_t i = 0; i < p->nshocks; i++)
            if (vibopt_shock_run(w, p, i) == VIBOPT_OK)
                shock_ratio(v, p, vibopt_shock_get(w, i), i);
    }
    vibopt_shock_free(w);
    v->isolation_rms_force = NAN;
    v->isolation_harmonic[0] = '\0';
    vibopt_harmonic *h = p->nharmonics ? vibopt_harmonic_create(p) : NULL;
    for (size_t i = 0; h && i < p->nharmonics; i++)
        if (vibopt_harmonic_run(h, p, s, i) == VIBOPT_OK) {
            double t = vibopt_harmonic_get(h, i)->peak_transmissibility, rms = NAN;
            if (isfinite(t))
                v->transmissibility = isnan(v->transmissibility) ? t
                                                                 : fmax(v->transmissibility, t);
            /* what the isolation term measures, before its reference: the rms ground force */
            if (vo_harmonic_ground_forces_nat(h, p, s, i, NULL, &rms, NULL) == VIBOPT_OK &&
                isfinite(rms) && !(rms <= v->isolation_rms_force)) {
                v->isolation_rms_force = rms;
                snprintf(v->isolation_harmonic, sizeof v->isolation_harmonic, "%s",
                         p->harmonics[i].name);
            }
        }
    vibopt_harmonic_free(h);
}

void vo_study_worse(char *buf, size_t len, const vibopt_optimize_result *o)
{
    buf[0] = '\0';
    double a = o->initial.objective, b = o->final.objective;
    if (!(b > a + 1e-12 * fmax(1, fabs(a))))
        return;
    if (!o->initial.feasible && o->final.feasible)
        snprintf(buf, len, "infeasible as given, feasible now");
    else if (o->has_catalogue && o->continuous.objective <= a)
        snprintf(buf, len, "catalogue snapping (continuous optimum %.4g)",
                 o->continuous.objective);
    else if (o->interrupted)
        snprintf(buf, len, "interrupted before a better point");
    else
        snprintf(buf, len, "the optimiser ended at a worse point (%s)",
                 o->stop_reason ? o->stop_reason : "stopped");
}

/* Without an optimiser result: the objective and checks of the design as written. */
static void evaluate(vibopt_study_variant *v, const vibopt_problem *p)
{
    vibopt_objective *o = p->design.present ? vibopt_objective_create(p) : NULL;
    if (o && vibopt_objective_run(o, NULL) == VIBOPT_OK) {
        const vibopt_objective_result *r = vibopt_objective_get(o);
        v->objective_initial = v->objective_final = r->objective;
        v->feasible = r->feasible;
        binding(v, r->checks, r->nchecks);
    }
    vibopt_objective_free(o);
}

void vo_study_figures(vibopt_study_variant *v, const vibopt_problem *p,
                      const vibopt_analysis *a, const vibopt_optimize_result *o)
{
    v->objective_initial = v->objective_final = NAN;
    v->binding_margin = NAN;
    v->binding[0] = '\0';
    v->deflection_load[0] = v->tilt_load[0] = v->shock_name[0] = v->worse[0] = '\0';
    v->feasible = 1;
    if (o) {
        v->objective_initial = o->initial.objective;
        v->objective_final = o->final.objective;
        v->evaluations = o->evaluations;
        v->feasible = o->feasible;
        binding(v, o->final.checks, o->final.nchecks);
        vo_study_worse(v->worse, sizeof v->worse, o);
    } else {
        evaluate(v, p);
    }
    modal_static(v, p, a);
    dynamics(v, p, a);
    peak_force(v, p, a);
}

/* ---- the record of a finished variant ---- */

/* The record's binding: "-" for none of a variant with figures, as earlier records wrote it. */
static const char *binding_record(const vibopt_study_variant *v)
{
    int figures = v->status == VIBOPT_OK || v->status == VIBOPT_EINFEASIBLE;
    return v->binding[0] || !figures ? v->binding : "-";
}

vibopt_status vo_study_save_variant(const char *vdir, const vibopt_study_variant *v,
                                    const char *hash, char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, vdir, "variant.txt", err);
    if (st != VIBOPT_OK)
        return st;
    fprintf(o.f, "hash=%s\nstatus=%d\noptimised=%d\nfeasible=%d\nevaluations=%zu\n", hash,
            (int)v->status, v->optimised, v->feasible, v->evaluations);
    const double nums[] = {v->objective_initial, v->objective_final, v->binding_margin,
                           v->f_min_hz, v->f_max_hz, v->min_decoupling, v->max_deflection,
                           v->max_tilt, v->shock_utilisation, v->transmissibility,
                           v->isolation_rms_force, v->peak_mount_force};
    static const char *const keys[] = {"objective_initial", "objective_final",
                                       "binding_margin", "f_min_hz", "f_max_hz",
                                       "min_decoupling", "max_deflection", "max_tilt",
                                       "shock_utilisation", "transmissibility",
                                       "isolation_rms_force", "peak_mount_force"};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++)
        if (isfinite(nums[i])) /* a figure that does not apply is empty, never "nan" */
            fprintf(o.f, "%s=%.17g\n", keys[i], nums[i]);
        else
            fprintf(o.f, "%s=\n", keys[i]);
    fprintf(o.f, "isolation_harmonic=%s\npeak_force_mount=%s\n", v->isolation_harmonic,
            v->peak_force_mount);
    fprintf(o.f, "binding=%s\ndeflection_load=%s\ntilt_load=%s\nshock_name=%s\nworse=%s\n"
            "report=%s\nmessage=%s\n", binding_record(v), v->deflection_load, v->tilt_load,
            v->shock_name, v->worse, v->report, v->message);
    return vo_outfile_commit(&o, err);
}

typedef struct field {
    const char *key;
    size_t off, size;         /* size: of a string field */
    char type;                /* d double, i int, z size_t, s string */
} field;

#define F(k, t) {#k, offsetof(vibopt_study_variant, k), sizeof(((vibopt_study_variant *)0)->k), t}
static const field fields[] = {
    F(optimised, 'i'), F(feasible, 'i'), F(evaluations, 'z'), F(objective_initial, 'd'),
    F(objective_final, 'd'), F(binding_margin, 'd'), F(f_min_hz, 'd'), F(f_max_hz, 'd'),
    F(min_decoupling, 'd'), F(max_deflection, 'd'), F(max_tilt, 'd'),
    F(shock_utilisation, 'd'), F(transmissibility, 'd'), F(isolation_rms_force, 'd'),
    F(peak_mount_force, 'd'), F(isolation_harmonic, 's'), F(peak_force_mount, 's'),
    F(binding, 's'),
    F(deflection_load, 's'), F(tilt_load, 's'), F(shock_name, 's'), F(worse, 's'),
    F(report, 's'), F(message, 's')};
#undef F

static void set_field(vibopt_study_variant *v, const field *f, const char *val)
{
    char *at = (char *)v + f->off;
    switch (f->type) {
    case 'd': *(double *)(void *)at = val[0] ? strtod(val, NULL) : NAN; break;
    case 'i': *(int *)(void *)at = atoi(val); break;
    case 'z': *(size_t *)(void *)at = (size_t)strtoull(val, NULL, 10); break;
    default: snprintf(at, f->size, "%s", val); break;
    }
}

int vo_study_load_variant(const char *vdir, vibopt_study_variant *v, const char *hash)
{
    char path[VO_PATH_MAX], line[1024];
    snprintf(path, sizeof path, "%s/variant.txt", vdir);
    FILE *f = vo_fopen_nofollow(path); /* a link planted in the results is not read */
    if (!f)
        return 0;
    /* a record of an older vibopt lacks these: not applicable rather than a quiet 0 */
    v->isolation_rms_force = v->peak_mount_force = NAN;
    int ok = fgets(line, sizeof line, f) && !strncmp(line, "hash=", 5) &&
             !strncmp(line + 5, hash, 64);
    while (ok && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        char *eq = strchr(line, '=');
        if (!eq)
            continue;
        *eq = '\0';
        if (!strcmp(line, "status"))
            v->status = (vibopt_status)atoi(eq + 1);
        for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
            if (!strcmp(line, fields[i].key))
                set_field(v, &fields[i], eq + 1);
    }
    fclose(f);
    if (!strcmp(v->binding, "-"))
        v->binding[0] = '\0'; /* none */
    return ok;
}
