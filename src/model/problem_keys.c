/* model/problem_keys.c: every numeric model quantity by key ("mounts[front-left].stiffness"):
 * the key table, checked get and set, design variables by index, and the snapshot that tells
 * the text writer (model/problem_text.c) which values changed since the problem was read. */
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/blas.h"
#include "model/problem_impl.h"
#include "model/problem_keys.h"
#include "model/ypath.h"

/* --- the snapshot ---------------------------------------------------------------------------- */

struct vo_snapshot {
    size_t nb, nm, nl;
    vo_body *bodies;      /* shallow copies: values only, no pointer is followed */
    vo_mount *mounts;
    vo_load *loads;
    size_t *part;         /* per mount: index of its catalogue part, VO_NONE for none */
    vo_tolerances tol;
    double gravity[3];
};

static size_t part_index(const vibopt_problem *p, const vo_mount *m)
{
    for (size_t j = 0; m->part && j < p->design.nparts; j++)
        if (!strcmp(p->design.parts[j].name, m->part))
            return j;
    return VO_NONE;
}

void vo_snapshot_free(struct vo_snapshot *s)
{
    if (!s)
        return;
    free(s->bodies), free(s->mounts), free(s->loads), free(s->part);
    free(s);
}

static void *dup_n(const void *src, size_t n, size_t size)
{
    void *d = malloc(n ? n * size : 1);
    if (d && n)
        memcpy(d, src, n * size);
    return d;
}

struct vo_snapshot *vo_snapshot_take(const vibopt_problem *p)
{
    struct vo_snapshot *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->nb = p->nbodies, s->nm = p->nmounts, s->nl = p->nloads;
    s->bodies = dup_n(p->bodies, s->nb, sizeof *s->bodies);
    s->mounts = dup_n(p->mounts, s->nm, sizeof *s->mounts);
    s->loads = dup_n(p->loads, s->nl, sizeof *s->loads);
    s->part = malloc((s->nm ? s->nm : 1) * sizeof *s->part);
    if (!s->bodies || !s->mounts || !s->loads || !s->part) {
        vo_snapshot_free(s);
        return NULL;
    }
    for (size_t m = 0; m < s->nm; m++)
        s->part[m] = part_index(p, &p->mounts[m]);
    s->tol = p->tol;
    memcpy(s->gravity, p->gravity, sizeof s->gravity);
    return s;
}

struct vo_snapshot *vo_snapshot_copy(const struct vo_snapshot *o)
{
    if (!o)
        return NULL;
    struct vo_snapshot *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    *s = *o;
    s->bodies = dup_n(o->bodies, o->nb, sizeof *s->bodies);
    s->mounts = dup_n(o->mounts, o->nm, sizeof *s->mounts);
    s->loads = dup_n(o->loads, o->nl, sizeof *s->loads);
    s->part = dup_n(o->part, o->nm, sizeof *s->part);
    if (!s->bodies || !s->mounts || !s->loads || !s->part) {
        vo_snapshot_free(s);
        return NULL;
    }
    return s;
}

/* --- the key table --------------------------------------------------------------------------- */

/* A body that a link: makes (its mass, COG and inertia follow from the link's ends). */
static int is_link_body(const vibopt_problem *p, size_t b)
{
    for (size_t m = 0; m < p->nmounts; m++)
        if (p->mounts[m].link_end && p->mounts[m].body == b)
            return 1;
    return 0;
}

/* The values of row r of item i of p into v (r->n of them). */
static void row_get(const vo_key_row *r, const vibopt_problem *p, size_t i, double *v);

#define ERR(p, ...) VO_ERR(p, VIBOPT_EARG, __VA_ARGS__)

