/* output/results.c: results.json (README, "results.json"), all values SI. */
#include <math.h>
#include "output/results.h"
#include "output/results_impl.h"
#include "output/results_events.h"
#include "output/results_sensitivity.h"
#include "solve/analysis_impl.h"
#include "core/fileio.h"
#include "core/json.h"
#include "core/blas.h"

/* "travel": [[lo, hi], [lo, hi], [lo, hi]] per axis u v w (m; null on a side without a
 * limit), and "compression": per axis "negative", "positive" or null (the side whose
 * deflection compresses the mount; contract part three, "Travel sides"). */
static void travel_json(vo_json *j, const vo_mount *m)
{
    vo_json_array_begin(j, "travel");
    for (int a = 0; a < 3; a++) {
        double lh[2] = {m->limits.lo[a] < 0 ? m->limits.lo[a] : NAN,
                        m->limits.hi[a] > 0 ? m->limits.hi[a] : NAN}; /* NaN -> null */
        vo_json_vec(j, NULL, lh, 2);
    }
    vo_json_array_end(j);
}

static void compression_json(vo_json *j, const vo_mount *m)
{
    static const char *const side[3] = {"negative", NULL, "positive"};
    vo_json_array_begin(j, "compression");
    for (int a = 0; a < 3; a++) {
        const char *c = side[vo_mount_compression(m, a) + 1];
        if (c)
            vo_json_string(j, NULL, c);
        else
            vo_json_null(j, NULL);
    }
    vo_json_array_end(j);
}

static void design_json(vo_json *j, const vibopt_problem *p)
{
    vo_json_object_begin(j, "design");
    vo_json_array_begin(j, "mounts");
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", m->name);
        vo_json_string(j, "body", p->bodies[m->body].name);
        vo_json_string(j, "to", m->to == VO_GROUND ? "ground" : p->bodies[m->to].name);
        vo_json_vec(j, "position", m->pos, 3);
        vo_json_vec(j, "orientation", m->orient, 3);
        vo_json_vec(j, "stiffness", m->k, 3);
        vo_json_vec(j, "damping", m->c, 3);
        vo_json_number(j, "loss_factor", m->eta);
        if (m->rotational) { /* contract 10.4 */
            vo_json_vec(j, "rotational_stiffness", m->kr, 3);
            vo_json_vec(j, "rotational_damping", m->cr, 3);
        }
        if (m->att.present) { /* contract 10.6: the structure in series */
            vo_json_object_begin(j, "attachment");
            vo_json_vec(j, "stiffness", m->att.k, 3);
            vo_json_vec(j, "damping", m->att.c, 3);
            vo_json_object_end(j);
        }
        if (m->has_travel)
            travel_json(j, m);
        compression_json(j, m);
        if (m->part)
            vo_json_string(j, "part", m->part);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_object_end(j);
}

static void mode_json(vo_json *j, const vibopt_problem *p, const vibopt_modes *r, size_t m)
{
    char lab[160];
    size_t n = r->n;
    vo_json_object_begin(j, NULL);
    vo_json_number(j, "frequency_hz", r->freq_hz[m]);
    vo_json_number(j, "cpm", r->freq_hz[m] * 60);
    if (r->dynamic)   /* the same mode on the static rates (README 'Dynamic rates') */
        vo_json_number(j, "static_rate_frequency_hz", r->static_rate_hz[m]);
    vo_dof_label(p, r->dominant[m], lab, sizeof lab);
    vo_json_string(j, "dominant", lab);
    vo_json_number(j, "decoupling", r->decoupling[m]);
    vo_json_vec(j, "ked", r->ked + m * n, n);
    vo_json_vec(j, "shape", r->shape + m * n, n);
    /* modes sharing a frequency: their split is a choice of basis, so say so */
    size_t first = r->cluster[m], cnt = 0;
    for (size_t k = 0; k < n; k++)
        cnt += r->cluster[k] == first;
    if (cnt > 1) {
        vo_json_array_begin(j, "degenerate_with");
        for (size_t k = 0; k < n; k++)
            if (r->cluster[k] == first && k != m)
                vo_json_int(j, NULL, (long long)k);
        vo_json_array_end(j);
    }
    vo_json_object_end(j);
}

static void modes_json(vo_json *j, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_modes *r = vibopt_analysis_modes(a);
    vo_json_array_begin(j, "dofs");
    for (size_t k = 0; k < r->n; k++) {
        char lab[160];
        vo_dof_label(p, k, lab, sizeof lab);
        vo_json_string(j, NULL, lab);
    }
    vo_json_array_end(j);
    vo_json_array_begin(j, "modes");
    for (size_t m = 0; m < r->n; m++)
        mode_json(j, p, r, m);
    vo_json_array_end(j);
    vo_json_array_begin(j, "center_of_stiffness");
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(a, b);
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "body", p->bodies[b].name);
        vo_json_vec(j, "position", c->position, 3);
        vo_json_number(j, "distance_from_cog", c->distance);
        if (!c->ok)
            vo_json_string(j, "note", "translational stiffness of this body is singular");
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
}

/* "travel_used": the signed share of each axis' travel on the deflected side (README,
 * "Travel"); null for a mount without travel, a null element where that side has none. */
static void travel_used_json(vo_json *j, const vo_mount *mt, const vibopt_static_mount *d)
{
    if (!d->has_travel) {
        vo_json_null(j, "travel_used");
        return;
    }
    double u[3];
    for (int a = 0; a < 3; a++) {
        int has = 0;
        double v = vo_travel_used(&mt->limits, a, d->deflection[a], &has);
        u[a] = has ? v : NAN; /* -> null */
    }
    vo_json_vec(j, "travel_used", u, 3);
}

