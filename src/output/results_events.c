/* output/results_events.c: the "events" entries of results.json (drive events, contract
 * 11.2; SI) and the event-NAME.csv time histories. */
#include <math.h>
#include <stdlib.h>
#include "output/results_events.h"
#include "output/csv.h"
#include "solve/analysis_impl.h"
#include "solve/event.h"
#include "core/fileio.h"

static void event_mount_json(vo_json *j, const vo_mount *mt, const vo_event_mount *em)
{
    double used[3];
    for (int a = 0; a < 3; a++)
        used[a] = em->has_travel[a] ? em->peak_travel_used[a] : NAN;   /* -> null */
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "name", mt->name);
    vo_json_vec(j, "start_deflection", em->start, 3);
    vo_json_vec(j, "peak_force", em->peak_force, 3);
    vo_json_vec(j, "time_of_peak_force", em->time_of_force, 3);
    vo_json_vec(j, "peak_travel_used", used, 3);
    vo_json_vec(j, "time_of_peak_travel_used", em->time_of_travel, 3);
    vo_json_vec(j, "max_deflection", em->total_max, 3);
    vo_json_vec(j, "time_of_max", em->time_of_max, 3);
    vo_json_vec(j, "min_deflection", em->total_min, 3);
    vo_json_vec(j, "time_of_min", em->time_of_min, 3);
    vo_json_object_end(j);
}

static void event_json(vo_json *j, const vibopt_problem *p, const vo_event_result *r,
                       size_t idx)
{
    const vo_event *e = &p->events[idx];
    char csv[VO_PATH_MAX];
    snprintf(csv, sizeof csv, "event-%s.csv", e->name);
    vo_json_object_begin(j, NULL);
    vo_json_string(j, "name", e->name);
    vo_json_string(j, "kind", e->kind == VO_EVENT_ORDER ? "order" : "torque");
    if (e->start != VO_NONE)
        vo_json_string(j, "start", p->loads[e->start].name);
    else
        vo_json_null(j, "start");
    /* the operating point of each analysis (contract 11.1) */
    if (e->op != VO_NONE)
        vo_json_string(j, "operating_point", p->loads[e->op].name);
    else
        vo_json_null(j, "operating_point");
    vo_json_string(j, "body", p->bodies[e->body].name);
    vo_json_string(j, "csv", csv);
    vo_json_number(j, "duration", e->duration);
    vo_json_number(j, "output_step", e->step);
    int ok = r && r->valid;
    vo_json_int(j, "steps", ok ? (long long)r->steps : 0);
    vo_json_number(j, "max_travel_used", ok ? r->max_travel_used : NAN);
    vo_json_array_begin(j, "mounts");
    for (size_t m = 0; ok && m < p->nmounts; m++)
        event_mount_json(j, &p->mounts[m], &r->mounts[m]);
    vo_json_array_end(j);
    vo_json_array_begin(j, "bodies");
    for (size_t b = 0; ok && b < p->nbodies; b++) {
        const vo_event_body *eb = &r->bodies[b];
        vo_json_object_begin(j, NULL);
        vo_json_string(j, "name", p->bodies[b].name);
        vo_json_vec(j, "peak_translation", eb->peak_translation, 3);
        vo_json_vec(j, "time_of_translation", eb->time_of_translation, 3);
        vo_json_vec(j, "peak_rotation", eb->peak_rotation, 3);
        vo_json_vec(j, "time_of_rotation", eb->time_of_rotation, 3);
        vo_json_object_end(j);
    }
    vo_json_array_end(j);
    vo_json_object_end(j);
}

void vo_results_events_json(vo_json *j, const vibopt_problem *p, const vibopt_analysis *a)
{
    if (!p->nevents)
        return;
    vo_json_array_begin(j, "events");
    for (size_t i = 0; i < p->nevents; i++)
        event_json(j, p, vo_events_get(a->events, i), i);
    vo_json_array_end(j);
}

/* ---- event-NAME.csv -------------------------------------------------------------------- */

static void cell(FILE *f, double v)
{
    fprintf(f, ",%.9g", v == 0 ? 0.0 : v);
}

static vibopt_status write_event(const vibopt_problem *p, const vo_events *ev, size_t idx,
                                 const char *dir, char *err)
{
    size_t nr = vo_events_nrows(ev, idx), width = 1 + 6 * p->nbodies + 6 * p->nmounts;
    if (nr == 0)
        return vo_set_error(err, VIBOPT_EARG, "event %s has not been run", p->events[idx].name);
    char name[VO_PATH_MAX];
    snprintf(name, sizeof name, "event-%s.csv", p->events[idx].name);
    double *row = malloc(width * sizeof *row);
    if (!row)
        return vo_set_error(err, VIBOPT_ENOMEM, "%s/%s: out of memory", dir, name);
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, name, err);
    if (st == VIBOPT_OK) {
        vo_csv_time_header(o.f, p);
        for (size_t r = 0; r < nr; r++) {
            vo_events_row(ev, idx, r, row);
            fprintf(o.f, "%.9g", row[0]);
            for (size_t k = 1; k < width; k++)
                cell(o.f, row[k]);
            fputc('\n', o.f);
        }
        st = vo_outfile_commit(&o, err);
    }
    free(row);
    return st;
}

vibopt_status vo_csv_write_events(const vibopt_problem *p, const vibopt_analysis *a,
                                  const char *dir, char *err)
{
    vibopt_status st = VIBOPT_OK;
    for (size_t i = 0; st == VIBOPT_OK && i < p->nevents; i++)
        st = write_event(p, a->events, i, dir, err);
    return st;
}
