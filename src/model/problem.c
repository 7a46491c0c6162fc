/* model/problem.c: lifetime of vibopt_problem and small shared helpers (DOF labels, rotations). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"
#include "model/event.h"

const char *const vo_dof_names[6] = {"x", "y", "z", "rx", "ry", "rz"};

vibopt_problem *vibopt_problem_create(void)
{
    vibopt_problem *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->gravity[2] = -9.80665;
    p->engine.crank_axis[0] = 1.0;
    p->operating_point = VO_NONE;
    vo_units_init(&p->units); /* SI and degrees until a file says otherwise */
    return p;
}

static void free_design(vo_design *d)
{
    for (size_t i = 0; i < d->nvars; i++) {
        free(d->vars[i].name);
        free(d->vars[i].mounts);
        free(d->vars[i].signs);
    }
    free(d->vars);
    for (size_t i = 0; i < d->nparts; i++) {
        free(d->parts[i].name);
        for (int a = 0; a < 3; a++) {
            vo_law_free(&d->parts[i].law[a]);
            vo_dyn_free(&d->parts[i].dyn[a]);
        }
    }
    free(d->parts);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        free(d->terms[t].dofs);
    for (size_t c = 0; c < d->ncons; c++) {
        free(d->cons[c].dofs);
        free(d->cons[c].loads);
        free(d->cons[c].shocks);
        free(d->cons[c].events);
    }
    free(d->cons);
}

void vibopt_problem_free(vibopt_problem *p)
{
    if (!p)
        return;
    if (p->is_view) {
        /* a view owns only its mounts array; names and warnings belong to the original */
        free(p->mounts);
        free(p);
        return;
    }
    for (size_t i = 0; i < p->nwarnings; i++)
        free(p->warnings[i]);
    free(p->warnings);
    for (size_t i = 0; i < p->nmounts; i++) {
        free(p->mounts[i].name);
        for (int a = 0; a < 3; a++) {
            vo_law_free(&p->mounts[i].law[a]);
            vo_dyn_free(&p->mounts[i].dyn[a]);
        }
        vo_attach_free(&p->mounts[i].att);
    }
    free(p->mounts);
    free(p->file);
    free(p->name);
    for (size_t i = 0; i < p->nbodies; i++)
        free(p->bodies[i].name);
    free(p->bodies);
    for (size_t i = 0; i < p->nloads; i++)
        free(p->loads[i].name);
    free(p->loads);
    for (size_t i = 0; i < p->nshocks; i++) {
        free(p->shocks[i].name);
        free(p->shocks[i].file);
        free(p->shocks[i].table_t);
        free(p->shocks[i].table_a);
    }
    free(p->shocks);
    for (size_t i = 0; i < p->nharmonics; i++) {
        free(p->harmonics[i].name);
        free(p->harmonics[i].crank_speed);
        free(p->harmonics[i].crank_torque);
    }
    free(p->harmonics);
    free(p->engine.orders);
    free(p->engine.avoid);
    free_design(&p->design);
    vo_study_def_free(p->study);
    vo_event_list_free(p->events, p->nevents);
    vo_measured_free(&p->measured);
    free(p->text);
    vo_snapshot_free(p->snap);
    free(p);
}

vibopt_problem *vo_problem_view(const vibopt_problem *p)
{
    vibopt_problem *v = malloc(sizeof *v);
    if (!v)
        return NULL;
    *v = *p;
    v->is_view = 1;
    v->errmsg[0] = '\0';
    v->mounts = malloc((p->nmounts ? p->nmounts : 1) * sizeof *v->mounts);
    if (!v->mounts) {
        free(v);
        return NULL;
    }
    if (p->nmounts)
        memcpy(v->mounts, p->mounts, p->nmounts * sizeof *v->mounts);
    return v;
}

