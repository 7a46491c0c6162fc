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
