/* model/parse_events.c: the top-level `events:` list (contract 11.2; README 'Drive events'):
 * torque events (a crank-torque table over time) and order events (a speed profile, an
 * order and a torque amplitude over engine speed). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"
#include "model/event.h"

#define EVENT_ROWS_MAX 1000        /* rows of any one table of an event */
#define EVENT_OUTPUT_ROWS_MAX 1e6  /* duration / output_step: rows of event-NAME.csv */

static const char *const event_keys[] = {"name", "body", "start", "operating_point",
                                         "crank_torque", "order", "speed", "duration",
                                         "output_step", NULL};

/* The units of a table's two columns and how its rows are named in messages. */
typedef struct table_kind {
    vo_quantity qx, qy;
    const char *row;       /* "[time, torque] such as [0.05 s, 2200 N*m]" */
    const char *xs;        /* "times", "speeds" */
    double shown;          /* factor of x in messages: 1 (s) or 60 (rpm) */
    const char *unit;      /* "s", "rpm" */
} table_kind;

static const table_kind TORQUE_TIME = {VO_Q_TIME, VO_Q_MOMENT,
                                       "[time, torque] such as [0.05 s, 2200 N*m]", "times", 1,
                                       "s"};
static const table_kind SPEED_TIME = {VO_Q_TIME, VO_Q_FREQUENCY,
                                      "[time, speed] such as [0.25 s, 250 rpm]", "times", 1,
                                      "s"};
static const table_kind TORQUE_SPEED = {VO_Q_FREQUENCY, VO_Q_MOMENT,
                                        "[speed, torque] such as [850 rpm, 110 N*m]", "speeds",
                                        60, "rpm"};

static vibopt_status key_error(vo_pctx *c, struct fy_node *item, const char *key,
                               const char *msg)
{
    struct fy_node *k;
    vo_pget(item, key, &k);
    vo_ppush_key(c, key, k);
    return vo_perr(c, k, "%s", msg);
}

static vibopt_status table_row(vo_pctx *c, struct fy_node *row, const table_kind *tk,
                               double *x, double *y)
{
    char d[96];
    row = vo_pderef(row);
    if (!row || !fy_node_is_sequence(row) || fy_node_sequence_item_count(row) != 2)
        return vo_perr(c, row, "expected a row %s, got %s", tk->row,
                       vo_pdescribe(row, d, sizeof d));
    VO_TRY(vo_pnum_node(c, fy_node_sequence_get_by_index(row, 0), tk->qx, VO_NONNEG, x));
    unsigned fy = tk->qy == VO_Q_FREQUENCY ? VO_NONNEG : 0;
    return vo_pnum_node(c, fy_node_sequence_get_by_index(row, 1), tk->qy, fy, y);
}

/* A table [[x, y], ...] at v into x[] and y[] (count rows, allocated by the caller), x
 * strictly increasing. */