static vibopt_status check_tensor(vibopt_problem *p, const char *key, const double *J)
{
    double A[9], w[3], big = 0;
    for (int k = 0; k < 9; k++)
        big = fmax(big, fabs(J[k]));
    for (int a = 0; a < 3; a++)
        for (int b = a + 1; b < 3; b++)
            if (fabs(J[3 * a + b] - J[3 * b + a]) > 1e-9 * big)
                return ERR(p, "%s: the inertia tensor must be symmetric, got [%d][%d] = %g but "
                              "[%d][%d] = %g", key, a, b, J[3 * a + b], b, a, J[3 * b + a]);
    memcpy(A, J, sizeof A);
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 3, A, 3, w) != 0 || !isfinite(w[2]))
        return ERR(p, "%s: cannot compute the principal moments of inertia", key);
    if (!(w[2] > 0) || !(w[0] > 1e-9 * w[2]))
        return ERR(p, "%s: the inertia tensor must be positive definite, got principal "
                      "moments %.6g, %.6g, %.6g kg m^2", key, w[0], w[1], w[2]);
    if (w[0] + w[1] < w[2] * (1 - 1e-9))
        return ERR(p, "%s: principal moments %.6g, %.6g, %.6g kg m^2 violate the triangle "
                      "inequality", key, w[0], w[1], w[2]);
    return VIBOPT_OK;
}

/* The rules of each row beyond finite, plausible and its sign flag (what the reader checks
 * of the same key: model/parse*.c). */
static vibopt_status check_row(vibopt_problem *p, const vo_key_row *r, size_t i,
                               const double *v, const char *key)
{
    const vo_mount *m = r->sec == VO_SEC_MOUNT ? &p->mounts[i] : NULL;
    switch (r->id) {
    case VO_KEY_GRAVITY:
        if (v[0] == 0 && v[1] == 0 && v[2] == 0)
            return ERR(p, "%s: must not be zero", key);
        return VIBOPT_OK;
    case VO_KEY_MASS: case VO_KEY_COG: case VO_KEY_POSITION: case VO_KEY_ORIENTATION:
        return VIBOPT_OK;
    case VO_KEY_INERTIA:
        return check_tensor(p, key, v);
    case VO_KEY_STIFFNESS:
        if (v[0] == 0 && v[1] == 0 && v[2] == 0)
            return ERR(p, "%s: must not be all zero", key);
        for (int a = 0; a < 3; a++) {
            if (v[a] == 0 && m->law[a].kind != VO_LAW_LINEAR)
                return ERR(p, "%s: the %c axis has a force-deflection curve, its rate must "
                              "stay above 0", key, "uvw"[a]);
            if (v[a] == 0 && m->att.present)
                return ERR(p, "%s: the mount has an attachment, its rates must stay above 0",
                           key);
        }
        return VIBOPT_OK;
    case VO_KEY_DAMPING:
        return VIBOPT_OK;
    case VO_KEY_LOSS_FACTOR:
        if (v[0] != 0 && m->dynamic)
            return ERR(p, "%s: the mount has dynamic rates, whose loss factors are its loss",
                       key);
        return VIBOPT_OK;
    case VO_KEY_TRAVEL:
        for (int a = 0; a < 3; a++)
            if (!(v[a] == 0 && v[3 + a] == 0) && !(v[a] < 0 && v[3 + a] > 0))
                return ERR(p, "%s: the %c axis: expected lo < 0 < hi (or NaN, NaN for no travel), "
                              "got %g, %g m", key, "uvw"[a], v[a], v[3 + a]);
        return VIBOPT_OK;
    case VO_KEY_ATT_STIFFNESS: case VO_KEY_ATT_DAMPING:
        if (!m->att.present)
            return ERR(p, "%s: the mount has no attachment (give one with "
                          "vibopt_problem_set_text)", key);
        for (int a = 0; r->id == VO_KEY_ATT_STIFFNESS && a < 3; a++)
            if (!(v[a] > 0))
                return ERR(p, "%s: expected values > 0, got %g along %c", key, v[a], "uvw"[a]);
        return VIBOPT_OK;
    case VO_KEY_FORCE: case VO_KEY_MOMENT:
        if (p->loads[i].body == VO_NONE && p->nbodies != 1)
            return ERR(p, "%s: the load case acts on no body (give it body: with "
                          "vibopt_problem_set_text)", key);
        return VIBOPT_OK;
    case VO_KEY_CRANK_TORQUE:
        if (v[0] != 0 && !p->engine.present)
            return ERR(p, "%s: a crank torque needs an engine: block (its crank axis)", key);
        return VIBOPT_OK;
    case VO_KEY_TOL_STIFFNESS: case VO_KEY_TOL_MASS: case VO_KEY_TOL_INERTIA: {
        double cap = p->tol.uniform ? 1.0 : 0.5;
        if (!p->tol.present)
            return ERR(p, "%s: the problem has no tolerances: (give them with "
                          "vibopt_problem_set_text)", key);
        if (!(v[0] < cap))
            return ERR(p, "%s: expected less than %g (a %s law then keeps every sampled value "
                          "positive), got %g", key, cap, p->tol.uniform ? "uniform" : "normal",
                       v[0]);
        return VIBOPT_OK;
    }
    case VO_KEY_TOL_POSITION: case VO_KEY_TOL_ORIENTATION: case VO_KEY_TOL_COG:
        if (!p->tol.present)
            return ERR(p, "%s: the problem has no tolerances: (give them with "
                          "vibopt_problem_set_text)", key);
        return VIBOPT_OK;
    case VO_KEY_ROT_STIFFNESS: {
        /* a link's spin about its rod needs one bushing's rate about u (model/parse_links.c) */
        const vo_mount *other = !m->link_end ? NULL : m->link_end == 1 ? m + 1 : m - 1;
        if (other && !(v[0] > 0) && !(other->kr[0] > 0))
            return ERR(p, "%s: link '%s' would spin freely about its own axis (no bushing "
                          "restrains it): give a bushing a rotational_stiffness about u", key,
                       p->bodies[m->body].name);
        return VIBOPT_OK;
    }
    case VO_KEY_ROT_DAMPING: case VO_NKEYS:
        return VIBOPT_OK;
    }
    return VIBOPT_OK;
}

