/* python/capi_new.c: the by-name problem calls of the Python module (get, set, set_text, add,
 * remove, text, write, variables) and its tolerance Monte Carlo, in one place. TEMPORARY
 * stand-in until the library's by-name API (vibopt_problem_get & co.) and its in-memory
 * Monte Carlo are merged: numbers of mounts through vibopt_problem_mount_get/_set, the
 * Monte Carlo through a run pipeline without a directory; everything else says it is not
 * available yet. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "module.h"

const int vp_capi_stub = 1;

static _Thread_local char msg_buf[1024];

static vibopt_status fail(vibopt_status st, const char *fmt, const char *arg)
{
    snprintf(msg_buf, sizeof msg_buf, fmt, arg);
    return st;
}

const char *vp_msg(const vibopt_problem *p)
{
    return msg_buf[0] ? msg_buf : vibopt_errmsg(p);
}

/* a mount's numbers by the key's last part, in order */
typedef struct mount_field {
    const char *name;
    vibopt_mount_param first;
    size_t n;
} mount_field;

static const mount_field fields[] = {
    {"position", VIBOPT_MOUNT_X, 3},       {"orientation", VIBOPT_MOUNT_A, 3},
    {"stiffness", VIBOPT_MOUNT_KU, 3},     {"damping", VIBOPT_MOUNT_CU, 3},
    {"loss_factor", VIBOPT_MOUNT_LOSS_FACTOR, 1}, {"travel", VIBOPT_MOUNT_TRAVEL_U, 3},
};

/* "mounts[NAME].FIELD" -> mount index and field; VIBOPT_EARG otherwise */
static vibopt_status parse_key(const vibopt_problem *p, const char *key, size_t *m,
                               const mount_field **f)
{
    msg_buf[0] = '\0';
    const char *open = strchr(key, '['), *close = open ? strchr(open, ']') : NULL;
    if (!open || !close || close[1] != '.' || strncmp(key, "mounts", (size_t)(open - key)) ||
        open - key != 6) {
        if (open && (!strncmp(key, "bodies[", 7) || !strncmp(key, "load_cases[", 11)))
            return fail(VIBOPT_EARG, "%s: not available before the library's by-name API "
                                     "is merged (this build reads mount numbers only)", key);
        return fail(VIBOPT_EARG, "%s: unknown key (expected mounts[NAME].FIELD)", key);
    }
    char name[256];
    size_t len = (size_t)(close - open - 1);
    if (len >= sizeof name)
        return fail(VIBOPT_EARG, "%s: name too long", key);
    memcpy(name, open + 1, len);
    name[len] = '\0';
    *m = vibopt_problem_find(p, VIBOPT_MOUNTS, name);
    if (*m == VIBOPT_NOT_FOUND)
        return fail(VIBOPT_EARG, "%s: no mount of that name", key);
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        if (!strcmp(close + 2, fields[i].name)) {
            *f = &fields[i];
            return VIBOPT_OK;
        }
    return fail(VIBOPT_EARG, "%s: not available before the library's by-name API is merged "
                             "(mount numbers: position, orientation, stiffness, damping, "
                             "loss_factor, travel)", key);
}

vibopt_status vp_get(const vibopt_problem *p, const char *key, double *v, size_t cap,
                     size_t *count)
{
    size_t m;
    const mount_field *f;
    vibopt_status st = parse_key(p, key, &m, &f);
    if (st != VIBOPT_OK)
        return st;
    for (size_t i = 0; i < f->n && i < cap; i++)
        v[i] = vibopt_problem_mount_get(p, m, (vibopt_mount_param)(f->first + i));
    *count = f->n;
    return VIBOPT_OK;
}

