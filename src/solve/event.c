/* solve/event.c: drive events (contract 11.2): a crank moment about the engine's crank
 * axis, integrated on the full mount laws from the start equilibrium by the nonlinear
 * shock's CVODE integrator (solve/shock_nl.c), with the peaks of the mount forces found on
 * its dense output. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "solve/event.h"
#include "solve/shock_impl.h"
#include "solve/assemble_impl.h"

/* Method. With q the motion from the start equilibrium q_s (the start load case's Newton
 * solution on the full laws; q_s = 0 without a start),
 *   M q'' + C q' + f_int(q_s + q) - f_int(q_s) + G^T Kd G q = e M(t),
 * e the unit crank moment on the body (the crank axis in its rotation DOFs) and M(t) the
 * event's moment: the same system as a nonlinear shock with the load pattern e and the
 * pulse M(t), so vo_shock_nl_integrate runs it (BDF, rtol 1e-8, analytic Jacobian) and
 * locates the peaks of every DOF and mount deflection. Kd: the dynamic increments of the
 * shock rule (contract part three) with k_t the tangent at the start equilibrium,
 * (Re g(f1) - 1) k_t(d_s); C holds the viscous Im g(f1) k_t / (2 pi f1) of the planned
 * (operating-point) system. A mount axis' force F = f(d_s + d) + Kd d + c d' (c the axis'
 * damping in the planned system) is not an output of the integrator: after every internal
 * step its value and rate F' = (f'(d_s + d) + Kd) d' + c d'' come from the dense output at
 * both ends, and a crest of |F| near its running maximum is refined to the zero of F' by
 * the Illinois method. The segments end at the table rows (and, for an order event, where
 * the speed crosses a row of the torque table), where M(t) has kinks; the integrator
 * restarts there. A mount with an attachment (contract 10.6) gives its series pair's force:
 * the static pair's where the pair has neither damping nor a dynamic rate, else its node's
 * (solve/shock_node.c: the transmitted force with the dashpots, the node's x a state of the
 * integration when the pair is damped). */

/* rtol: an undamped or lightly damped powertrain rings for the whole event and BDF's phase
 * error grows with the steps: 1e-8 per step left 1e-5 over 0.4 s of an undamped pitch, so
 * the events run 100 times tighter (the contract asks 1e-6 against an independent
 * integration) */
#define EVENT_RTOL 1e-10
#define CREST_NEAR 0.8    /* refine a force crest at >= 0.8 of its running maximum */
#define REFINE_MAX 60
#define SEG_MAX 100000    /* kink boundaries kept per event, at most */

struct vo_events {
    size_t nev, n, nmt;
    vibopt_shock *w;            /* the workspace of the event being run (one of ws) */
    size_t ngroups;             /* the events' distinct operating points (contract 11.1) */
    vibopt_shock **ws;          /* per group: a workspace, one slot per event, planned on
                                 * the system linearised at that state */
    size_t *gload;              /* per group: its state (a load case; VO_NONE: none) */
    size_t *group;              /* per event: its group */
    vo_event_result *res;       /* nev */
    vo_event_mount *mounts;     /* nev x nmt */
    vo_event_body *bodies;      /* nev x nb */
    double *dstart, *kdyn;      /* nev x 3 nmt: start deflections, dynamic increments */
    double *cax;                /* 3 nmt: each axis' damping in the planned system (the
                                 * running event's row of cax_all) */
    double *cax_all;            /* nev x 3 nmt: the same per event, of its own state */
    vo_node *nodes;             /* nev x 3 nmt: each event's series-pair nodes as its run
                                 * left them (its workspace's hold the last run's) */
    double *fmax, *tfmax;       /* 3 nmt: running max |F| and its time */
    double *F0, *dF0, *F1, *dF1;  /* 3 nmt: F and F' at the step's ends */
    double *y, *yd;             /* 2 n + 3 nmt: dense state [q; v; x] and its derivative */
    const vibopt_problem *full; /* the laws (borrowed for the run and the rows) */
    size_t cur;                 /* event being run */
    int first;                  /* 1 before the first step of a run */
};