/* Where the row's numbers live (contiguous). */
static double *row_slot(const vo_key_row *r, vibopt_problem *p, size_t i)
{
    vo_mount *m = r->sec == VO_SEC_MOUNT ? &p->mounts[i] : NULL;
    switch (r->id) {
    case VO_KEY_GRAVITY: return p->gravity;
    case VO_KEY_MASS: return &p->bodies[i].mass;
    case VO_KEY_COG: return p->bodies[i].cog;
    case VO_KEY_INERTIA: return p->bodies[i].J;
    case VO_KEY_POSITION: return m->pos;
    case VO_KEY_ORIENTATION: return m->orient;
    case VO_KEY_STIFFNESS: return m->k;
    case VO_KEY_DAMPING: return m->c;
    case VO_KEY_LOSS_FACTOR: return &m->eta;
    case VO_KEY_TRAVEL: return m->limits.lo; /* lo[3] then hi[3] */
    case VO_KEY_ROT_STIFFNESS: return m->kr;
    case VO_KEY_ROT_DAMPING: return m->cr;
    case VO_KEY_ATT_STIFFNESS: return m->att.k;
    case VO_KEY_ATT_DAMPING: return m->att.c;
    case VO_KEY_FORCE: return p->loads[i].force;
    case VO_KEY_CRANK_TORQUE: return &p->loads[i].crank_torque;
    case VO_KEY_MOMENT: return p->loads[i].moment_written;
    case VO_NKEYS: return NULL;
    case VO_KEY_TOL_STIFFNESS: return &p->tol.stiffness;
    case VO_KEY_TOL_MASS: return &p->tol.mass;
    case VO_KEY_TOL_INERTIA: return &p->tol.inertia;
    case VO_KEY_TOL_POSITION: return &p->tol.position;
    case VO_KEY_TOL_ORIENTATION: return &p->tol.orientation;
    case VO_KEY_TOL_COG: return &p->tol.cog;
    }
    return NULL;
}

static void row_get(const vo_key_row *r, const vibopt_problem *p, size_t i, double *v)
{
    vibopt_problem *q = (vibopt_problem *)(uintptr_t)p; /* read only below */
    memcpy(v, row_slot(r, q, i), r->n * sizeof *v);
}

/* Write v into the model, with what follows from it (the travel's symmetric form, a crank
 * torque's moment, the part a rate no longer is). */