vibopt_status vp_set(vibopt_problem *p, const char *key, const double *v, size_t n)
{
    size_t m;
    const mount_field *f;
    vibopt_status st = parse_key(p, key, &m, &f);
    if (st != VIBOPT_OK)
        return st;
    if (n != f->n) {
        snprintf(msg_buf, sizeof msg_buf, "%s: %zu numbers expected, %zu given", key, f->n, n);
        return VIBOPT_EARG;
    }
    double old[3];
    for (size_t i = 0; i < n; i++)
        old[i] = vibopt_problem_mount_get(p, m, (vibopt_mount_param)(f->first + i));
    for (size_t i = 0; i < n; i++) {
        st = vibopt_problem_mount_set(p, m, (vibopt_mount_param)(f->first + i), v[i]);
        if (st != VIBOPT_OK) {   /* p unchanged: the numbers set so far back */
            snprintf(msg_buf, sizeof msg_buf, "%s: %s", key, vibopt_errmsg(p));
            for (size_t k = 0; k < i; k++)
                vibopt_problem_mount_set(p, m, (vibopt_mount_param)(f->first + k), old[k]);
            return st;
        }
    }
    return VIBOPT_OK;
}

static vibopt_status not_yet(const char *what)
{
    return fail(VIBOPT_EARG, "%s: not available before the library's by-name API is merged",
                what);
}

vibopt_status vp_set_text(vibopt_problem *p, const char *key, const char *yaml)
{
    (void)p, (void)yaml;
    return not_yet(key);
}

char *vp_get_text(const vibopt_problem *p, const char *key)
{
    (void)p;
    not_yet(key);
    return NULL;
}

vibopt_status vp_add(vibopt_problem *p, vibopt_item what, const char *yaml)
{
    (void)p, (void)what, (void)yaml;
    return not_yet("add");
}

vibopt_status vp_remove(vibopt_problem *p, vibopt_item what, const char *name)
{
    (void)p, (void)what;
    return not_yet(name);
}

char *vp_text(const vibopt_problem *p)
{
    (void)p;
    not_yet("text");
    return NULL;
}

vibopt_status vp_write(const vibopt_problem *p, const char *path)
{
    (void)p;
    return not_yet(path);
}

vibopt_status vp_variable_set(vibopt_problem *p, size_t i, double value)
{
    (void)p, (void)i, (void)value;
    return not_yet("variable_set");
}

double vp_variable_get(const vibopt_problem *p, size_t i)
{
    (void)p, (void)i;
    not_yet("variable_get");
    return 0.0 / 0.0;
}

void vp_free(void *ptr) { free(ptr); }

/* --- the tolerance Monte Carlo: a run pipeline of the design as written, no directory ---- */

struct vp_mc {
    vibopt_pipeline *pl;
};

vp_mc *vp_mc_run(const vibopt_problem *p, size_t samples, unsigned long seed, int jobs,
                 vibopt_status *st, char *msg, size_t len)
{
    if (samples || seed) {
        *st = VIBOPT_EARG;
        snprintf(msg, len, "tolerances: samples= and seed= need the library's in-memory Monte "
                           "Carlo (not merged yet); the file's values are used without them");
        return NULL;
    }
    vp_mc *mc = calloc(1, sizeof *mc);
    vibopt_pipeline_cfg cfg = {0};
    cfg.analyze_only = 1;
    cfg.no_plots = 1;
    cfg.jobs = jobs;
    if (!mc || !(mc->pl = vibopt_pipeline_create(p, &cfg))) {
        free(mc);
        *st = VIBOPT_ENOMEM;
        snprintf(msg, len, "out of memory");
        return NULL;
    }
    *st = vibopt_pipeline_run(mc->pl);
    const vibopt_run *run = vibopt_pipeline_get(mc->pl);
    if (run && run->robustness) {
        *st = VIBOPT_OK;   /* the pipeline's "no results directory" after a good run */
        return mc;
    }
    if (run && !run->robustness) {
        *st = VIBOPT_EARG;
        snprintf(msg, len, "%s: no tolerances: section (nothing to sample)",
                 vibopt_problem_name(p));
    } else {
        snprintf(msg, len, "%s", vibopt_pipeline_errmsg(mc->pl));
    }
    vp_mc_free(mc);
    return NULL;
}

const vibopt_robustness *vp_mc_get(const vp_mc *mc)
{
    return vibopt_pipeline_get(mc->pl)->robustness;
}

void vp_mc_free(vp_mc *mc)
{
    if (mc)
        vibopt_pipeline_free(mc->pl);
    free(mc);
}