static size_t event_segments(const vo_event *e)
{
    size_t k = e->ntorque + e->nspeed + 3;
    if (e->kind == VO_EVENT_ORDER && e->ntorque > 1)
        k += e->nspeed * e->ntorque;
    return k > SEG_MAX + 3 ? SEG_MAX + 3 : k;
}

/* One workspace per distinct operating point of the events (each event's slot in its
 * group's workspace): the plan of one state's system does not touch another's. */
static int make_groups(vo_events *ev, const vibopt_problem *p, size_t segcap)
{
    ev->ws = calloc(ev->nev, sizeof *ev->ws);
    ev->gload = calloc(ev->nev, sizeof *ev->gload);
    ev->group = calloc(ev->nev, sizeof *ev->group);
    if (!ev->ws || !ev->gload || !ev->group)
        return 0;
    for (size_t i = 0; i < ev->nev; i++) {
        size_t g = 0;
        while (g < ev->ngroups && ev->gload[g] != p->events[i].op)
            g++;
        if (g == ev->ngroups) {
            ev->gload[g] = p->events[i].op;
            if (!(ev->ws[g] = vo_shock_create_slots(p, ev->nev, segcap)))
                return 0;
            vo_shock_force_integration(ev->ws[g], 1);
            ev->ngroups++;
        }
        ev->group[i] = g;
    }
    ev->w = ev->ws[0];
    return 1;
}

vo_events *vo_events_create(const vibopt_problem *p)
{
    if (!p || !p->nevents || !p->nbodies)
        return NULL;
    vo_events *ev = calloc(1, sizeof *ev);
    if (!ev)
        return NULL;
    ev->nev = p->nevents;
    ev->n = 6 * p->nbodies;
    ev->nmt = p->nmounts;
    size_t segcap = 4, m3 = 3 * (ev->nmt ? ev->nmt : 1);
    for (size_t i = 0; i < p->nevents; i++) {
        size_t k = event_segments(&p->events[i]);
        segcap = k > segcap ? k : segcap;
    }
    if (!make_groups(ev, p, segcap)) {
        vo_events_free(ev);
        return NULL;
    }
    ev->res = calloc(ev->nev, sizeof *ev->res);
    ev->mounts = calloc(ev->nev * (ev->nmt ? ev->nmt : 1), sizeof *ev->mounts);
    ev->bodies = calloc(ev->nev * p->nbodies, sizeof *ev->bodies);
    ev->nodes = calloc(ev->nev * m3, sizeof *ev->nodes);
    ev->dstart = calloc(3 * ev->nev * m3 + 8 * m3 + 4 * ev->n, sizeof(double));
    if (!ev->res || !ev->mounts || !ev->bodies || !ev->nodes || !ev->dstart) {
        vo_events_free(ev);
        return NULL;
    }
    ev->kdyn = ev->dstart + ev->nev * m3;
    ev->cax_all = ev->kdyn + ev->nev * m3;
    ev->cax = ev->cax_all;
    ev->fmax = ev->cax_all + ev->nev * m3;
    ev->tfmax = ev->fmax + m3;
    ev->F0 = ev->tfmax + m3;
    ev->dF0 = ev->F0 + m3;
    ev->F1 = ev->dF0 + m3;
    ev->dF1 = ev->F1 + m3;
    ev->y = ev->dF1 + m3;
    ev->yd = ev->y + 2 * ev->n + m3;
    for (size_t i = 0; i < ev->nev; i++) {
        ev->res[i].mounts = ev->mounts + i * ev->nmt;
        ev->res[i].bodies = ev->bodies + i * p->nbodies;
    }
    return ev;
}

