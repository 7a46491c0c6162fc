/* tu.h: test helpers that build problems in code, independent of the parser. */
#ifndef VO_TU_H
#define VO_TU_H

#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"

static inline char *tu_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    memcpy(d, s, n);
    return d;
}

/* A problem with nb bodies, nm mounts and one gravity load case, all zeroed. */
static inline vibopt_problem *tu_problem(size_t nb, size_t nm)
{
    vibopt_problem *p = vibopt_problem_create();
    p->name = tu_strdup("test");
    p->file = tu_strdup("test.problem");
    p->nbodies = nb;
    p->nmounts = nm;
    p->bodies = calloc(nb, sizeof *p->bodies);
    p->mounts = calloc(nm, sizeof *p->mounts);
    p->nloads = 1;
    p->loads = calloc(1, sizeof *p->loads);
    p->loads[0].name = tu_strdup("weight");
    p->loads[0].gravity = 1;
    p->loads[0].body = VO_NONE;
    return p;
}

static inline void tu_body(vibopt_problem *p, size_t i, const char *name, double m,
                           double cx, double cy, double cz, double Ixx, double Iyy, double Izz)
{
    vo_body *b = &p->bodies[i];
    b->name = tu_strdup(name);
    b->mass = m;
    b->cog[0] = cx;
    b->cog[1] = cy;
    b->cog[2] = cz;
    memset(b->J, 0, sizeof b->J);
    b->J[0] = Ixx;
    b->J[4] = Iyy;
    b->J[8] = Izz;
}

static inline void tu_mount(vibopt_problem *p, size_t i, const char *name, size_t body,
                            size_t to, double x, double y, double z, double ku, double kv,
                            double kw)
{
    vo_mount *m = &p->mounts[i];
    m->name = tu_strdup(name);
    m->body = body;
    m->to = to;
    m->pos[0] = x;
    m->pos[1] = y;
    m->pos[2] = z;
    m->k[0] = ku;
    m->k[1] = kv;
    m->k[2] = kw;
}

/* The handbook's prism (section 8.3.1): 1000 kg on four springs in the COG plane. */
static inline vibopt_problem *tu_prism(void)
{
    vibopt_problem *p = tu_problem(1, 4);
    tu_body(p, 0, "prism", 1000, 0, 0, 0, 10, 20, 30);
    const double xy[4][2] = {{1, 2}, {1, -2}, {-1, 2}, {-1, -2}};
    const char *names[4] = {"p1", "p2", "p3", "p4"};
    for (size_t i = 0; i < 4; i++)
        tu_mount(p, i, names[i], 0, VO_GROUND, xy[i][0], xy[i][1], 0, 10000, 20000, 30000);
    return p;
}

#endif
