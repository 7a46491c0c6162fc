/* model/parse.c: the .problem reader: YAML/JSON document, top level, bodies, mounts, loads,
 * shocks and harmonics (design and engine are in parse_design.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

static const char *const top_keys[] = {"vibopt", "name",      "units",  "gravity",
                                       "bodies", "mounts",    "loads",  "shocks",
                                       "harmonics", "engine", "design", "study",
                                       "operating_point", "tolerances", "robust", "links",
                                       "spec_frequencies", "events",
                                       "dynamic_amplitude", "modes",
                                       "sensitivity", "doe", "measured",
                                       "export", NULL};

/* ---- units, version, name ---------------------------------------------------------------- */

static const char *const units_keys[] = {"length", "mass", "force", "moment", "stiffness",
                                         "rotational_stiffness", "damping", "inertia",
                                         "acceleration", "time", "frequency", "angle",
                                         "unbalance", "rotational_damping", NULL};

static vibopt_status parse_units(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *k, *n = vo_pget(root, "units", &k);
    void *it = NULL;
    struct fy_node_pair *pr;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "units", k);
    VO_TRY(vo_pcheck_keys(c, n, units_keys));
    while ((pr = fy_node_mapping_iterate(n, &it)) != NULL) {
        char key[32], err[VO_UNITS_ERR_MAX];
        size_t klen, len;
        const char *ks = fy_node_get_scalar(fy_node_pair_key(pr), &klen), *s;
        struct fy_node *v = vo_pderef(fy_node_pair_value(pr));
        snprintf(key, sizeof key, "%.*s", (int)klen, ks);
        vo_pmark mk = vo_ppush_key(c, key, fy_node_pair_key(pr));
        VO_TRY(vo_pscalar(c, v, "a unit", &s, &len));
        if (vo_units_set_default(&c->units, vo_quantity_from_key(key), s, len, err) != VIBOPT_OK)
            return vo_perr(c, v, "%s", err);
        vo_ppop(c, mk);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static vibopt_status parse_version(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *k, *n = vo_pget(root, "vibopt", &k);
    const char *s;
    size_t len;
    double v;
    if (!k)
        return vo_perr(c, root, "missing required key 'vibopt' (the format version: write "
                                "'vibopt: 1' at the top of the file)");
    vo_pmark m = vo_ppush_key(c, "vibopt", k);
    VO_TRY(vo_pscalar(c, n, "the format version 1", &s, &len));
    if (!vo_units_number(s, len, &v) || v != 1)
        return vo_perr(c, n, "unsupported format version '%.*s' (this vibopt reads version 1)",
                       (int)(len > 20 ? 20 : len), s);
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static vibopt_status parse_name(vo_pctx *c, struct fy_node *root)
{
    const char *s;
    size_t len;
    int has;
    VO_TRY(vo_pstr(c, root, "name", 0, &s, &len, &has));
    if (!has) {
        /* default: the file name without directory and extension */
        const char *base = strrchr(c->file, '/');
        base = base ? base + 1 : c->file;
        const char *dot = strrchr(base, '.');
        s = base;
        len = (dot && dot != base) ? (size_t)(dot - base) : strlen(base);
        if (!vo_psafe_name(s, len))
            return VO_ERR(c->p, VIBOPT_EINPUT,
                          "%s:1:1: name: the file name gives the problem name '%.*s', which is "
                          "not a safe results directory name (letters, digits, '.', '_', '-'; "
                          "not starting with '.'); set name: explicitly",
                          c->file, (int)(len > 64 ? 64 : len), s);
    } else if (!vo_psafe_name(s, len)) {
        struct fy_node *k, *v = vo_pget(root, "name", &k);
        vo_ppush_key(c, "name", k);
        return vo_perr(c, v,
                       "expected a safe results directory name (letters, digits, '.', '_', '-'; "
                       "at most %d; not starting with '.'), got '%.*s'",
                       VO_NAME_MAX, (int)(len > 64 ? 64 : len), s);
    }
    c->p->name = malloc(len + 1);
    if (!c->p->name)
        return vo_pnomem(c);
    memcpy(c->p->name, s, len);
    c->p->name[len] = '\0';
    return VIBOPT_OK;
}

static vibopt_status parse_gravity(vo_pctx *c, struct fy_node *root)
{
    int has;
    double *g = c->p->gravity;
    VO_TRY(vo_pvec(c, root, "gravity", VO_Q_ACCELERATION, 0, 3, g, &has));
    if (has) {
        struct fy_node *k;
        vo_pget(root, "gravity", &k);
        c->p->gravity_loc = vo_pnode_loc(c, k);
    }
    if (has && g[0] == 0 && g[1] == 0 && g[2] == 0) {
        struct fy_node *k, *v = vo_pget(root, "gravity", &k);
        vo_ppush_key(c, "gravity", k);
        return vo_perr(c, v, "must not be zero (the default is [0, 0, -9.80665] m/s^2)");
    }
    return VIBOPT_OK;
}

/* ---- bodies ------------------------------------------------------------------------------ */

static const char *const body_keys[] = {"name", "mass", "cog", "inertia", "inertia_tensor", NULL};
static vibopt_status parse_body(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_body *b = &c->p->bodies[i];
    b->loc = vo_pnode_loc(c, item);
    VO_TRY(vo_pcheck_keys(c, item, body_keys));
    VO_TRY(vo_pname(c, item, "name", c->p->bodies, i, sizeof *b, "body"));
    if (strcmp(b->name, "ground") == 0) {
        struct fy_node *k, *v = vo_pget(item, "name", &k);
        vo_ppush_key(c, "name", k);
        return vo_perr(c, v, "'ground' is reserved for the fixed end of mounts");
    }
    VO_TRY(vo_pnum(c, item, "mass", VO_Q_MASS, VO_REQ | VO_POS, &b->mass, NULL));
    VO_TRY(vo_pvec(c, item, "cog", VO_Q_LENGTH, VO_REQ, 3, b->cog, NULL));
    return vo_parse_inertia(c, item, b->J);
}

/* ---- mounts ------------------------------------------------------------------------------ */

static const char *const mount_keys[] = {"name",      "body",        "to",
                                         "position",  "orientation", "stiffness",
                                         "damping",   "loss_factor", "travel",
                                         "part",      "curves",      "dynamic",
                                         "rotational_stiffness",    "rotational_damping",
                                         "compression", "attachment",
                                         NULL};

/* body: a body name (default: the only body). */
static vibopt_status parse_body_ref(vo_pctx *c, struct fy_node *item, size_t *body, int *has)
{
    const vibopt_problem *p = c->p;
    int h;
    *body = VO_NONE;
    VO_TRY(vo_pref(c, item, "body", "body", p->bodies, p->nbodies, sizeof *p->bodies,
                   c->nbodies_written == 1 ? 0 : VO_REQ, body, &h));
    if (!h && c->nbodies_written == 1)
        *body = 0;
    if (has)
        *has = h;
    return VIBOPT_OK;
}

static vibopt_status parse_mount_to(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    const vibopt_problem *p = c->p;
    const char *s;
    size_t len;
    int has;
    mt->to = VO_GROUND;
    VO_TRY(vo_pstr(c, item, "to", 0, &s, &len, &has));
    if (!has || (len == 6 && memcmp(s, "ground", 6) == 0))
        return VIBOPT_OK;
    VO_TRY(vo_pref(c, item, "to", "body", p->bodies, p->nbodies, sizeof *p->bodies, 0, &mt->to,
                   NULL));
    if (mt->to == mt->body) {
        struct fy_node *k, *v = vo_pget(item, "to", &k);
        vo_ppush_key(c, "to", k);
        return vo_perr(c, v, "must be ground or another body, got the mount's own body '%s'",
                       p->bodies[mt->body].name);
    }
    return VIBOPT_OK;
}

static vibopt_status parse_mount(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_mount *mt = &c->p->mounts[i];
    mt->loc = vo_pnode_loc(c, item);
    VO_TRY(vo_pcheck_keys(c, item, mount_keys));
    VO_TRY(vo_pname(c, item, "name", c->p->mounts, i, sizeof *mt, "mount"));
    VO_TRY(parse_body_ref(c, item, &mt->body, NULL));
    VO_TRY(parse_mount_to(c, item, mt));
    VO_TRY(vo_pvec(c, item, "position", VO_Q_LENGTH, VO_REQ, 3, mt->pos, NULL));
    VO_TRY(vo_pvec(c, item, "orientation", VO_Q_ANGLE, 0, 3, mt->orient, NULL));
    return vo_parse_mount_props(c, item, mt);
}

/* ---- loads ------------------------------------------------------------------------------- */

static vibopt_status key_err(vo_pctx *c, struct fy_node *item, const char *key, const char *msg);

static const char *const load_keys[] = {"name", "gravity", "body", "force", "moment",
                                        "crank_torque", "at", NULL};

/* crank_torque: a non-zero moment about the crank axis (its sign says which way). */
static vibopt_status parse_crank_torque(vo_pctx *c, struct fy_node *item, vo_load *ld, int *has)
{
    VO_TRY(vo_pnum(c, item, "crank_torque", VO_Q_MOMENT, 0, &ld->crank_torque, has));
    if (*has && ld->crank_torque == 0)
        return key_err(c, item, "crank_torque", "must not be zero (leave the key out)");
    if (*has && !c->has_engine)
        return key_err(c, item, "crank_torque", VO_NEEDS_ENGINE);
    return VIBOPT_OK;
}

static vibopt_status parse_load(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_load *ld = &c->p->loads[i];
    int has_f, has_m, has_t;
    ld->loc = vo_pnode_loc(c, item);
    ld->body = VO_NONE;
    VO_TRY(vo_pcheck_keys(c, item, load_keys));
    VO_TRY(vo_pname(c, item, "name", c->p->loads, i, sizeof *ld, "load"));
    VO_TRY(vo_pbool(c, item, "gravity", &ld->gravity, NULL));
    VO_TRY(vo_pvec(c, item, "force", VO_Q_FORCE, 0, 3, ld->force, &has_f));
    VO_TRY(vo_pvec(c, item, "moment", VO_Q_MOMENT, 0, 3, ld->moment, &has_m));
    memcpy(ld->moment_written, ld->moment, sizeof ld->moment_written);
    VO_TRY(parse_crank_torque(c, item, ld, &has_t));
    VO_TRY(vo_pvec(c, item, "at", VO_Q_LENGTH, 0, 3, ld->at, &ld->has_at));
    if (has_f || has_m) {
        if (c->nbodies_written > 1 && !vo_pget(item, "body", NULL))
            return vo_perr(c, item,
                           "missing required key 'body' (the body the force/moment acts on)");
        return parse_body_ref(c, item, &ld->body, NULL);
    }
    struct fy_node *k;
    /* a crank torque alone acts on body, else on the engine block's body (resolved once
     * the engine block is read: resolve_crank_torques) */
    if (has_t && vo_pget(item, "body", NULL))
        VO_TRY(parse_body_ref(c, item, &ld->body, NULL));
    else if (vo_pget(item, "body", &k), k) {
        VO_TRY(parse_body_ref(c, item, &ld->body, NULL));
        vo_ppush_key(c, "body", k);
        return vo_perr(c, k, "a body is given but no force or moment acts on it");
    }
    if (vo_pget(item, "at", &k), k) {
        vo_ppush_key(c, "at", k);
        return vo_perr(c, k, "'at' is the point of a force, but no force is given");
    }
    if (has_t)
        return VIBOPT_OK;
    if (!ld->gravity)
        return vo_perr(c, item, "a load needs gravity: true and/or a body with force, moment "
                                "or crank_torque");
    return VIBOPT_OK;
}

/* Each crank_torque becomes a moment about the engine block's crank axis (default x) on
 * the load's body (default the engine block's body, default the first body). The reader
 * takes the engine block after the loads, so this runs once it is read. */
static void resolve_crank_torques(vibopt_problem *p)
{
    for (size_t i = 0; i < p->nloads; i++) {
        vo_load *ld = &p->loads[i];
        if (ld->crank_torque == 0)
            continue;
        if (ld->body == VO_NONE)
            ld->body = p->engine.body;
        for (int j = 0; j < 3; j++)
            ld->moment[j] += ld->crank_torque * p->engine.crank_axis[j];
    }
}

/* operating_point: LOADCASE, the load case whose equilibrium the linear analyses use. */
static vibopt_status parse_operating_point(vo_pctx *c, struct fy_node *root)
{
    vibopt_problem *p = c->p;
    struct fy_node *k;
    int has;
    p->operating_point = VO_NONE;
    VO_TRY(vo_pref(c, root, "operating_point", "load case", p->loads, p->nloads,
                   sizeof *p->loads, 0, &p->operating_point, &has));
    if (has) {
        vo_pget(root, "operating_point", &k);
        p->operating_point_loc = vo_pnode_loc(c, k);
    }
    return VIBOPT_OK;
}

/* An analysis' own operating_point: LOADCASE or none (contract 11.1) in map; absent: the
 * top-level one. */
static vibopt_status parse_state_ref(vo_pctx *c, struct fy_node *map, vo_state_ref *r)
{
    vibopt_problem *p = c->p;
    struct fy_node *k, *v = vo_pget(map, "operating_point", &k);
    const char *s;
    size_t len;
    int has;
    r->given = 0;
    if (!k)
        return VIBOPT_OK;
    r->given = 1;
    r->loc = vo_pnode_loc(c, k);
    if (v && fy_node_is_scalar(v) && (s = fy_node_get_scalar(v, &len)) && len == 4 &&
        memcmp(s, "none", 4) == 0) {
        r->load = VO_NONE;
        return VIBOPT_OK;
    }
    return vo_pref(c, map, "operating_point", "load case (or none)", p->loads, p->nloads,
                   sizeof *p->loads, 0, &r->load, &has);
}

/* modes: {operating_point: ...}: the state of the modes, centres of stiffness, TRA and
 * the objective's modal terms (contract 11.1). */
static const char *const modes_keys[] = {"operating_point", NULL};

static vibopt_status parse_modes(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *k, *n = vo_pget(root, "modes", &k);
    char d[96];
    c->p->modes_op.given = 0;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "modes", k);
    if (!n || !fy_node_is_mapping(n))
        return vo_perr(c, n ? n : k, "expected a mapping {operating_point: LOADCASE}, got %s",
                       vo_pdescribe(n, d, sizeof d));
    VO_TRY(vo_pcheck_keys(c, n, modes_keys));
    VO_TRY(parse_state_ref(c, n, &c->p->modes_op));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* ---- shocks ------------------------------------------------------------------------------ */

static const char *const shock_keys[] = {"name", "pulse", "peak", "duration", "direction",
                                         "input", "t_end", "step", "file", "operating_point", NULL};

static const struct {
    const char *name;
    vo_pulse pulse;
} pulses[] = {{"half-sine", VO_PULSE_HALF_SINE},
              {"rectangular", VO_PULSE_RECTANGULAR},
              {"triangular", VO_PULSE_TRIANGULAR},
              {"sawtooth", VO_PULSE_SAWTOOTH},
              {"table", VO_PULSE_TABLE}};

static vibopt_status parse_pulse(vo_pctx *c, struct fy_node *item, vo_shock *s)
{
    const char *t;
    size_t len;
    VO_TRY(vo_pstr(c, item, "pulse", VO_REQ, &t, &len, NULL));
    for (size_t i = 0; i < sizeof pulses / sizeof pulses[0]; i++)
        if (strlen(pulses[i].name) == len && memcmp(pulses[i].name, t, len) == 0) {
            s->pulse = pulses[i].pulse;
            return VIBOPT_OK;
        }
    struct fy_node *k, *v = vo_pget(item, "pulse", &k);
    vo_ppush_key(c, "pulse", k);
    return vo_perr(c, v,
                   "expected half-sine, rectangular, triangular, sawtooth or table, got '%.*s'",
                   (int)(len > 40 ? 40 : len), t);
}

static vibopt_status parse_input(vo_pctx *c, struct fy_node *item, vo_shock *s)
{
    const char *t;
    size_t len;
    int has;
    VO_TRY(vo_pstr(c, item, "input", 0, &t, &len, &has));
    if (!has || (len == 4 && memcmp(t, "base", 4) == 0))
        return VIBOPT_OK;
    if (len == 5 && memcmp(t, "force", 5) == 0) {
        s->input_force = 1;
        return VIBOPT_OK;
    }
    struct fy_node *k, *v = vo_pget(item, "input", &k);
    vo_ppush_key(c, "input", k);
    return vo_perr(c, v, "expected base or force, got '%.*s'", (int)(len > 40 ? 40 : len), t);
}

/* An error at key of item (which must be present). */
static vibopt_status key_err(vo_pctx *c, struct fy_node *item, const char *key, const char *msg)
{
    struct fy_node *k;
    vo_pget(item, key, &k);
    vo_ppush_key(c, key, k);
    return vo_perr(c, k, "%s", msg);
}

static vibopt_status parse_pulse_shape(vo_pctx *c, struct fy_node *item, vo_shock *s)
{
    struct fy_node *k;
    if (s->pulse == VO_PULSE_TABLE) {
        if (vo_pget(item, "peak", &k), k)
            return key_err(c, item, "peak", "not allowed with pulse: table (the table gives it)");
        if (vo_pget(item, "duration", &k), k)
            return key_err(c, item, "duration",
                           "not allowed with pulse: table (the table gives it)");
        struct fy_node *f = vo_pget(item, "file", &k);
        if (!k)
            return vo_perr(c, item, "missing required key 'file' (the CSV of pulse: table)");
        vo_pmark m = vo_ppush_key(c, "file", k);
        VO_TRY(vo_parse_shock_table(c, f, s));
        vo_ppop(c, m);
        return VIBOPT_OK;
    }
    if (vo_pget(item, "file", &k), k)
        return key_err(c, item, "file", "only allowed with pulse: table");
    VO_TRY(vo_pnum(c, item, "peak", VO_Q_ACCELERATION, VO_REQ | VO_POS, &s->peak, NULL));
    return vo_pnum(c, item, "duration", VO_Q_TIME, VO_REQ | VO_POS, &s->duration, NULL);
}

static vibopt_status parse_shock(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_shock *s = &c->p->shocks[i];
    int has_end, has_dt;
    s->loc = vo_pnode_loc(c, item);
    VO_TRY(vo_pcheck_keys(c, item, shock_keys));
    VO_TRY(vo_pname(c, item, "name", c->p->shocks, i, sizeof *s, "shock"));
    VO_TRY(parse_pulse(c, item, s));
    VO_TRY(parse_pulse_shape(c, item, s));
    VO_TRY(vo_pdir(c, item, "direction", VO_REQ, s->dir, NULL));
    VO_TRY(parse_input(c, item, s));
    VO_TRY(vo_pnum(c, item, "t_end", VO_Q_TIME, VO_POS, &s->t_end, &has_end));
    VO_TRY(vo_pnum(c, item, "step", VO_Q_TIME, VO_POS, &s->dt, &has_dt));
    if (has_end && s->t_end < s->duration)
        return key_err(c, item, "t_end", "must not be shorter than the pulse duration");
    if (has_end && has_dt && s->dt > s->t_end)
        return key_err(c, item, "step", "must not be longer than t_end");
    return parse_state_ref(c, item, &s->op);
}

/* ---- harmonics --------------------------------------------------------------------------- */

static const char *const harmonic_keys[] = {"name",   "body",  "unbalance", "direction", "force",
                                            "moment", "at",    "range",     "points",
                                            "order",  "speed", "crank_torque",
                                            "operating_point", NULL};

static vibopt_status parse_unbalance(vo_pctx *c, struct fy_node *item, vo_harmonic *h)
{
    struct fy_node *k, *u = vo_pget(item, "unbalance", &k);
    vo_pmark m = vo_ppush_key(c, "unbalance", k);
    h->kind = VO_HARM_UNBALANCE;
    if (u && fy_node_is_sequence(u)) {
        VO_TRY(vo_pvec_node(c, u, VO_Q_UNBALANCE, VO_NONNEG, 2, h->unbalance));
    } else {
        VO_TRY(vo_pnum_node(c, u, VO_Q_UNBALANCE, VO_NONNEG, &h->unbalance[0]));
        h->unbalance[1] = h->unbalance[0];
    }
    if (h->unbalance[0] == 0 && h->unbalance[1] == 0)
        return vo_perr(c, u, "must not be zero");
    vo_ppop(c, m);
    return vo_pdir(c, item, "direction", VO_REQ, h->dir, NULL);
}

static vibopt_status parse_excitation(vo_pctx *c, struct fy_node *item, vo_harmonic *h)
{
    struct fy_node *ku, *kf, *km, *kd;
    int has_f, has_m;
    vo_pget(item, "unbalance", &ku);
    vo_pget(item, "force", &kf);
    vo_pget(item, "moment", &km);
    vo_pget(item, "direction", &kd);
    if (ku && (kf || km))
        return key_err(c, item, kf ? "force" : "moment",
                       "give either unbalance (with direction) or force/moment, not both");
    if (!ku && !kf && !km && h->ncrank) {
        h->kind = VO_HARM_FORCE;   /* a crank torque alone */
        return kd ? key_err(c, item, "direction", "only used with unbalance") : VIBOPT_OK;
    }
    if (!ku && !kf && !km)
        return vo_perr(c, item,
                       "missing required key 'unbalance' (or 'force'/'moment'/'crank_torque')");
    if (ku)
        return parse_unbalance(c, item, h);
    if (kd)
        return key_err(c, item, "direction",
                       "only used with unbalance (force and moment are vectors)");
    h->kind = VO_HARM_FORCE;
    VO_TRY(vo_pvec(c, item, "force", VO_Q_FORCE, 0, 3, h->force, &has_f));
    VO_TRY(vo_pvec(c, item, "moment", VO_Q_MOMENT, 0, 3, h->moment, &has_m));
    for (int i = 0; i < 3; i++)
        if (h->force[i] != 0 || h->moment[i] != 0 || h->ncrank)
            return VIBOPT_OK;
    return key_err(c, item, kf ? "force" : "moment", "force and moment are all zero");
}

static vibopt_status parse_harmonic(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_harmonic *h = &c->p->harmonics[i];
    long points = 200;
    h->loc = vo_pnode_loc(c, item);
    VO_TRY(vo_pcheck_keys(c, item, harmonic_keys));
    VO_TRY(vo_pname(c, item, "name", c->p->harmonics, i, sizeof *h, "harmonic"));
    VO_TRY(parse_body_ref(c, item, &h->body, NULL));
    VO_TRY(vo_pint(c, item, "points", 2, 1000000, 0, &points, NULL));
    h->points = (size_t)points;
    VO_TRY(vo_parse_harmonic_sweep(c, item, h));
    VO_TRY(parse_excitation(c, item, h));
    VO_TRY(vo_pvec(c, item, "at", VO_Q_LENGTH, 0, 3, h->at, &h->has_at));
    return parse_state_ref(c, item, &h->op);
}

/* ---- operating states the objective cannot follow (contract 11.1) ----------------------- */

/* 1 when the objective evaluates shock i: a shock_deflection term or constraint, a travel
 * constraint naming it, or the tolerance Monte Carlo (its shock rows take every shock). */
static int objective_uses_shock(const vibopt_problem *p, size_t i)
{
    const vo_design *d = &p->design;
    const vo_term *t = &d->terms[VIBOPT_TERM_SHOCK_DEFLECTION];
    if (p->tol.present || (d->present && t->enabled && (t->shock == VO_NONE || t->shock == i)))
        return 1;
    for (size_t k = 0; d->present && k < d->ncons; k++) {
        const vo_constraint *c = &d->cons[k];
        if (c->kind == VIBOPT_CONS_SHOCK_DEFLECTION && (c->shock == VO_NONE || c->shock == i))
            return 1;
        for (size_t j = 0; c->kind == VIBOPT_CONS_TRAVEL && j < c->nshocks; j++)
            if (c->shocks[j] == i)
                return 1;
    }
    return 0;
}

/* 1 when the objective sweeps harmonic i: the transmissibility or isolation term, or a
 * transmitted_force constraint naming it. */
static int objective_uses_harmonic(const vibopt_problem *p, size_t i)
{
    const vo_design *d = &p->design;
    const vo_term *t = &d->terms[VIBOPT_TERM_TRANSMISSIBILITY];
    const vo_term *iso = &d->terms[VIBOPT_TERM_ISOLATION];
    size_t ih = iso->harmonic < p->nharmonics ? iso->harmonic : p->nharmonics == 1 ? 0 : VO_NONE;
    if (!d->present)
        return 0;
    if ((t->enabled && (t->harmonic == VO_NONE || t->harmonic == i)) || (iso->enabled && ih == i))
        return 1;
    for (size_t k = 0; k < d->ncons; k++)
        if (d->cons[k].kind == VIBOPT_CONS_TRANSMITTED_FORCE && d->cons[k].harmonic == i)
            return 1;
    return 0;
}

/* The error at list[i].operating_point (or, when the item inherits the top-level one, at
 * modes.operating_point): the objective runs its shocks and sweeps at the modes' state. */
static vibopt_status state_err(vo_pctx *c, struct fy_node *root, const char *list, size_t i,
                               const vo_state_ref *r, const char *what)
{
    const vibopt_problem *p = c->p;
    size_t ms = vo_state_of(p, &p->modes_op);
    const char *mname = ms == VO_NONE ? "none" : p->loads[ms].name;
    struct fy_node *k, *n = vo_pget(root, r->given ? list : "modes", &k);
    vo_ppush_key(c, r->given ? list : "modes", k);
    if (r->given) {
        struct fy_node *item = vo_pderef(fy_node_sequence_get_by_index(n, (int)i));
        vo_ppush_index(c, i, item);
        n = item;
    }
    vo_pget(n, "operating_point", &k);
    vo_ppush_key(c, "operating_point", k);
    return vo_perr(c, k, "the design's objective (or the tolerance Monte Carlo) evaluates %s "
                   "'%s' at the modes' operating point (%s), not at its own (%s); give both "
                   "the same operating point", what, list[0] == 's'
                   ? p->shocks[i].name : p->harmonics[i].name, mname,
                   vo_state_of(p, r) == VO_NONE ? "none" : p->loads[vo_state_of(p, r)].name);
}

static vibopt_status check_objective_states(vo_pctx *c, struct fy_node *root)
{
    const vibopt_problem *p = c->p;
    size_t ms = vo_state_of(p, &p->modes_op);
    for (size_t i = 0; i < p->nshocks; i++)
        if (vo_state_of(p, &p->shocks[i].op) != ms && objective_uses_shock(p, i))
            return state_err(c, root, "shocks", i, &p->shocks[i].op, "shock");
    for (size_t i = 0; i < p->nharmonics; i++)
        if (vo_state_of(p, &p->harmonics[i].op) != ms && objective_uses_harmonic(p, i))
            return state_err(c, root, "harmonics", i, &p->harmonics[i].op, "harmonic");
    return VIBOPT_OK;
}

/* ---- document ---------------------------------------------------------------------------- */

vibopt_status vo_parse_root(vo_pctx *c, struct fy_node *root)
{
    vibopt_problem *p = c->p;
    struct fy_node *k, *n;
    char d[96];
    c->loc = vo_pnode_loc(c, root);
    if (!fy_node_is_mapping(root))
        return vo_perr(c, root, "expected a mapping starting with 'vibopt: 1', got %s",
                       vo_pdescribe(root, d, sizeof d));
    VO_TRY(vo_pcheck_keys(c, root, top_keys));
    VO_TRY(parse_version(c, root));
    VO_TRY(parse_units(c, root));
    VO_TRY(parse_name(c, root));
    VO_TRY(parse_gravity(c, root));
    c->has_engine = (vo_pget(root, "engine", &k), k != NULL);
    VO_TRY(vo_plist(c, root, "bodies", VO_REQ, "body", sizeof *p->bodies, (void **)&p->bodies,
                    &p->nbodies, parse_body));
    c->nbodies_written = p->nbodies;
    struct fy_node *design_key, *design = vo_pget(root, "design", &design_key);
    vo_parse_design_defaults(&p->design, &p->engine);
    if (design_key) {
        vo_pmark m = vo_ppush_key(c, "design", design_key);
        VO_TRY(vo_parse_catalogue(c, design));
        vo_ppop(c, m);
    }
    VO_TRY(vo_plist(c, root, "mounts", VO_REQ, "mount", sizeof *p->mounts, (void **)&p->mounts,
                    &p->nmounts, parse_mount));
    VO_TRY(vo_parse_links(c, root));
    VO_TRY(vo_parse_dynamic_amplitude(c, root));
    VO_TRY(vo_plist(c, root, "loads", 0, "load", sizeof *p->loads, (void **)&p->loads,
                    &p->nloads, parse_load));
    VO_TRY(parse_operating_point(c, root));
    VO_TRY(parse_modes(c, root));
    VO_TRY(vo_plist(c, root, "shocks", 0, "shock", sizeof *p->shocks, (void **)&p->shocks,
                    &p->nshocks, parse_shock));
    VO_TRY(vo_parse_attach_shocks(c));
    VO_TRY(vo_plist(c, root, "harmonics", 0, "harmonic", sizeof *p->harmonics,
                    (void **)&p->harmonics, &p->nharmonics, parse_harmonic));
    if ((n = vo_pget(root, "engine", &k)), k) {
        vo_pmark m = vo_ppush_key(c, "engine", k);
        VO_TRY(vo_parse_engine(c, n));
        vo_ppop(c, m);
    }
    resolve_crank_torques(p);
    VO_TRY(vo_parse_events(c, root));
    if (design_key) {
        vo_pmark m = vo_ppush_key(c, "design", design_key);
        VO_TRY(vo_parse_design(c, design));
        vo_ppop(c, m);
    }
    if ((n = vo_pget(root, "study", &k)), k) {
        vo_pmark m = vo_ppush_key(c, "study", k);
        VO_TRY(vo_parse_study(c, n ? n : k));
        vo_ppop(c, m);
    }
    VO_TRY(vo_parse_robust(c, root));
    VO_TRY(vo_parse_spec_frequencies(c, root));
    VO_TRY(vo_parse_sensitivity(c, root));
    VO_TRY(vo_parse_doe(c, root));
    VO_TRY(vo_parse_export(c, root));
    return check_objective_states(c, root);
}