void vo_events_free(vo_events *ev)
{
    if (!ev)
        return;
    for (size_t g = 0; ev->ws && g < ev->ngroups; g++)
        vibopt_shock_free(ev->ws[g]);
    free(ev->ws);
    free(ev->gload);
    free(ev->group);
    free(ev->res);
    free(ev->mounts);
    free(ev->bodies);
    free(ev->nodes);
    free(ev->dstart);
    free(ev);
}

const vo_event_result *vo_events_get(const vo_events *ev, size_t i)
{
    return ev && i < ev->nev ? &ev->res[i] : NULL;
}

/* ---- mount forces on the dense output ------------------------------------------------ */

/* Local deflection of mount m's axis a for the DOF vector x (n). */
static double axis_of(const vibopt_shock *w, const double *x, size_t m, size_t a)
{
    return vo_shock_axis(w, x, m, (int)a);
}

/* F (elastic + damping) of axis j = 3 m + a of event i for the state y = [q; v; x] and,
 * when yd = [v; v'; x'] is given, its rate *dF. A series pair (contract 10.6) gives its
 * pair's force: the static pair's, or its node's. */
static void axis_force(const vo_events *ev, size_t i, size_t j, const double *y,
                       const double *yd, double *F, double *dF)
{
    const vibopt_shock *w = ev->ws[ev->group[i]];
    const double *ds = ev->dstart + 3 * ev->nmt * i, *kd = ev->kdyn + 3 * ev->nmt * i;
    const double *cax = ev->cax_all + 3 * ev->nmt * i;
    size_t n = ev->n, m = j / 3, a = j % 3;
    const vo_mount *mt = &ev->full->mounts[m];
    double d = axis_of(w, y, m, a), dd = axis_of(w, y + n, m, a), kt;
    const vo_node *nd = vo_shock_node_of(w, m, (int)a);
    if (nd) {
        vo_node_eval e;
        nd = &ev->nodes[3 * ev->nmt * i + (size_t)(nd - w->node)];  /* event i's run */
        vo_shock_node_eval(w, ev->full, nd, d, dd, nd->ode ? y[2 * n + nd->ix] : 0, &e);
        *F = e.f;
        if (!yd)
            return;
        double xd = nd->ode ? yd[2 * n + nd->ix] : 0;
        /* the mount's side with the dense output's x': f = F + kd x + cm x' (e.f takes x'
         * from the balance, whose kb (d - x) loses digits to a stiff attachment) */
        if (nd->ode)
            *F = e.f + nd->cm * (xd - e.g);
        *dF = e.dfd * dd + e.dfv * axis_of(w, yd + n, m, a) + e.dfx * (nd->ode ? xd : 0);
        return;
    }
    *F = vo_attach_force(mt, (int)a, ds[j] + d, &kt, NULL) + kd[j] * d + cax[j] * dd;
    if (yd)
        *dF = (kt + kd[j]) * dd + cax[j] * axis_of(w, yd + n, m, a);
}

/* F and F' of every mount axis (yd NULL: F only) of event i. */
static void axis_forces(const vo_events *ev, size_t i, const double *y, const double *yd,
                        double *F, double *dF)
{
    for (size_t j = 0; j < 3 * ev->nmt; j++)
        axis_force(ev, i, j, y, yd, &F[j], yd ? &dF[j] : NULL);
}

static void note_force(vo_events *ev, size_t j, double F, double t)
{
    if (fabs(F) > ev->fmax[j]) {
        ev->fmax[j] = fabs(F);
        ev->tfmax[j] = t;
    }
}

static void forces_at(vo_events *ev, double t, double *F, double *dF)
{
    vo_shock_nl_dense(ev->w, t, 0, ev->y);
    vo_shock_nl_dense(ev->w, t, 1, ev->yd);
    axis_forces(ev, ev->cur, ev->y, ev->yd, F, dF);
}