void vo_mount_take_part(vo_mount *m, const vo_part *q)
{
    memcpy(m->k, q->k, sizeof q->k);
    if (q->has_damping)
        memcpy(m->c, q->c, sizeof q->c);
    if (q->has_travel) {
        memcpy(m->travel, q->travel, sizeof q->travel);
        m->limits = q->limits;
        m->has_travel = 1;
    }
    if (q->has_curves) {
        memcpy(m->law, q->law, sizeof m->law);
        m->nonlinear = 0;
        for (int a = 0; a < 3; a++)
            m->nonlinear |= q->law[a].kind != VO_LAW_LINEAR;
    }
    if (q->has_dynamic) {
        /* the part's own loss: it replaces the mount's dynamic: and loss_factor */
        memcpy(m->dyn, q->dyn, sizeof m->dyn);
        m->dynamic = 1;
        m->eta = 0;
    }
    if (q->has_rotational)
        vo_mount_take_rotational(m, q);
    m->part = q->name;
}

void vo_mount_take_rotational(vo_mount *m, const vo_part *q)
{
    memcpy(m->kr, q->kr, sizeof m->kr);
    memcpy(m->cr, q->cr, sizeof m->cr);
    m->rotational = 0;
    for (int a = 0; a < 3; a++)
        m->rotational |= m->kr[a] != 0 || m->cr[a] != 0;
}

const char *vibopt_errmsg(const vibopt_problem *p) { return p ? p->errmsg : VO_NO_HANDLE; }
const char *vibopt_problem_name(const vibopt_problem *p)
{
    return !p ? NULL : p->name ? p->name : "";
}
size_t vibopt_problem_dofs(const vibopt_problem *p) { return p ? 6 * p->nbodies : 0; }
int vibopt_problem_has_design(const vibopt_problem *p) { return p ? p->design.present : 0; }

void vo_dof_label(const vibopt_problem *p, size_t dof, char *buf, size_t len)
{
    size_t b = dof / 6;
    const char *body = (b < p->nbodies && p->bodies[b].name) ? p->bodies[b].name : "?";
    snprintf(buf, len, "%s.%s", body, vo_dof_names[dof % 6]);
}

void vo_rotation(const double abc[3], double T[9])
{
    double ca = cos(abc[0]), sa = sin(abc[0]);
    double cb = cos(abc[1]), sb = sin(abc[1]);
    double cc = cos(abc[2]), sc = sin(abc[2]);
    /* T = Rz(c) * Ry(b) * Rx(a), row-major */
    T[0] = cc * cb;
    T[1] = cc * sb * sa - sc * ca;
    T[2] = cc * sb * ca + sc * sa;
    T[3] = sc * cb;
    T[4] = sc * sb * sa + cc * ca;
    T[5] = sc * sb * ca - cc * sa;
    T[6] = -sb;
    T[7] = cb * sa;
    T[8] = cb * ca;
}

void vo_study_def_free(vo_study_def *def)
{
    vo_study_def *d = def;
    if (!d)
        return;
    for (size_t i = 0; i < d->nvariants; i++) {
        free(d->variants[i].name);
        free(d->variants[i].text);
    }
    free(d->variants);
    free(d);
}

size_t vo_state_of(const vibopt_problem *p, const vo_state_ref *r)
{
    return r && r->given ? r->load : p->operating_point;
}

const char *vo_state_name(const vibopt_problem *p, size_t load)
{
    return load < p->nloads ? p->loads[load].name : "none";
}

int vo_problem_has_states(const vibopt_problem *p)
{
    size_t top = p->operating_point;
    if (vo_state_of(p, &p->modes_op) != top)
        return 1;
    for (size_t i = 0; i < p->nshocks; i++)
        if (vo_state_of(p, &p->shocks[i].op) != top)
            return 1;
    for (size_t i = 0; i < p->nharmonics; i++)
        if (vo_state_of(p, &p->harmonics[i].op) != top)
            return 1;
    return 0;
}