static void row_put(const vo_key_row *r, vibopt_problem *p, size_t i, const double *v)
{
    memcpy(row_slot(r, p, i), v, r->n * sizeof *v);
    if (r->id == VO_KEY_MOMENT || r->id == VO_KEY_CRANK_TORQUE) {
        /* the model's moment: the key's plus the crank torque's, as the reader adds them */
        vo_load *ld = &p->loads[i];
        if (ld->body == VO_NONE && ld->crank_torque != 0)
            ld->body = p->engine.body;
        for (int a = 0; a < 3; a++)
            ld->moment[a] = ld->moment_written[a] + ld->crank_torque * p->engine.crank_axis[a];
    }
    if ((r->id == VO_KEY_FORCE || r->id == VO_KEY_MOMENT) && p->loads[i].body == VO_NONE)
        p->loads[i].body = 0; /* the only body, as the reader defaults it */
    if (r->sec != VO_SEC_MOUNT)
        return;
    vo_mount *m = &p->mounts[i];
    if (r->id == VO_KEY_TRAVEL) {
        m->has_travel = 0;
        for (int a = 0; a < 3; a++) {
            m->travel[a] = fmin(-m->limits.lo[a], m->limits.hi[a]);
            m->has_travel |= m->limits.hi[a] > 0;
        }
    }
    if (r->id == VO_KEY_ROT_STIFFNESS || r->id == VO_KEY_ROT_DAMPING) {
        m->rotational = 0;
        for (int a = 0; a < 3; a++)
            m->rotational |= m->kr[a] != 0 || m->cr[a] != 0;
    }
}

/* Every numeric key: its section, the key after the item, count, quantity, sign flag. */
const vo_key_row vo_key_rows[VO_NKEYS] = {
    [VO_KEY_GRAVITY] = {VO_KEY_GRAVITY, VO_SEC_TOP, "gravity", 3, VO_Q_ACCELERATION, 0},
    [VO_KEY_MASS] = {VO_KEY_MASS, VO_SEC_BODY, "mass", 1, VO_Q_MASS, VO_KEY_POS},
    [VO_KEY_COG] = {VO_KEY_COG, VO_SEC_BODY, "cog", 3, VO_Q_LENGTH, 0},
    [VO_KEY_INERTIA] = {VO_KEY_INERTIA, VO_SEC_BODY, "inertia", 9, VO_Q_INERTIA, 0},
    [VO_KEY_POSITION] = {VO_KEY_POSITION, VO_SEC_MOUNT, "position", 3, VO_Q_LENGTH, 0},
    [VO_KEY_ORIENTATION] = {VO_KEY_ORIENTATION, VO_SEC_MOUNT, "orientation", 3, VO_Q_ANGLE, 0},
    [VO_KEY_STIFFNESS] = {VO_KEY_STIFFNESS, VO_SEC_MOUNT, "stiffness", 3, VO_Q_STIFFNESS,
                          VO_KEY_NONNEG},
    [VO_KEY_DAMPING] = {VO_KEY_DAMPING, VO_SEC_MOUNT, "damping", 3, VO_Q_DAMPING, VO_KEY_NONNEG},
    [VO_KEY_LOSS_FACTOR] = {VO_KEY_LOSS_FACTOR, VO_SEC_MOUNT, "loss_factor", 1, VO_Q_NONE,
                            VO_KEY_NONNEG},
    [VO_KEY_TRAVEL] = {VO_KEY_TRAVEL, VO_SEC_MOUNT, "travel", 6, VO_Q_LENGTH, 0},
    [VO_KEY_ROT_STIFFNESS] = {VO_KEY_ROT_STIFFNESS, VO_SEC_MOUNT, "rotational_stiffness", 3,
                              VO_Q_ROT_STIFFNESS, VO_KEY_NONNEG},
    [VO_KEY_ROT_DAMPING] = {VO_KEY_ROT_DAMPING, VO_SEC_MOUNT, "rotational_damping", 3,
                            VO_Q_ROT_DAMPING, VO_KEY_NONNEG},
    [VO_KEY_ATT_STIFFNESS] = {VO_KEY_ATT_STIFFNESS, VO_SEC_MOUNT, "attachment.stiffness", 3,
                              VO_Q_STIFFNESS, VO_KEY_NONNEG},
    [VO_KEY_ATT_DAMPING] = {VO_KEY_ATT_DAMPING, VO_SEC_MOUNT, "attachment.damping", 3,
                            VO_Q_DAMPING, VO_KEY_NONNEG},
    [VO_KEY_FORCE] = {VO_KEY_FORCE, VO_SEC_LOAD, "force", 3, VO_Q_FORCE, 0},
    [VO_KEY_MOMENT] = {VO_KEY_MOMENT, VO_SEC_LOAD, "moment", 3, VO_Q_MOMENT, 0},
    [VO_KEY_CRANK_TORQUE] = {VO_KEY_CRANK_TORQUE, VO_SEC_LOAD, "crank_torque", 1, VO_Q_MOMENT,
                             0},
    [VO_KEY_TOL_STIFFNESS] = {VO_KEY_TOL_STIFFNESS, VO_SEC_TOL, "stiffness", 1, VO_Q_PERCENT,
                              VO_KEY_NONNEG},
    [VO_KEY_TOL_MASS] = {VO_KEY_TOL_MASS, VO_SEC_TOL, "mass", 1, VO_Q_PERCENT, VO_KEY_NONNEG},
    [VO_KEY_TOL_INERTIA] = {VO_KEY_TOL_INERTIA, VO_SEC_TOL, "inertia", 1, VO_Q_PERCENT,
                            VO_KEY_NONNEG},
    [VO_KEY_TOL_POSITION] = {VO_KEY_TOL_POSITION, VO_SEC_TOL, "position", 1, VO_Q_LENGTH,
                             VO_KEY_NONNEG},
    [VO_KEY_TOL_ORIENTATION] = {VO_KEY_TOL_ORIENTATION, VO_SEC_TOL, "orientation", 1,
                                VO_Q_ANGLE, VO_KEY_NONNEG},
    [VO_KEY_TOL_COG] = {VO_KEY_TOL_COG, VO_SEC_TOL, "cog", 1, VO_Q_LENGTH, VO_KEY_NONNEG},
};