/* The zero of axis j's F' in [a, b] (signs ga, gb differ), Illinois; notes |F| there. */
static void refine_force(vo_events *ev, size_t j, double a, double b, double ga, double gb)
{
    double tol = 1e-12 * fmax(fabs(b), b - a), c = b;
    int side = 0;
    for (int it = 0; it < REFINE_MAX && b - a > tol; it++) {
        c = b - gb * (b - a) / (gb - ga);
        if (!(c > a && c < b))
            c = 0.5 * (a + b);
        vo_shock_nl_dense(ev->w, c, 0, ev->y);
        vo_shock_nl_dense(ev->w, c, 1, ev->yd);
        double Fc, dFc;
        axis_force(ev, ev->cur, j, ev->y, ev->yd, &Fc, &dFc);
        note_force(ev, j, Fc, c);
        if (dFc == 0)
            break;
        if ((dFc > 0) == (ga > 0)) {
            a = c, ga = dFc;
            if (side == -1)
                gb *= 0.5;
            side = -1;
        } else {
            b = c, gb = dFc;
            if (side == 1)
                ga *= 0.5;
            side = 1;
        }
    }
}

static void on_step(void *ctx, double t0, double t1)
{
    vo_events *ev = ctx;
    size_t m3 = 3 * ev->nmt;
    if (ev->first) {
        forces_at(ev, t0, ev->F0, ev->dF0);
        for (size_t j = 0; j < m3; j++)
            note_force(ev, j, ev->F0[j], t0);
        ev->first = 0;
    }
    forces_at(ev, t1, ev->F1, ev->dF1);
    for (size_t j = 0; j < m3; j++) {
        note_force(ev, j, ev->F1[j], t1);
        double g0 = ev->dF0[j], g1 = ev->dF1[j];
        /* a crest (F' from + to -) of a positive F or a trough of a negative one */
        int crest = g0 > 0 && g1 < 0, trough = g0 < 0 && g1 > 0;
        double top = fmax(fabs(ev->F0[j]), fabs(ev->F1[j]));
        if ((crest || trough) && top >= CREST_NEAR * ev->fmax[j])
            refine_force(ev, j, t0, t1, g0, g1);
    }
    double *s = ev->F0;
    ev->F0 = ev->F1, ev->F1 = s;
    s = ev->dF0;
    ev->dF0 = ev->dF1, ev->dF1 = s;
}

/* ---- one event ---------------------------------------------------------------------- */

static double event_moment(const void *ctx, double t) { return vo_event_moment(ctx, t); }

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The segment boundaries of e in (0, duration) into w's segments. */
static void event_segments_set(vibopt_shock *w, const vo_event *e, size_t idx)
{
    w->seg = w->seg_all + idx * w->segcap;
    w->nseg = 0;
    size_t cap = w->segcap - 2, k = 0;
    double *b = malloc((cap + 1) * sizeof *b);
    if (b) {
        const double *xs = e->kind == VO_EVENT_TORQUE ? e->torque_x : e->speed_t;
        size_t nx = e->kind == VO_EVENT_TORQUE ? e->ntorque : e->nspeed;
        for (size_t i = 0; i < nx && k < cap; i++)
            b[k++] = xs[i];
        for (size_t i = 0; e->kind == VO_EVENT_ORDER && i + 1 < e->nspeed; i++) {
            double n0 = e->speed_n[i], n1 = e->speed_n[i + 1], h = e->speed_t[i + 1] - e->speed_t[i];
            for (size_t r = 0; n0 != n1 && r < e->ntorque && e->ntorque > 1 && k < cap; r++) {
                double x = e->torque_x[r];
                if ((x - n0) * (x - n1) < 0)
                    b[k++] = e->speed_t[i] + (x - n0) / (n1 - n0) * h;
            }
        }
        qsort(b, k, sizeof *b, cmp_double);
    }
    double t0 = 0;
    for (size_t i = 0; b && i < k; i++)
        if (b[i] > t0 && b[i] < e->duration) {
            vo_shock_add_seg(w, t0, b[i], 0, 1, 0, 0, 0, 0);
            t0 = b[i];
        }
    vo_shock_add_seg(w, t0, e->duration, 0, 1, 0, 0, 0, 0);
    free(b);
}

