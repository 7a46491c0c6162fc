/* model/design.c: the design section's constraint list. */
#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"

const vo_constraint *vo_design_constraint(const vo_design *d, vibopt_cons kind)
{
    for (size_t i = 0; i < d->ncons; i++)
        if (d->cons[i].kind == kind)
            return &d->cons[i];
    return NULL;
}

vo_constraint *vo_design_add_constraint(vo_design *d, vibopt_cons kind)
{
    vo_constraint *c = realloc(d->cons, (d->ncons + 1) * sizeof *c);
    if (!c)
        return NULL;
    d->cons = c;
    size_t at = d->ncons;
    while (at > 0 && c[at - 1].kind > kind) /* the objective reads the kinds in order */
        at--;
    memmove(c + at + 1, c + at, (d->ncons - at) * sizeof *c);
    memset(c + at, 0, sizeof *c);
    c[at].kind = kind;
    c[at].load = c[at].shock = c[at].harmonic = VO_NONE;
    d->ncons++;
    return &c[at];
}
