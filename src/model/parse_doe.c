/* model/parse_doe.c: the top-level `doe:` (contract 12.2) and `measured:` (contract 12.3). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

#define DOE_SAMPLES_MAX 1000000L    /* largest doe.samples */
#define DOE_GRID_MAX 1e6            /* largest factorial grid levels^n */
#define DOE_SOBOL_DIMS 40           /* GSL's Sobol dimensions */

static const char *const doe_keys[] = {"method", "samples", "levels", "seed", NULL};
static const char *const measured_keys[] = {"modes", NULL};
static const char *const mode_keys[] = {"frequency", "shape", NULL};

static const struct {
    const char *name;
    vo_doe_method method;
} methods[] = {{"lhs", VO_DOE_LHS}, {"sobol", VO_DOE_SOBOL}, {"factorial", VO_DOE_FACTORIAL}};

static vibopt_status parse_method(vo_pctx *c, struct fy_node *n, vo_doe *d)
{
    const char *s;
    size_t len;
    int has;
    VO_TRY(vo_pstr(c, n, "method", 0, &s, &len, &has));
    if (!has)
        return VIBOPT_OK;
    for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++)
        if (strlen(methods[i].name) == len && memcmp(methods[i].name, s, len) == 0) {
            d->method = methods[i].method;
            return VIBOPT_OK;
        }
    struct fy_node *k, *v = vo_pget(n, "method", &k);
    vo_ppush_key(c, "method", k);
    return vo_perr(c, v, "expected lhs, sobol or factorial, got '%.*s'",
                   (int)(len > 40 ? 40 : len), s);
}

/* The box's size for the method: sobol's dimension limit, the factorial grid's size. */
static vibopt_status check_size(vo_pctx *c, struct fy_node *n, const vo_doe *d, size_t nvars)
{
    if (d->method == VO_DOE_SOBOL && nvars > DOE_SOBOL_DIMS)
        return vo_perr(c, n, "method sobol takes at most %d design variables (GSL's Sobol "
                             "sequence), the design has %zu; use lhs", DOE_SOBOL_DIMS, nvars);
    if (d->method != VO_DOE_FACTORIAL)
        return VIBOPT_OK;
    double grid = pow((double)d->levels, (double)nvars);
    if (grid > DOE_GRID_MAX)
        return vo_perr(c, n, "a factorial of %zu levels over %zu design variables has %.4g "
                             "points (at most %.0f); use fewer levels or lhs", d->levels, nvars,
                       grid, DOE_GRID_MAX);
    return VIBOPT_OK;
}

static vibopt_status parse_doe_block(vo_pctx *c, struct fy_node *key, struct fy_node *n)
{
    vo_doe *d = &c->p->doe;
    long samples = 100, levels = 3, seed = 1;
    d->present = 1;
    d->method = VO_DOE_LHS;
    d->loc = vo_pnode_loc(c, n ? n : key);
    if (!c->p->design.present || c->p->design.nvars == 0)
        return vo_perr(c, key, "needs a design: block with variables (the box the design of "
                               "experiments samples)");
    if (!n || vo_pis_null(n)) {
        d->samples = (size_t)samples;
        d->levels = (size_t)levels;
        d->seed = (unsigned long)seed;
        return VIBOPT_OK;
    }
    VO_TRY(vo_pcheck_keys(c, n, doe_keys));
    VO_TRY(parse_method(c, n, d));
    VO_TRY(vo_pint(c, n, "samples", 1, DOE_SAMPLES_MAX, 0, &samples, NULL));
    VO_TRY(vo_pint(c, n, "levels", 2, 1000, 0, &levels, NULL));
    VO_TRY(vo_pint(c, n, "seed", 0, 4294967295L, 0, &seed, NULL));
    d->samples = (size_t)samples;
    d->levels = (size_t)levels;
    d->seed = (unsigned long)seed;
    return check_size(c, n, d, c->p->design.nvars);
}

/* ---- measured: ---------------------------------------------------------------------------- */