/* The response scale of e: the rotation a static moment of the table's largest size
 * would give about the crank axis at the lowest mode, times the body's mount radius. */
static double event_scale(const vibopt_shock *w, const vibopt_problem *p, const vo_event *e)
{
    double Tm = 0, w1 = w->cm->omega_min > 0 ? w->cm->omega_min : 1, Jc = 0;
    for (size_t i = 0; i < e->ntorque; i++)
        Tm = fmax(Tm, fabs(e->torque_m[i]));
    const double *ec = p->engine.crank_axis, *J = p->bodies[e->body].J;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            Jc += ec[r] * J[3 * r + c] * ec[c];
    double L = vo_body_mount_rms(p, e->body);
    double th = Jc > 0 ? Tm / (Jc * w1 * w1) : 0;
    return th * (L > 0 ? L : 1.0);
}

/* The dynamic increments of the shock rule at the start: (Re g(f1) - 1) k_t(d_s), Re g(f1)
 * the ratio of the planned rate to lin's on the axes with a dynamic form. */
static void event_kdyn(vo_events *ev, const vibopt_problem *lin, size_t idx)
{
    vibopt_shock *w = ev->w;
    double *kd = ev->kdyn + 3 * ev->nmt * idx;
    const double *ds = ev->dstart + 3 * ev->nmt * idx;
    for (size_t m = 0; m < ev->nmt; m++)
        for (size_t a = 0; a < 3; a++) {
            size_t j = 3 * m + a;
            const vo_mount *mt = &ev->full->mounts[m];
            double kl = lin->mounts[m].k[a], kt;
            kd[j] = 0;
            if (isnan(w->kplan[j]) || !(kl > 0) || vo_shock_node_of(w, m, (int)a))
                continue;
            vo_law_force(&mt->law[a], mt->k[a], ds[j], &kt);
            kd[j] = (w->kplan[j] / kl - 1) * kt;
        }
    /* a series pair's node: k_t is its mount's own tangent at its share of the start */
    for (size_t i = 0; i < w->nnode; i++) {
        vo_node *nd = &w->node[i];
        size_t j = 3 * nd->m + (size_t)nd->a;
        const vo_mount *mt = &ev->full->mounts[nd->m];
        double kl = lin->mounts[nd->m].k[nd->a], kt;
        nd->kd = 0;
        if (isnan(w->kplan[j]) || !(kl > 0))
            continue;
        vo_law_force(&mt->law[nd->a], mt->k[nd->a], nd->xop, &kt);
        nd->kd = (w->kplan[j] / kl - 1) * kt;
    }
    memcpy(w->kdyn, kd, 3 * ev->nmt * sizeof *kd);
    memcpy(ev->nodes + 3 * ev->nmt * idx, w->node, w->nnode * sizeof *w->node);
}

