/* solve/states.c: the set of operating states of a design, one equilibrium per load case. */
#include <stdio.h>
#include <stdlib.h>
#include "solve/states.h"

struct vo_states {
    size_t n, cap;
    vo_state *st;
};

static int has_load(const vo_states *s, size_t load)
{
    return vo_states_index(s, load) != VO_NONE;
}

vibopt_status vo_states_add(vo_states *s, const vibopt_problem *p, size_t load)
{
    if (has_load(s, load))
        return VIBOPT_OK;
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 4;
        vo_state *st = realloc(s->st, cap * sizeof *st);
        if (!st)
            return VIBOPT_ENOMEM;
        s->st = st;
        s->cap = cap;
    }
    vo_state *x = &s->st[s->n];
    x->load = load;
    x->view = NULL;
    x->q = NULL;
    /* none needs a view only where the design's own header says another operating point */
    x->op = load != VO_NONE || p->operating_point != VO_NONE ? vo_operating_create(p) : NULL;
    if ((load != VO_NONE || p->operating_point != VO_NONE) && !x->op)
        return VIBOPT_ENOMEM;
    s->n++;
    return VIBOPT_OK;
}

vo_states *vo_states_create(const vibopt_problem *p)
{
    vo_states *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    int ok = vo_states_add(s, p, vo_state_of(p, &p->modes_op)) == VIBOPT_OK &&
             vo_states_add(s, p, p->operating_point) == VIBOPT_OK;
    for (size_t i = 0; ok && i < p->nshocks; i++)
        ok = vo_states_add(s, p, vo_state_of(p, &p->shocks[i].op)) == VIBOPT_OK;
    for (size_t i = 0; ok && i < p->nharmonics; i++)
        ok = vo_states_add(s, p, vo_state_of(p, &p->harmonics[i].op)) == VIBOPT_OK;
    if (!ok) {
        vo_states_free(s);
        return NULL;
    }
    return s;
}

void vo_states_free(vo_states *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->n; i++)
        vo_operating_free(s->st[i].op);
    free(s->st);
    free(s);
}

vibopt_status vo_states_run(vo_states *s, const vibopt_problem *p, int warm, char *msg,
                            size_t len)
{
    for (size_t i = 0; i < s->n; i++) {
        vo_state *x = &s->st[i];
        x->view = NULL;
        x->q = NULL;
        if (!x->op) {   /* none on a design without operating point: the design itself */
            x->view = p;
            continue;
        }
        vibopt_status st = vo_operating_run_at(x->op, p, x->load, warm, msg, len);
        if (st != VIBOPT_OK)
            return st;
        x->view = vo_operating_view(x->op);
        x->q = x->load != VO_NONE ? vo_operating_q(x->op) : NULL;
    }
    return VIBOPT_OK;
}

void vo_states_forget(vo_states *s)
{
    for (size_t i = 0; s && i < s->n; i++)
        if (s->st[i].op)
            vo_operating_forget(s->st[i].op);
}

size_t vo_states_count(const vo_states *s) { return s ? s->n : 0; }

const vo_state *vo_states_at(const vo_states *s, size_t i)
{
    return s && i < s->n ? &s->st[i] : NULL;
}

size_t vo_states_index(const vo_states *s, size_t load)
{
    for (size_t i = 0; s && i < s->n; i++)
        if (s->st[i].load == load)
            return i;
    return VO_NONE;
}

const vo_state *vo_states_get(const vo_states *s, size_t load)
{
    size_t i = vo_states_index(s, load);
    return i == VO_NONE || !s->st[i].view ? NULL : &s->st[i];
}
