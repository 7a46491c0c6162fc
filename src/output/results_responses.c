/* output/results_responses.c: the "shock" and "harmonic" entries of results.json (peaks, SI). */
#include <math.h>
#include "output/results_impl.h"
#include "model/problem_impl.h"
#include "core/fileio.h"

void vo_results_state_json(vo_json *j, const char *key, const vibopt_problem *p, size_t load)
{
    if (load < p->nloads)
        vo_json_string(j, key, p->loads[load].name);
    else
        vo_json_null(j, key);
}

void vo_results_shock_json(vo_json *j, const vibopt_problem *p, const vibopt_shock *w,
                           size_t idx)
{
    const vibopt_shock_result *r = vibopt_shock_get(w, idx);
    char csv[VO_PATH_MAX];
    snprintf(csv, sizeof csv, "shock-%s.csv", p->shocks[idx].name);
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "name", p->shocks[idx].name);
    vo_results_state_json(j, "operating_point", p, vo_state_of(p, &p->shocks[idx].op));
    vo_json_string(j, "csv", csv);
    int ok = r && r->valid;
    vo_json_number(j, "t_end", ok ? r->t_end : NAN);
    /* contract 6.3: integrated in time when a mount law is not linear */
    vo_json_string(j, "method", ok && r->integrated ? "integrated" : "exact");
    vo_json_array_begin(j, "mounts");
    for (size_t m = 0; ok && m < r->nmounts; m++) {
        const vibopt_shock_mount_peak *mp = &r->mounts[m];
        const vo_mount *mt = &p->mounts[m];
        double u[3], used[3];
        for (int a = 0; a < 3; a++) {
            /* NaN -> null; an axis with travel but no limit uses none of it: 0 */
            u[a] = mp->utilisation[a];
            used[a] = isnan(u[a]) ? NAN : isnan(mp->peak_travel_used[a]) ? 0
                                                                          : mp->peak_travel_used[a];
        }
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", mt->name);
        vo_json_vec(j, "peak_deflection", mp->peak_deflection, 3);
        vo_json_vec(j, "time_of_peak", mp->time_of_peak, 3);
        vo_json_vec(j, "max_deflection", mp->max_deflection, 3);
        vo_json_vec(j, "time_of_max", mp->time_of_max, 3);
        vo_json_vec(j, "min_deflection", mp->min_deflection, 3);
        vo_json_vec(j, "time_of_min", mp->time_of_min, 3);
        if (mp->has_travel) {
            vo_json_vec(j, "utilisation", u, 3);
            /* README "Travel": signed, on the side reached (the sign of the deflection) */
            vo_json_vec(j, "peak_travel_used", used, 3);
        } else {
            vo_json_null(j, "utilisation");
            vo_json_null(j, "peak_travel_used");
        }
        vo_json_vec(j, "peak_force", mp->peak_force, 3);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_array_begin(j, "bodies");
    for (size_t b = 0; ok && b < r->nbodies; b++) {
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", p->bodies[b].name);
        vo_json_vec(j, "peak_translation", r->bodies[b].peak_translation, 3);
        vo_json_vec(j, "peak_rotation", r->bodies[b].peak_rotation, 3);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_object_end(j);
}

/* 20 log10(F / 1 N) per axis; null (NaN) for an axis that passes no force. */
static void force_db(const double F[3], double db[3])
{
    for (int a = 0; a < 3; a++)
        db[a] = F[a] > 0 ? 20 * log10(F[a]) : NAN;
}

/* Engine speeds (rev/s) of an order sweep's force peaks: f / order; null (NaN) for an axis
 * that passes no force (its peak has no speed). */
static void speeds_of(const vibopt_harmonic_result *r, const vibopt_harmonic_mount_peak *mp,
                      double n[3])
{
    for (int a = 0; a < 3; a++)
        n[a] = mp->peak_force[a] > 0 ? mp->frequency_of_force[a] / r->order : NAN;
}

void vo_results_harmonic_json(vo_json *j, const vibopt_problem *p, const vibopt_harmonic *w,
                              size_t idx)
{
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, idx);
    char csv[VO_PATH_MAX];
    snprintf(csv, sizeof csv, "harmonic-%s.csv", p->harmonics[idx].name);
    int ok = r && r->valid;
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "name", p->harmonics[idx].name);
    vo_results_state_json(j, "operating_point", p, vo_state_of(p, &p->harmonics[idx].op));
    vo_json_string(j, "csv", csv);
    vo_json_vec(j, "natural_frequencies_hz", ok ? r->natural_hz : NULL, ok ? r->nnatural : 0);
    const vo_harmonic *h = &p->harmonics[idx];
    if (h->is_order) {   /* engine speeds in rev/s (rpm / 60), as every frequency in Hz */
        vo_json_number(j, "order", h->order);
        vo_json_vec(j, "speed", h->speed, 2);
    }
    vo_json_array_begin(j, "peaks");
    for (size_t k = 0; ok && k < r->n; k++) {
        char lab[160];
        vo_dof_label(p, k, lab, sizeof lab);
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "dof", lab);
        vo_json_number(j, "frequency_hz", r->peaks[k].frequency_hz);
        vo_json_number(j, "amplitude", r->peaks[k].amplitude);
        if (r->is_order)
            vo_json_number(j, "speed", r->peaks[k].frequency_hz / r->order);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_array_begin(j, "mounts");
    for (size_t m = 0; ok && m < r->nmounts; m++) {
        const vibopt_harmonic_mount_peak *mp = &r->mounts[m];
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", p->mounts[m].name);
        vo_json_vec(j, "peak_deflection", mp->peak_deflection, 3);
        vo_json_vec(j, "frequency_of_peak", mp->frequency_of_peak, 3);
        vo_json_vec(j, "peak_force", mp->peak_force, 3);
        vo_json_vec(j, "frequency_of_force", mp->frequency_of_force, 3);
        double db[3], n[3];
        force_db(mp->peak_force, db);
        vo_json_vec(j, "peak_force_db", db, 3);
        if (r->is_order) {
            speeds_of(r, mp, n);
            vo_json_vec(j, "speed_of_force", n, 3);
        }
        vo_json_number(j, "peak_transmissibility", mp->peak_transmissibility);
        vo_json_number(j, "frequency_of_peak_transmissibility",
                       mp->frequency_of_transmissibility);
        if (r->isolation_db) {   /* contract 10.6: the grid's minimum, null without attachment */
            double iso[3];
            for (int a = 0; a < 3; a++)
                iso[a] = vo_attach_isolation_min(r->isolation_db, r->npoints, r->nmounts, m, a);
            vo_json_vec(j, "isolation_db", iso, 3);
        }
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_number(j, "peak_transmissibility", ok ? r->peak_transmissibility : NAN);
    vo_json_number(j, "frequency_of_peak_transmissibility",
                   ok ? r->frequency_of_peak_transmissibility : NAN);
    vo_json_object_end(j);
}