static void store_event(vo_events *ev, const vibopt_problem *plan, size_t idx)
{
    vibopt_shock *w = ev->w;
    const vibopt_shock_result *sr = &w->res[idx];
    vo_event_result *r = &ev->res[idx];
    r->max_travel_used = 0;
    for (size_t b = 0; b < w->nb; b++) {
        const vibopt_shock_body_peak *sb = &sr->bodies[b];
        vo_event_body *eb = &r->bodies[b];
        memcpy(eb->peak_translation, sb->peak_translation, sizeof eb->peak_translation);
        memcpy(eb->time_of_translation, sb->time_of_translation, sizeof eb->time_of_translation);
        memcpy(eb->peak_rotation, sb->peak_rotation, sizeof eb->peak_rotation);
        memcpy(eb->time_of_rotation, sb->time_of_rotation, sizeof eb->time_of_rotation);
    }
    for (size_t m = 0; m < ev->nmt; m++) {
        const vibopt_shock_mount_peak *sm = &sr->mounts[m];
        const vo_mount *mt = &plan->mounts[m];
        vo_event_mount *em = &r->mounts[m];
        for (size_t a = 0; a < 3; a++) {
            size_t j = 3 * m + a;
            em->start[a] = ev->dstart[3 * ev->nmt * idx + j];
            em->peak_force[a] = ev->fmax[j];
            em->time_of_force[a] = ev->tfmax[j];
            em->total_max[a] = em->start[a] + sm->max_deflection[a];
            em->total_min[a] = em->start[a] + sm->min_deflection[a];
            em->time_of_max[a] = sm->time_of_max[a];
            em->time_of_min[a] = sm->time_of_min[a];
            int hj = 0, hr = 0;
            double uj = mt->has_travel ? vo_travel_used(&mt->limits, (int)a, em->total_max[a], &hj) : 0;
            double ur = mt->has_travel ? vo_travel_used(&mt->limits, (int)a, em->total_min[a], &hr) : 0;
            int neg = hr && (!hj || -ur > uj);
            em->peak_travel_used[a] = neg ? ur : (hj ? uj : 0);
            em->time_of_travel[a] = neg ? em->time_of_min[a] : em->time_of_max[a];
            em->has_travel[a] = hj || hr;
            r->max_travel_used = fmax(r->max_travel_used, fabs(em->peak_travel_used[a]));
        }
    }
    r->steps = sr->steps;
    r->valid = 1;
}

static vibopt_status run_one(vo_events *ev, const vibopt_problem *full,
                             const vibopt_problem *lin, const vibopt_problem *plan,
                             const vibopt_static *stat, size_t idx, char *errmsg)
{
    const vo_event *e = &full->events[idx];
    vibopt_shock *w = ev->w = ev->ws[ev->group[idx]];   /* planned at the event's state */
    const double *qs = NULL;
    if (!w->planned)
        return vo_set_error(errmsg, VIBOPT_EARG, "event %s: its operating point %s has not "
                            "been planned", e->name, vo_state_name(full, e->op));
    ev->cax = ev->cax_all + 3 * ev->nmt * idx;
    for (size_t m = 0; m < ev->nmt; m++)
        for (size_t a = 0; a < 3; a++)
            ev->cax[3 * m + a] = plan->mounts[m].c[a];
    if (e->start != VO_NONE) {
        const vibopt_static_case *sc = stat ? vibopt_static_get(stat, e->start) : NULL;
        if (!sc || !sc->q)
            return vo_set_error(errmsg, VIBOPT_EARG, "event %s: the start load case '%s' has "
                                "not been solved", e->name, full->loads[e->start].name);
        qs = sc->q;
    }
    vo_shock_set_operating(w, full, qs);
    for (size_t m = 0; m < ev->nmt; m++)
        memcpy(ev->dstart + 3 * ev->nmt * idx + 3 * m, vo_shock_operating_deflection(w, m),
               3 * sizeof(double));
    memset(w->g, 0, ev->n * sizeof *w->g);
    for (size_t i = 0; i < 3; i++)
        w->g[6 * e->body + 3 + i] = full->engine.crank_axis[i];
    event_segments_set(w, e, idx);
    w->res[idx].t_end = e->duration;
    w->res[idx].dt_output = e->step;
    w->res[idx].integrated = 1;
    vo_shock_dynamic_rates(w, plan);
    event_kdyn(ev, lin, idx);
    for (size_t j = 0; j < 3 * ev->nmt; j++)
        ev->fmax[j] = ev->tfmax[j] = 0;
    ev->cur = idx;
    ev->first = 1;
    vo_shock_forcing fc = {event_moment, e, event_scale(w, full, e), 1, on_step, ev, EVENT_RTOL};
    vibopt_status st = vo_shock_nl_integrate(w, plan, idx, e->name, &fc);
    if (st != VIBOPT_OK)
        return vo_set_error(errmsg, st, "%s", vibopt_shock_errmsg(w));
    vo_shock_store_result(w, plan, idx);
    store_event(ev, plan, idx);
    ev->res[idx].t_end = e->duration;
    ev->res[idx].dt_output = e->step;
    return VIBOPT_OK;
}