static vibopt_status parse_mode(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_measured_mode *m = &c->p->measured.modes[i];
    size_t ndof = 6 * c->p->nbodies;
    int has;
    VO_TRY(vo_pcheck_keys(c, item, mode_keys));
    VO_TRY(vo_pnum(c, item, "frequency", VO_Q_FREQUENCY, VO_REQ | VO_POS, &m->freq_hz, NULL));
    struct fy_node *k, *v = vo_pget(item, "shape", &k);
    if (!k)
        return VIBOPT_OK;
    if (!(m->shape = calloc(ndof ? ndof : 1, sizeof *m->shape)))
        return vo_pnomem(c);
    vo_pmark mk = vo_ppush_key(c, "shape", k);
    VO_TRY(vo_pvec_node(c, v, VO_Q_NONE, 0, ndof, m->shape));
    double ss = 0;
    for (size_t j = 0; j < ndof; j++)
        ss += m->shape[j] * m->shape[j];
    if (!(ss > 0))
        return vo_perr(c, v, "an all-zero shape has no MAC; give the measured components");
    vo_ppop(c, mk);
    (void)has;
    return VIBOPT_OK;
}

static vibopt_status parse_measured(vo_pctx *c, struct fy_node *key, struct fy_node *n)
{
    vo_measured *ms = &c->p->measured;
    if (!n || vo_pis_null(n))
        return vo_perr(c, key, "expected {modes: [{frequency: 6.3 Hz, shape: [...]}, ...]}");
    VO_TRY(vo_pcheck_keys(c, n, measured_keys));
    VO_TRY(vo_plist(c, n, "modes", VO_REQ, "measured mode", sizeof *ms->modes,
                    (void **)&ms->modes, &ms->nmodes, parse_mode));
    size_t with = 0, ndof = 6 * c->p->nbodies;
    for (size_t i = 0; i < ms->nmodes; i++)
        with += ms->modes[i].shape != NULL;
    struct fy_node *mk, *mv = vo_pget(n, "modes", &mk);
    vo_pmark m = vo_ppush_key(c, "modes", mk);
    if (ms->nmodes > ndof)
        return vo_perr(c, mv, "%zu measured modes, the model has %zu", ms->nmodes, ndof);
    if (with && with != ms->nmodes)
        return vo_perr(c, mv, "%zu of %zu measured modes have a shape: give every mode a "
                              "shape or none", with, ms->nmodes);
    vo_ppop(c, m);
    ms->has_shapes = with > 0;
    return VIBOPT_OK;
}

vibopt_status vo_parse_doe(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *k, *n = vo_pget(root, "doe", &k);
    if (k) {
        vo_pmark m = vo_ppush_key(c, "doe", k);
        VO_TRY(parse_doe_block(c, k, n));
        vo_ppop(c, m);
    }
    n = vo_pget(root, "measured", &k);
    if (k) {
        vo_pmark m = vo_ppush_key(c, "measured", k);
        VO_TRY(parse_measured(c, k, n));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

void vo_measured_free(vo_measured *m)
{
    for (size_t i = 0; m->modes && i < m->nmodes; i++)
        free(m->modes[i].shape);
    free(m->modes);
    m->modes = NULL;
    m->nmodes = 0;
}

int vo_measured_copy(vo_measured *c, const vo_measured *a, size_t ndof)
{
    c->modes = NULL;
    c->nmodes = 0;
    if (!a->modes)
        return 1;
    if (!(c->modes = calloc(a->nmodes ? a->nmodes : 1, sizeof *c->modes)))
        return 0;
    c->nmodes = a->nmodes;
    for (size_t i = 0; i < a->nmodes; i++) {
        c->modes[i].freq_hz = a->modes[i].freq_hz;
        if (!a->modes[i].shape)
            continue;
        if (!(c->modes[i].shape = malloc((ndof ? ndof : 1) * sizeof(double)))) {
            vo_measured_free(c);
            return 0;
        }
        memcpy(c->modes[i].shape, a->modes[i].shape, ndof * sizeof(double));
    }
    return 1;
}
