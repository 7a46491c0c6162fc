/* output/summary_events.c: the console lines of drive events (contract 11.2). */
#include <math.h>
#include "output/summary_events.h"
#include "solve/analysis_impl.h"
#include "solve/event.h"

/* As summary.c's (not called from here: summary.c calls this file). */
static double zd(double v, int decimals)
{
    return fabs(v) < 0.5 * pow(10, -decimals) ? 0.0 : v;
}

static int decimals(const vibopt_problem *p, vo_quantity q, int si_decimals)
{
    double s = vo_show_value(p, q, 1.0);
    int d = si_decimals - (s > 0 ? (int)lround(log10(s)) : 0);
    return d > 0 ? d : 0;
}

static double sv(const vibopt_problem *p, vo_quantity q, double si, int d)
{
    return zd(vo_show_value(p, q, si), d);
}

/* Per axis the extreme total deflection that uses most travel (the larger in size where
 * the axis has no limit) and the travel used there: one instant and side per cell
 * (contract part three, "One reference state per line"). */
static void travel_line(FILE *out, const vibopt_problem *p, const vo_mount *mt,
                        const vo_event_mount *em)
{
    int dl = decimals(p, VO_Q_LENGTH, 6), fail = 0;
    double d[3], t[3];
    for (int a = 0; a < 3; a++) {
        int neg;
        if (em->has_travel[a])
            neg = em->peak_travel_used[a] < 0 ||
                  (em->peak_travel_used[a] == 0 && -em->total_min[a] > em->total_max[a]);
        else
            neg = -em->total_min[a] > em->total_max[a];
        d[a] = neg ? em->total_min[a] : em->total_max[a];
        t[a] = neg ? em->time_of_min[a] : em->time_of_max[a];
        fail |= em->has_travel[a] && fabs(em->peak_travel_used[a]) > 1;
    }
    fprintf(out, "  %-18s u v w =", mt->name);
    for (int a = 0; a < 3; a++)
        fprintf(out, " %7.*f", dl, sv(p, VO_Q_LENGTH, d[a], dl));
    fprintf(out, " %s", vo_show_unit(p, VO_Q_LENGTH));
    if (mt->has_travel) {
        fputs("  travel used", out);
        for (int a = 0; a < 3; a++) {
            if (em->has_travel[a])
                fprintf(out, " %.1f%%", zd(100 * em->peak_travel_used[a], 1));
            else
                fputs(" -", out);
        }
    }
    fprintf(out, "  at t = %.4g %.4g %.4g s%s\n", t[0], t[1], t[2],
            fail ? "  FAIL (exceeds travel)" : "");
}

static void force_line(FILE *out, const vibopt_problem *p, const vo_event_mount *em)
{
    int df = decimals(p, VO_Q_FORCE, 0);
    fprintf(out, "  %-18s peak force (elastic + damping) u v w =", "");
    for (int a = 0; a < 3; a++)
        fprintf(out, " %.*f", df, sv(p, VO_Q_FORCE, em->peak_force[a], df));
    fprintf(out, " %s  at t = %.4g %.4g %.4g s\n", vo_show_unit(p, VO_Q_FORCE),
            em->time_of_force[0], em->time_of_force[1], em->time_of_force[2]);
}

static void event_lines(FILE *out, const vibopt_problem *p, const vo_event_result *r,
                        size_t idx)
{
    const vo_event *e = &p->events[idx];
    const char *lu = vo_show_unit(p, VO_Q_LENGTH), *au = vo_show_unit(p, VO_Q_ANGLE);
    int dl = decimals(p, VO_Q_LENGTH, 6), da = decimals(p, VO_Q_ANGLE, 6);
    char at[96] = "";   /* its operating point (contract 11.1), where not its start */
    if (e->op != e->start)
        snprintf(at, sizeof at, ", linearised at %s", vo_state_name(p, e->op));
    fprintf(out, "event %s (%s, from %s%s%s, %.4g s, %zu steps): per mount axis the total "
                 "deflection that uses most travel, then the peak force\n",
            e->name, e->kind == VO_EVENT_ORDER ? "order event" : "crank torque",
            e->start != VO_NONE ? "the equilibrium of " : "rest, unloaded",
            e->start != VO_NONE ? p->loads[e->start].name : "", at, e->duration, r->steps);
    for (size_t m = 0; m < p->nmounts; m++) {
        travel_line(out, p, &p->mounts[m], &r->mounts[m]);
        force_line(out, p, &r->mounts[m]);
    }
    for (size_t b = 0; b < p->nbodies; b++) {
        const vo_event_body *bp = &r->bodies[b];
        fprintf(out, "  %-18s peak x y z = %.*f %.*f %.*f %s, rx ry rz = %.*f %.*f %.*f %s "
                     "(from the start)\n",
                p->bodies[b].name, dl, sv(p, VO_Q_LENGTH, bp->peak_translation[0], dl), dl,
                sv(p, VO_Q_LENGTH, bp->peak_translation[1], dl), dl,
                sv(p, VO_Q_LENGTH, bp->peak_translation[2], dl), lu, da,
                sv(p, VO_Q_ANGLE, bp->peak_rotation[0], da), da,
                sv(p, VO_Q_ANGLE, bp->peak_rotation[1], da), da,
                sv(p, VO_Q_ANGLE, bp->peak_rotation[2], da), au);
    }
}

void vo_summary_events(FILE *out, const vibopt_problem *p, const vibopt_analysis *a)
{
    for (size_t i = 0; i < p->nevents; i++) {
        const vo_event_result *r = vo_events_get(a->events, i);
        if (!r || !r->valid)
            continue;
        fputc('\n', out);
        event_lines(out, p, r, i);
    }
}