/* --- keys to rows ------------------------------------------------------------------------ */

static const struct {
    const char *name;
    vo_key_sec sec;
} sections[] = {
    {"bodies", VO_SEC_BODY}, {"mounts", VO_SEC_MOUNT}, {"loads", VO_SEC_LOAD},
    {"load_cases", VO_SEC_LOAD}, {"tolerances", VO_SEC_TOL},
};

static int step_is(const vo_step *st, const char *s)
{
    return !st->bracket && strlen(s) == st->len && !memcmp(st->s, s, st->len);
}

static size_t sec_count(const vibopt_problem *p, vo_key_sec sec)
{
    switch (sec) {
    case VO_SEC_BODY: return p->nbodies;
    case VO_SEC_MOUNT: return p->nmounts;
    case VO_SEC_LOAD: return p->nloads;
    case VO_SEC_TOP: case VO_SEC_TOL: return 1;
    }
    return 0;
}

const char *vo_key_item_name(const vibopt_problem *p, vo_key_sec sec, size_t i)
{
    switch (sec) {
    case VO_SEC_BODY: return p->bodies[i].name;
    case VO_SEC_MOUNT: return p->mounts[i].name;
    case VO_SEC_LOAD: return p->loads[i].name;
    case VO_SEC_TOP: case VO_SEC_TOL: return NULL;
    }
    return NULL;
}

/* The item of a bracket step: its name, else its index. */
static size_t find_item(const vibopt_problem *p, vo_key_sec sec, const vo_step *st)
{
    size_t n = sec_count(p, sec);
    for (size_t i = 0; i < n; i++) {
        const char *s = vo_key_item_name(p, sec, i);
        if (strlen(s) == st->len && !memcmp(s, st->s, st->len))
            return i;
    }
    char buf[24], *end;
    if (st->len == 0 || st->len >= sizeof buf)
        return VO_NONE;
    memcpy(buf, st->s, st->len);
    buf[st->len] = '\0';
    unsigned long long k = strtoull(buf, &end, 10);
    return *end == '\0' && buf[0] >= '0' && buf[0] <= '9' && k < n ? (size_t)k : VO_NONE;
}