static vibopt_status parse_table(vo_pctx *c, struct fy_node *v, const table_kind *tk,
                                 size_t count, double *x, double *y)
{
    void *it = NULL;
    struct fy_node *row;
    v = vo_pderef(v);
    for (size_t i = 0; (row = fy_node_sequence_iterate(v, &it)) != NULL && i < count; i++) {
        vo_pmark m = vo_ppush_index(c, i, row);
        VO_TRY(table_row(c, row, tk, &x[i], &y[i]));
        if (i > 0 && !(x[i] > x[i - 1]))
            return vo_perr(c, row, "%s must increase from row to row: %g %s after %g %s",
                           tk->xs, tk->shown * x[i], tk->unit, tk->shown * x[i - 1], tk->unit);
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

/* The row count of the table at key (a non-empty list), the key's node into *kn. */
static vibopt_status table_rows(vo_pctx *c, struct fy_node *item, const char *key,
                                const table_kind *tk, size_t *count)
{
    struct fy_node *k, *v = vo_pget(item, key, &k);
    char d[96];
    vo_pmark m = vo_ppush_key(c, key, k);
    if (!v || !fy_node_is_sequence(vo_pderef(v)))
        return vo_perr(c, v ? v : k, "expected a table of rows %s, got %s", tk->row,
                       vo_pdescribe(v, d, sizeof d));
    VO_TRY(vo_pseq_node(c, v, count));
    if (*count < 1 || *count > EVENT_ROWS_MAX)
        return vo_perr(c, v, "expected 1 to %d rows %s, got %zu", EVENT_ROWS_MAX, tk->row,
                       *count);
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static vibopt_status read_table(vo_pctx *c, struct fy_node *item, const char *key,
                                const table_kind *tk, size_t count, double *x, double *y)
{
    struct fy_node *k, *v = vo_pget(item, key, &k);
    vo_pmark m = vo_ppush_key(c, key, k);
    VO_TRY(parse_table(c, v, tk, count, x, y));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* An order event: order > 0, speed: over time from 0 s, crank_torque: a constant amplitude
 * or a table over engine speed. */
static vibopt_status parse_order(vo_pctx *c, struct fy_node *item, vo_event *e)
{
    size_t nt = 1, ns;
    struct fy_node *kt, *vt = vo_pget(item, "crank_torque", &kt);
    e->kind = VO_EVENT_ORDER;
    VO_TRY(vo_pnum(c, item, "order", VO_Q_NONE, VO_POS, &e->order, NULL));
    if (!vo_pget(item, "speed", NULL))
        return key_error(c, item, "order", "needs speed: [[0 s, 0 rpm], [t, rpm], ...] (the "
                                           "engine speed over time)");
    if (!kt)
        return key_error(c, item, "order", "needs crank_torque: the order torque's amplitude "
                                           "(N*m, or a table [[rpm, N*m], ...])");
    VO_TRY(table_rows(c, item, "speed", &SPEED_TIME, &ns));
    int table = vt && fy_node_is_sequence(vo_pderef(vt));
    if (table)
        VO_TRY(table_rows(c, item, "crank_torque", &TORQUE_SPEED, &nt));
    if (!vo_event_alloc(e, nt, ns))
        return vo_pnomem(c);
    VO_TRY(read_table(c, item, "speed", &SPEED_TIME, ns, e->speed_t, e->speed_n));
    if (e->speed_t[0] != 0) {
        struct fy_node *ks, *vs = vo_pget(item, "speed", &ks);
        vo_ppush_key(c, "speed", ks);
        return vo_perr(c, vs, "the speed profile must start at 0 s, got %g s", e->speed_t[0]);
    }
    if (table)
        return read_table(c, item, "crank_torque", &TORQUE_SPEED, nt, e->torque_x, e->torque_m);
    vo_pmark m = vo_ppush_key(c, "crank_torque", kt);
    VO_TRY(vo_pnum_node(c, vt, VO_Q_MOMENT, 0, &e->torque_m[0]));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* A torque event: crank_torque: [[t, M], ...] over time. */
static vibopt_status parse_torque(vo_pctx *c, struct fy_node *item, vo_event *e)
{
    size_t nt;
    e->kind = VO_EVENT_TORQUE;
    if (vo_pget(item, "speed", NULL))
        return key_error(c, item, "speed", "needs order (an order event excites "
                                           "T(rpm) sin(order theta(t)))");
    if (!vo_pget(item, "crank_torque", NULL))
        return vo_perr(c, item, "missing required key 'crank_torque' (a table [[time, "
                                "torque], ...]; or order with speed for an order event)");
    VO_TRY(table_rows(c, item, "crank_torque", &TORQUE_TIME, &nt));
    if (!vo_event_alloc(e, nt, 0))
        return vo_pnomem(c);
    return read_table(c, item, "crank_torque", &TORQUE_TIME, nt, e->torque_x, e->torque_m);
}

/* map[key]: a load case or none (a load case of that name wins) into *out; absent: *out
 * untouched, *has 0. */
static vibopt_status load_or_none(vo_pctx *c, struct fy_node *item, const char *key,
                                  size_t *out, int *has)
{
    vibopt_problem *p = c->p;
    struct fy_node *k, *v = vo_pget(item, key, &k);
    *has = k != NULL;
    if (!k)
        return VIBOPT_OK;
    v = vo_pderef(v);
    if (v && fy_node_is_scalar(v)) {
        size_t len;
        const char *s = fy_node_get_scalar(v, &len);
        if (len == 4 && s && !strncmp(s, "none", 4) &&
            vo_pfind(p->loads, p->nloads, sizeof *p->loads, s, len) == VO_NONE) {
            *out = VO_NONE;
            return VIBOPT_OK;
        }
    }
    return vo_pref(c, item, key, "load case", p->loads, p->nloads, sizeof *p->loads, 0, out,
                   NULL);
}

/* operating_point: the event's (contract 11.1), default the top-level one; start: the load
 * case it starts from at rest, default its operating point (11.2); either may be none. */
static vibopt_status parse_start(vo_pctx *c, struct fy_node *item, vo_event *e)
{
    int has;
    e->op = c->p->operating_point;
    VO_TRY(load_or_none(c, item, "operating_point", &e->op, &has));
    e->start = e->op;
    return load_or_none(c, item, "start", &e->start, &e->start_given);
}

static vibopt_status parse_event(vo_pctx *c, struct fy_node *item, size_t i)
{
    vibopt_problem *p = c->p;
    vo_event *e = &p->events[i];
    e->loc = vo_pnode_loc(c, item);
    e->body = p->engine.body;
    e->step = 1e-3;
    VO_TRY(vo_pcheck_keys(c, item, event_keys));
    VO_TRY(vo_pname(c, item, "name", p->events, i, sizeof *e, "event"));
    if (!c->has_engine)
        return vo_perr(c, item, "a drive event " VO_NEEDS_ENGINE);
    VO_TRY(vo_pref(c, item, "body", "body", p->bodies, p->nbodies, sizeof *p->bodies, 0,
                   &e->body, NULL));
    VO_TRY(parse_start(c, item, e));
    VO_TRY(vo_pnum(c, item, "duration", VO_Q_TIME, VO_REQ | VO_POS, &e->duration, NULL));
    VO_TRY(vo_pnum(c, item, "output_step", VO_Q_TIME, VO_POS, &e->step, NULL));
    if (e->step > e->duration)
        return key_error(c, item, "output_step", "must not be longer than duration");
    if (e->duration / e->step > EVENT_OUTPUT_ROWS_MAX)
        return key_error(c, item, "output_step", "gives more than 1e6 rows over duration; "
                                                 "choose a longer output_step");
    if (vo_pget(item, "order", NULL))
        return parse_order(c, item, e);
    return parse_torque(c, item, e);
}

vibopt_status vo_parse_events(vo_pctx *c, struct fy_node *root)
{
    vibopt_problem *p = c->p;
    return vo_plist(c, root, "events", 0, "event", sizeof *p->events, (void **)&p->events,
                    &p->nevents, parse_event);
}