vibopt_status vo_events_plan(vo_events *ev, const vibopt_problem *full, size_t state,
                             const vibopt_problem *plan, const vibopt_system *sys, char *errmsg)
{
    if (!ev || !full || full->nevents != ev->nev)
        return vo_set_error(errmsg, VIBOPT_EARG, "events: workspace does not match the problem");
    size_t g = 0;
    while (g < ev->ngroups && ev->gload[g] != state)
        g++;
    if (g == ev->ngroups)
        return vo_set_error(errmsg, VIBOPT_EARG, "events: none runs at %s",
                            vo_state_name(full, state));
    for (size_t i = 0; i < ev->nev; i++)
        if (ev->group[i] == g)
            ev->res[i].valid = 0;
    ev->full = full;
    vibopt_status st = vibopt_shock_plan(ev->ws[g], plan, sys);
    if (st != VIBOPT_OK)
        return vo_set_error(errmsg, st, "events: %s", vibopt_shock_errmsg(ev->ws[g]));
    return VIBOPT_OK;
}

vibopt_status vo_events_run_one(vo_events *ev, const vibopt_problem *lin,
                                const vibopt_problem *plan, const vibopt_static *stat,
                                size_t idx, char *errmsg)
{
    if (!ev || !ev->full || idx >= ev->nev)
        return vo_set_error(errmsg, VIBOPT_EARG, "events: not planned, or no event %zu", idx);
    return run_one(ev, ev->full, lin, plan, stat, idx, errmsg);
}

vibopt_status vo_events_run(vo_events *ev, const vibopt_problem *full, size_t state,
                            const vibopt_problem *lin, const vibopt_problem *plan,
                            const vibopt_system *sys, const vibopt_static *stat,
                            char *errmsg)
{
    vibopt_status st = vo_events_plan(ev, full, state, plan, sys, errmsg);
    for (size_t i = 0; st == VIBOPT_OK && i < ev->nev; i++)
        if (full->events[i].op == state)
            st = run_one(ev, full, lin, plan, stat, i, errmsg);
    return st;
}

/* ---- the time history ---------------------------------------------------------------- */

size_t vo_events_nrows(const vo_events *ev, size_t i)
{
    size_t nr = 0;
    if (ev && i < ev->nev && ev->res[i].valid)
        vo_shock_nl_rows(ev->ws[ev->group[i]], i, &nr);
    return nr;
}

void vo_events_row(const vo_events *ev, size_t i, size_t r, double *row)
{
    size_t nr, n = ev->n, m3 = 3 * ev->nmt;
    const vibopt_shock *w = ev->ws[ev->group[i]];
    const double *rows = vo_shock_nl_rows(w, i, &nr);
    const double *y = rows + r * (vo_shock_nl_width(w->nl) + 1) + 1;
    row[0] = y[-1];
    memcpy(row + 1, y, n * sizeof *row);
    const double *ds = ev->dstart + m3 * i;
    for (size_t m = 0; m < ev->nmt; m++)
        for (size_t a = 0; a < 3; a++)
            row[1 + n + 3 * m + a] = ds[3 * m + a] + axis_of(w, y, m, a);
    axis_forces(ev, i, y, NULL, row + 1 + n + m3, NULL);
    for (size_t j = 0; j < m3; j++)
        row[1 + n + m3 + j] = -row[1 + n + m3 + j];
}