vibopt_status vo_key_lookup(vibopt_problem *p, const char *key, const vo_key_row **row,
                            size_t *item)
{
    vo_step st[VO_STEPS_MAX];
    size_t n = key ? vo_split_path(key, strlen(key), st, VO_STEPS_MAX) : 0;
    if (!n)
        return ERR(p, "'%s': expected a key like mounts[front-left].stiffness", key ? key : "");
    vo_key_sec sec = VO_SEC_TOP;
    size_t first = 0, it = 0;
    for (size_t s = 0; s < sizeof sections / sizeof sections[0]; s++)
        if (step_is(&st[0], sections[s].name))
            sec = sections[s].sec;
    if (sec == VO_SEC_BODY || sec == VO_SEC_MOUNT || sec == VO_SEC_LOAD) {
        if (n < 2 || !st[1].bracket)
            return ERR(p, "%s: name the item, e.g. %.*s[NAME].KEY", key, (int)st[0].len,
                       st[0].s);
        if ((it = find_item(p, sec, &st[1])) == VO_NONE)
            return ERR(p, "%s: no item '%.*s' in %.*s", key, (int)st[1].len, st[1].s,
                       (int)st[0].len, st[0].s);
        first = 2;
    } else if (sec == VO_SEC_TOL) {
        first = 1;
    }
    char rest[128];
    size_t len = 0;
    for (size_t s = first; s < n && len < sizeof rest - 1; s++) {
        int w = snprintf(rest + len, sizeof rest - len, "%s%.*s", s > first ? "." : "",
                         (int)st[s].len, st[s].s);
        len += w > 0 ? (size_t)w : 0;
        if (st[s].bracket)
            len = sizeof rest; /* no numeric key has a bracket past the item */
    }
    for (int r = 0; len < sizeof rest && r < VO_NKEYS; r++)
        if (vo_key_rows[r].sec == sec && !strcmp(vo_key_rows[r].name, rest)) {
            *row = &vo_key_rows[r];
            *item = it;
            return VIBOPT_OK;
        }
    return ERR(p, "%s: not a numeric key (read and set the text of curves, dynamic forms, "
                  "tables and other structured keys with vibopt_problem_get_text and "
                  "vibopt_problem_set_text; libvibopt(3) lists the numeric keys)", key);
}

/* --- get and set ----------------------------------------------------------------------------- */

vibopt_status vibopt_problem_get(const vibopt_problem *p, const char *key, double *v,
                                 size_t cap, size_t *count)
{
    VO_ARG(p, VIBOPT_EARG);
    vibopt_problem *q = (vibopt_problem *)(uintptr_t)p; /* the message buffer only */
    VO_ARG_MSG(q, key && count && (v || cap == 0), "vibopt_problem_get: NULL argument");
    const vo_key_row *r;
    size_t i;
    *count = 0;
    vibopt_status st = vo_key_lookup(q, key, &r, &i);
    if (st != VIBOPT_OK)
        return st;
    if (r->id == VO_KEY_ATT_STIFFNESS || r->id == VO_KEY_ATT_DAMPING) {
        if (!p->mounts[i].att.present)
            return ERR(q, "%s: the mount has no attachment", key);
    }
    if (r->sec == VO_SEC_TOL && !p->tol.present)
        return ERR(q, "%s: the problem has no tolerances:", key);
    double buf[VO_KEY_NMAX];
    row_get(r, p, i, buf);
    for (int a = 0; r->id == VO_KEY_TRAVEL && a < 3; a++)
        if (buf[a] == 0 && buf[3 + a] == 0)
            buf[a] = buf[3 + a] = NAN;  /* no travel on the axis: not available */
    if (cap)
        memcpy(v, buf, (cap < r->n ? cap : r->n) * sizeof *v);
    *count = r->n;
    q->errmsg[0] = '\0';
    return VIBOPT_OK;
}

vibopt_status vo_key_check(vibopt_problem *p, const vo_key_row *r, size_t i, const double *v,
                           const char *key)
{
    int body = r->id == VO_KEY_MASS || r->id == VO_KEY_COG || r->id == VO_KEY_INERTIA;
    if (body && is_link_body(p, i))
        return ERR(p, "%s: a link's body follows from the link (set links[..] with "
                      "vibopt_problem_set_text)", key);
    if ((r->id == VO_KEY_POSITION || r->id == VO_KEY_ORIENTATION) && p->mounts[i].link_end)
        return ERR(p, "%s: a link's bushing sits where the link puts it (set links[..] with "
                      "vibopt_problem_set_text)", key);
    for (size_t k = 0; k < r->n; k++) {
        char why[VO_UNITS_ERR_MAX];
        if (!isfinite(v[k]))
            return ERR(p, "%s: expected finite numbers, got %g (value %zu)", key, v[k], k + 1);
        if (v[k] != 0 && !vo_units_plausible(r->q, r->id == VO_KEY_LOSS_FACTOR ? "loss_factor"
                                                   : NULL, fabs(v[k]), why, sizeof why))
            return ERR(p, "%s: %s", key, why);
        if ((r->flags & VO_KEY_NONNEG) && v[k] < 0)
            return ERR(p, "%s: expected values >= 0, got %g", key, v[k]);
        if ((r->flags & VO_KEY_POS) && !(v[k] > 0))
            return ERR(p, "%s: expected a value > 0, got %g", key, v[k]);
    }
    return check_row(p, r, i, v, key);
}