static void static_case_json(vo_json *j, const vibopt_problem *p, const vibopt_static_case *c,
                             size_t i)
{
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "load", p->loads[i].name);
    vo_json_array_begin(j, "bodies");
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_static_body *r = &c->bodies[b];
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", p->bodies[b].name);
        vo_json_vec(j, "translation", r->translation, 3);
        vo_json_vec(j, "rotation", r->rotation, 3);
        vo_json_number(j, "tilt", r->tilt);
        if (r->has_center_of_rotation)
            vo_json_vec(j, "center_of_rotation", r->center_of_rotation, 3);
        else
            vo_json_null(j, "center_of_rotation");
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_array_begin(j, "mounts");
    for (size_t m = 0; m < p->nmounts; m++) {
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", p->mounts[m].name);
        vo_json_vec(j, "deflection", c->mounts[m].deflection, 3);
        vo_json_vec(j, "force", c->mounts[m].force, 3);
        vo_json_vec(j, "moment", c->mounts[m].moment, 3);
        vo_json_vec(j, "tangent_stiffness", c->mounts[m].tangent_stiffness, 3);
        travel_used_json(j, &p->mounts[m], &c->mounts[m]);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_object_end(j);
}

/* "tra" (README, "Torque roll axis"), with an engine block only: the torque roll axis and the
 * mode a crank torque excites most. */
static void tra_json(vo_json *j, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_tra *t = vibopt_analysis_tra(a);
    if (!t)
        return;
    vo_json_object_begin(j, "tra");
    vo_json_string(j, "body", p->bodies[t->body].name);
    vo_json_vec(j, "crank_axis", t->crank_axis, 3);
    vo_json_vec(j, "direction", t->direction, 3);
    vo_json_number(j, "angle_to_crank", t->angle_to_crank);
    vo_json_int(j, "roll_mode", (long long)t->roll_mode);
    vo_json_number(j, "roll_mode_frequency_hz", t->roll_mode_frequency_hz);
    vo_json_number(j, "torque_decoupling", t->torque_decoupling);
    vo_json_vec(j, "roll_mode_axis", t->mode_axis, 3);
    vo_json_number(j, "roll_mode_angle", t->roll_mode_angle);
    vo_json_number(j, "axis_offset", t->axis_offset);
    vo_json_vec(j, "axis_point", t->axis_point, 3);
    vo_json_object_end(j);
}

/* The keys that describe one design: shared by the top level and "initial". */
static void design_block(vo_json *j, const vibopt_problem *p, const vibopt_analysis *a)
{
    design_json(j, p);
    vo_json_array_begin(j, "warnings");
    for (size_t i = 0; i < vibopt_analysis_warning_count(a); i++)
        vo_json_string(j, NULL, vibopt_analysis_warning(a, i));
    vo_json_array_end(j);
    modes_json(j, p, a);
    tra_json(j, p, a);
    vo_json_array_begin(j, "static");
    for (size_t i = 0; i < p->nloads; i++)
        static_case_json(j, p, vibopt_static_get(vibopt_analysis_static(a), i), i);
    vo_json_array_end(j);
    vo_json_array_begin(j, "shock");
    for (size_t i = 0; i < p->nshocks; i++)
        vo_results_shock_json(j, p, vibopt_analysis_shock(a), i);
    vo_json_array_end(j);
    vo_json_array_begin(j, "harmonic");
    for (size_t i = 0; i < p->nharmonics; i++)
        vo_results_harmonic_json(j, p, vibopt_analysis_harmonic(a), i);
    vo_json_array_end(j);
    vo_results_events_json(j, p, a);
}

static void run_json(vo_json *j, const vibopt_run *run)
{
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "vibopt_version", vibopt_version());
    vo_json_string(j, "problem", run->problem->name);
    vo_json_bool(j, "feasible", run->feasible);
    /* the load case the modes and responses are linearised about (contract 6.2) */
    if (run->problem->operating_point < run->problem->nloads)
        vo_json_string(j, "operating_point", run->problem->loads[run->problem->operating_point].name);
    else
        vo_json_null(j, "operating_point");
    /* the state of the modes, centres of stiffness and TRA (contract 11.1) */
    vo_results_state_json(j, "modes_operating_point", run->problem,
                          vo_state_of(run->problem, &run->problem->modes_op));
    /* the reader's plausibility warnings (what --check prints): part of what was found */
    vo_json_array_begin(j, "problem_warnings");
    for (size_t i = 0; i < vibopt_problem_warning_count(run->problem); i++)
        vo_json_string(j, NULL, vibopt_problem_warning(run->problem, i));
    vo_json_array_end(j);
    design_block(j, run->final_design, run->final);
    if (run->opt)
        vo_results_optimize_json(j, run->problem, (const vibopt_optimize_result *)run->opt,
                                 run->feasible);
    if (run->initial) {
        vo_json_object_begin(j, "initial");
        design_block(j, run->problem, run->initial);
        vo_json_object_end(j);
    }
    if (run->robustness)
        vo_results_robust_json(j, run->robustness);
    if (run->sensitivity)
        vo_results_sensitivity_json(j, run->sensitivity);
    if (run->doe)
        vo_results_doe_json(j, run->doe);
    if (run->correlation)
        vo_results_correlation_json(j, run->correlation);
    vo_json_object_end(j);
}

void vibopt_results_fprint(const vibopt_run *run, FILE *out)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG_VOID(run && run->problem && run->final_design && run->final && out);
    vo_json j;
    vo_json_init(&j, out, 1);
    run_json(&j, run);
}

vibopt_status vo_results_write(const vibopt_run *run, const char *dir, char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, "results.json", err);
    if (st != VIBOPT_OK)
        return st;
    vibopt_results_fprint(run, o.f);
    return vo_outfile_commit(&o, err);
}
