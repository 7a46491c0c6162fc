/* model/body.c: geometric facts of a body and its mounts that several stages need. */
#include <math.h>
#include "model/problem_impl.h"

double vo_body_mount_rms(const vibopt_problem *p, size_t b)
{
    const double *g = p->bodies[b].cog;
    double r2 = 0;
    size_t nm = 0;
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        if (m->body != b && m->to != b)
            continue;
        for (int a = 0; a < 3; a++)
            r2 += (m->pos[a] - g[a]) * (m->pos[a] - g[a]);
        nm++;
    }
    return nm ? sqrt(r2 / (double)nm) : 0.0;
}

double vo_travel_used(const vo_travel *t, int a, double d, int *has)
{
    double lim = d >= 0 ? t->hi[a] : -t->lo[a];
    *has = lim > 0;
    if (!(lim > 0))
        return 0.0;
    return d / lim; /* d < 0 gives a negative share: the negative side */
}

int vo_mount_compression(const vo_mount *m, int a)
{
    if (m->compression[a])
        return m->compression[a] < 0 ? -1 : 1;
    return a == 2 ? -1 : 0;
}

const char *vo_travel_side(const vo_mount *m, int a, double sign)
{
    int c = vo_mount_compression(m, a), s = sign < 0 ? -1 : 1;
    if (!c)
        return s < 0 ? "-" : "+";
    return c == s ? "compression" : "extension";
}

/* Orientation [a, b, c] whose u = Rz(c) Ry(b) e_x is e (a = 0: v stays horizontal). */
static void axis_orientation(const double e[3], double abc[3])
{
    abc[0] = 0;
    abc[1] = atan2(-e[2], hypot(e[0], e[1]));
    abc[2] = atan2(e[1], e[0]);
}

double vo_link_place(vo_body *b, vo_mount *from, vo_mount *to)
{
    const double *p0 = from->pos, *p1 = to->pos;
    double L = hypot(hypot(p1[0] - p0[0], p1[1] - p0[1]), p1[2] - p0[2]), e[3], T[9];
    if (!(L > 0))
        return 0;
    for (int i = 0; i < 3; i++) {
        e[i] = (p1[i] - p0[i]) / L;
        b->cog[i] = 0.5 * (p0[i] + p1[i]);
    }
    axis_orientation(e, from->orient);
    axis_orientation(e, to->orient);
    if (!b->link_rod)
        return L;
    vo_rotation(from->orient, T);
    double d[3] = {b->mass * VO_LINK_RADIUS * VO_LINK_RADIUS / 2, b->mass * L * L / 12,
                   b->mass * L * L / 12};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            b->J[3 * i + j] = T[3 * i + 0] * d[0] * T[3 * j + 0] +
                              T[3 * i + 1] * d[1] * T[3 * j + 1] +
                              T[3 * i + 2] * d[2] * T[3 * j + 2];
    return L;
}