/* The design variables that drive row r of mount m and still agree over every linked mount
 * take the mount's new value as their starting point (a single-mount variable always). */
static void follow_variables(vibopt_problem *p, const vo_key_row *r, size_t m)
{
    int base = r->id == VO_KEY_POSITION ? VO_PARAM_POS_X : r->id == VO_KEY_ORIENTATION
               ? VO_PARAM_ORI_A : r->id == VO_KEY_STIFFNESS ? VO_PARAM_K_U : -1;
    for (size_t i = 0; base >= 0 && i < p->design.nvars; i++) {
        vo_variable *v = &p->design.vars[i];
        if ((int)v->param < base || (int)v->param > base + 2 || v->param == VO_PARAM_K_SCALE)
            continue;
        size_t a = (size_t)((int)v->param - base), j;
        for (j = 0; j < v->nmounts && v->mounts[j] != m; j++)
            ;
        if (j == v->nmounts)
            continue;
        double x = row_slot(r, p, m)[a] / v->signs[j];
        int agree = x >= v->min && x <= v->max;
        for (size_t k = 0; agree && k < v->nmounts; k++)
            agree = row_slot(r, p, v->mounts[k])[a] == v->signs[k] * x;
        if (agree)
            v->initial = x;
    }
}

vibopt_status vibopt_problem_set(vibopt_problem *p, const char *key, const double *v, size_t n)
{
    VO_BLAS_GUARD(); /* the inertia check's LAPACK on one thread, the caller's count after */
    VO_ARG(p, VIBOPT_EARG);
    VO_ARG_MSG(p, key && v, "vibopt_problem_set: NULL argument");
    if (p->is_view)
        return ERR(p, "%s: an optimiser's design is read-only; copy it first "
                      "(vibopt_problem_copy)", key);
    const vo_key_row *r;
    size_t i;
    vibopt_status st = vo_key_lookup(p, key, &r, &i);
    if (st != VIBOPT_OK)
        return st;
    if (n != r->n)
        return ERR(p, "%s: expected %zu numbers, got %zu", key, r->n, n);
    double tv[6];
    if (r->id == VO_KEY_TRAVEL) {   /* NaN, NaN: no travel on the axis, as get says it */
        memcpy(tv, v, sizeof tv);
        for (int a = 0; a < 3; a++)
            if (isnan(tv[a]) && isnan(tv[3 + a]))
                tv[a] = tv[3 + a] = 0;
        v = tv;
    }
    if ((st = vo_key_check(p, r, i, v, key)) != VIBOPT_OK)
        return st;
    row_put(r, p, i, v);
    if (r->id == VO_KEY_STIFFNESS || r->id == VO_KEY_DAMPING)
        p->mounts[i].part = NULL; /* the part no longer describes the mount */
    if (r->sec == VO_SEC_MOUNT)
        follow_variables(p, r, i);
    p->errmsg[0] = '\0';
    return VIBOPT_OK;
}

/* --- design variables by index ----------------------------------------------------------- */

double vibopt_problem_variable_get(const vibopt_problem *p, size_t i)
{
    if (!p || i >= p->design.nvars)
        return NAN;
    return p->design.vars[i].initial;
}

