/* python/capi_new.c: the by-name problem calls of the Python module (get, set, set_text, add,
 * remove, text, write, design variables) and its tolerance Monte Carlo, in one place: thin
 * forwarders to libvibopt's vibopt_problem_get & co. and vibopt_montecarlo_*. */
#include <stdio.h>
#include <stdlib.h>
#include "module.h"

const char *vp_msg(const vibopt_problem *p) { return vibopt_errmsg(p); }

vibopt_status vp_get(const vibopt_problem *p, const char *key, double *v, size_t cap,
                     size_t *count)
{
    return vibopt_problem_get(p, key, v, cap, count);
}

vibopt_status vp_set(vibopt_problem *p, const char *key, const double *v, size_t n)
{
    return vibopt_problem_set(p, key, v, n);
}

vibopt_status vp_set_text(vibopt_problem *p, const char *key, const char *yaml)
{
    return vibopt_problem_set_text(p, key, yaml);
}

char *vp_get_text(const vibopt_problem *p, const char *key)
{
    return vibopt_problem_get_text(p, key);
}

vibopt_status vp_add(vibopt_problem *p, vibopt_item what, const char *yaml)
{
    return vibopt_problem_add(p, what, yaml);
}

vibopt_status vp_remove(vibopt_problem *p, vibopt_item what, const char *name)
{
    return vibopt_problem_remove(p, what, name);
}

char *vp_text(const vibopt_problem *p) { return vibopt_problem_text(p); }

vibopt_status vp_write(const vibopt_problem *p, const char *path)
{
    return vibopt_problem_write(p, path);
}

vibopt_status vp_variable_set(vibopt_problem *p, size_t i, double value)
{
    return vibopt_problem_variable_set(p, i, value);
}

double vp_variable_get(const vibopt_problem *p, size_t i)
{
    return vibopt_problem_variable_get(p, i);
}

void vp_free(void *ptr) { vibopt_free(ptr); }

/* --- the tolerance Monte Carlo ----------------------------------------------------------- */

struct vp_mc {
    vibopt_montecarlo *mc;
};

vp_mc *vp_mc_run(const vibopt_problem *p, size_t samples, unsigned long seed, int jobs,
                 vibopt_status *st, char *msg, size_t len)
{
    vp_mc *h = calloc(1, sizeof *h);
    if (!h || !(h->mc = vibopt_montecarlo_create(p, NULL))) {
        free(h);
        *st = VIBOPT_ENOMEM;
        snprintf(msg, len, "out of memory");
        return NULL;
    }
    if ((*st = vibopt_montecarlo_set(h->mc, samples, seed)) == VIBOPT_OK)
        *st = vibopt_montecarlo_run(h->mc, jobs);
    if (*st == VIBOPT_OK)
        return h;
    snprintf(msg, len, "%s", vibopt_montecarlo_errmsg(h->mc));
    vp_mc_free(h);
    return NULL;
}

const vibopt_robustness *vp_mc_get(const vp_mc *mc) { return vibopt_montecarlo_get(mc->mc); }

void vp_mc_free(vp_mc *mc)
{
    if (mc)
        vibopt_montecarlo_free(mc->mc);
    free(mc);
}
