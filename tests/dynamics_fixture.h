/* dynamics_fixture.h: problems built in code for the shock, harmonic and bench programs. */
#ifndef VO_DYNAMICS_FIXTURE_H
#define VO_DYNAMICS_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"

static inline char *fx_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* A problem with nb bodies and nm mounts, all zeroed; names "b0".., "m0".. */
static inline vibopt_problem *fx_problem(size_t nb, size_t nm)
{
    vibopt_problem *p = vibopt_problem_create();
    p->name = fx_strdup("fixture");
    p->nbodies = nb;
    p->nmounts = nm;
    p->bodies = calloc(nb, sizeof *p->bodies);
    p->mounts = calloc(nm ? nm : 1, sizeof *p->mounts);
    for (size_t i = 0; i < nb; i++) {
        char nmb[32];
        snprintf(nmb, sizeof nmb, "b%zu", i);
        p->bodies[i].name = fx_strdup(nmb);
    }
    for (size_t i = 0; i < nm; i++) {
        char nmb[32];
        snprintf(nmb, sizeof nmb, "m%zu", i);
        p->mounts[i].name = fx_strdup(nmb);
        p->mounts[i].to = VO_GROUND;
    }
    return p;
}

static inline void fx_body(vibopt_problem *p, size_t i, const char *name, double mass,
                           double cx, double cy, double cz, double Ixx, double Iyy, double Izz)
{
    vo_body *b = &p->bodies[i];
    free(b->name);
    b->name = fx_strdup(name);
    b->mass = mass;
    b->cog[0] = cx;
    b->cog[1] = cy;
    b->cog[2] = cz;
    memset(b->J, 0, sizeof b->J);
    b->J[0] = Ixx;
    b->J[4] = Iyy;
    b->J[8] = Izz;
}

static inline void fx_mount(vibopt_problem *p, size_t i, const char *name, size_t body,
                            const double pos[3], const double k[3], const double c[3])
{
    vo_mount *m = &p->mounts[i];
    free(m->name);
    m->name = fx_strdup(name);
    m->body = body;
    m->to = VO_GROUND;
    for (int a = 0; a < 3; a++) {
        m->pos[a] = pos[a];
        m->k[a] = k[a];
        m->c[a] = c ? c[a] : 0;
    }
}

static inline vo_shock *fx_add_shock(vibopt_problem *p, const char *name, vo_pulse pulse,
                                     double peak, double duration, double dx, double dy,
                                     double dz, int input_force)
{
    p->shocks = realloc(p->shocks, (p->nshocks + 1) * sizeof *p->shocks);
    vo_shock *s = &p->shocks[p->nshocks++];
    memset(s, 0, sizeof *s);
    s->name = fx_strdup(name);
    s->pulse = pulse;
    s->peak = peak;
    s->duration = duration;
    double n = sqrt(dx * dx + dy * dy + dz * dz);
    s->dir[0] = dx / n;
    s->dir[1] = dy / n;
    s->dir[2] = dz / n;
    s->input_force = input_force;
    return s;
}

static inline vo_harmonic *fx_add_harmonic(vibopt_problem *p, const char *name, size_t body,
                                           double f0, double f1, size_t points)
{
    p->harmonics = realloc(p->harmonics, (p->nharmonics + 1) * sizeof *p->harmonics);
    vo_harmonic *h = &p->harmonics[p->nharmonics++];
    memset(h, 0, sizeof *h);
    h->name = fx_strdup(name);
    h->body = body;
    h->range[0] = f0;
    h->range[1] = f1;
    h->points = points;
    h->kind = VO_HARM_FORCE;
    return h;
}

/* The engine of the brief: 250 kg, 4 mounts at (+-0.25, +-0.2, -0.1) m, kx = ky = 150e3,
 * kz = 300e3 N/m, about 2% damping (c = 2 zeta sqrt(k m / 4) per axis). */
static inline vibopt_problem *fx_engine(void)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "engine", 250, 0, 0, 0, 45, 80, 110);
    const char *names[4] = {"front-left", "front-right", "rear-left", "rear-right"};
    const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, 1, -1};
    for (size_t i = 0; i < 4; i++) {
        double pos[3] = {0.25 * sx[i], 0.2 * sy[i], -0.1};
        double k[3] = {150e3, 150e3, 300e3}, c[3];
        for (int a = 0; a < 3; a++)
            c[a] = 2 * 0.02 * sqrt(k[a] * 250.0 / 4);
        fx_mount(p, i, names[i], 0, pos, k, c);
        p->mounts[i].has_travel = 1;
        p->mounts[i].travel[0] = p->mounts[i].travel[1] = 9e-3;
        p->mounts[i].travel[2] = 6e-3;
    }
    fx_add_shock(p, "vertical-shock", VO_PULSE_HALF_SINE, 10 * 9.80665, 0.010, 0, 0, 1, 0);
    vo_harmonic *h = fx_add_harmonic(p, "unbalance", 0, 0.5, 15, 300);
    h->kind = VO_HARM_UNBALANCE;
    h->unbalance[0] = h->unbalance[1] = 0.2533;
    h->dir[2] = 1;
    return p;
}

#endif