vibopt_status vibopt_problem_variable_set(vibopt_problem *p, size_t i, double value)
{
    VO_ARG(p, VIBOPT_EARG);
    if (p->is_view)
        return ERR(p, "an optimiser's design is read-only; copy it first (vibopt_problem_copy)");
    if (i >= p->design.nvars)
        return ERR(p, "design variable %zu out of range (the problem has %zu)", i,
                   p->design.nvars);
    vo_variable *v = &p->design.vars[i];
    double tol = 1e-9 * fmax(fabs(v->min), fabs(v->max)) + 1e-15;
    if (!isfinite(value) || value < v->min - tol || value > v->max + tol)
        return ERR(p, "design variable '%s': %g is outside its range [%g, %g]", v->name, value,
                   v->min, v->max);
    int scale = v->param == VO_PARAM_K_SCALE;
    const vo_key_row *r = &vo_key_rows[v->param <= VO_PARAM_POS_Z ? VO_KEY_POSITION
                                       : v->param <= VO_PARAM_ORI_C ? VO_KEY_ORIENTATION
                                                                    : VO_KEY_STIFFNESS];
    size_t a = scale ? 0 : (size_t)(v->param - (v->param <= VO_PARAM_POS_Z ? VO_PARAM_POS_X
                                               : v->param <= VO_PARAM_ORI_C ? VO_PARAM_ORI_A
                                                                            : VO_PARAM_K_U));
    size_t nm = v->nmounts;
    double *vals = malloc((nm ? nm : 1) * 3 * sizeof *vals);
    if (!vals)
        return VO_ERR(p, VIBOPT_ENOMEM, "out of memory");
    vibopt_status st = VIBOPT_OK;
    for (size_t j = 0; j < nm && st == VIBOPT_OK; j++) { /* check every target first */
        double *w = vals + 3 * j;
        size_t m = v->mounts[j];
        char key[VO_KEY_TEXT_MAX];
        row_get(r, p, m, w);
        for (size_t k = 0; k < 3; k++)
            if (scale)
                w[k] *= value / v->initial;
        if (!scale)
            w[a] = v->signs[j] * value;
        snprintf(key, sizeof key, "mounts[%s].%s", p->mounts[m].name, r->name);
        st = vo_key_check(p, r, m, w, key);
    }
    if (st == VIBOPT_OK) {
        for (size_t j = 0; j < nm; j++) {
            row_put(r, p, v->mounts[j], vals + 3 * j);
            if (scale)
                p->mounts[v->mounts[j]].part = NULL;
        }
        v->initial = scale ? 1.0 : value;
        p->errmsg[0] = '\0';
    }
    free(vals);
    return st;
}

/* --- what changed since the problem was read ------------------------------------------------ */

/* A problem whose numeric keys are the snapshot's (the rest p's): for row_get. */
static vibopt_problem *as_read(const vibopt_problem *p)
{
    const struct vo_snapshot *s = p->snap;
    if (!s || s->nb != p->nbodies || s->nm != p->nmounts || s->nl != p->nloads)
        return NULL;
    vibopt_problem *q = malloc(sizeof *q);
    if (!q)
        return NULL;
    *q = *p;
    q->bodies = s->bodies, q->mounts = s->mounts, q->loads = s->loads;
    q->tol = s->tol;
    memcpy(q->gravity, s->gravity, sizeof q->gravity);
    return q;
}

int vo_key_changes(const vibopt_problem *p, vo_key_change_fn fn, void *user)
{
    vibopt_problem *q = as_read(p);
    if (!q)
        return -1;
    int rc = 0;
    for (size_t m = 0; m < p->nmounts && rc == 0; m++) {
        size_t part = part_index(p, &p->mounts[m]);
        if (part != p->snap->part[m] && part != VO_NONE)
            rc = fn(user, p, NULL, m, NULL); /* a part chosen (first: it drops keys) */
    }
    for (int r = 0; r < VO_NKEYS && rc == 0; r++) {
        const vo_key_row *row = &vo_key_rows[r];
        size_t n = sec_count(p, row->sec);
        if (row->sec == VO_SEC_TOL && !p->tol.present)
            continue;
        for (size_t i = 0; i < n && rc == 0; i++) {
            double now[VO_KEY_NMAX], was[VO_KEY_NMAX];
            if ((row->id == VO_KEY_ATT_STIFFNESS || row->id == VO_KEY_ATT_DAMPING) &&
                !p->mounts[i].att.present)
                continue;
            row_get(row, p, i, now);
            row_get(row, q, i, was);
            if (memcmp(now, was, row->n * sizeof *now))
                rc = fn(user, p, row, i, now);
        }
    }
    free(q);
    return rc;
}
