/* model/problem_text.c: the problem as text: the source kept from the load, every numeric
 * change (API or optimiser) written back into it, key edits, adding and removing list items
 * by re-reading the edited text, and the problem written out as a file. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <libfyaml.h>
#include "core/fileio.h"
#include "model/problem_impl.h"
#include "model/problem_keys.h"
#include "model/ypath.h"

#define ERR(p, ...) VO_ERR(p, VIBOPT_EARG, __VA_ARGS__)
#define NUM_MAX 48            /* "%.17g UNIT" */

static vibopt_problem *mut(const vibopt_problem *p)
{
    return (vibopt_problem *)(uintptr_t)p; /* the message buffer of a const handle */
}

void vibopt_free(void *ptr)
{
    free(ptr);
}

/* --- the document ---------------------------------------------------------------------------- */

/* libfyaml's diagnostics are dropped: the library prints nothing (a value that is not YAML
 * is refused with a message on the handle). */
static void diag_drop(struct fy_diag *diag, void *user, const char *buf, size_t len)
{
    (void)diag, (void)user, (void)buf, (void)len;
}

static struct fy_document *parse_text(const char *text, size_t len)
{
    struct fy_diag_cfg dc;
    fy_diag_cfg_default(&dc);
    dc.fp = NULL;
    dc.output_fn = diag_drop;
    dc.colorize = false;
    struct fy_diag *diag = fy_diag_create(&dc);
    if (!diag)
        return NULL;
    struct fy_parse_cfg pc;
    memset(&pc, 0, sizeof pc);
    pc.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2);
    pc.diag = diag;
    struct fy_document *doc = fy_document_build_from_string(&pc, text, len);
    fy_diag_unref(diag); /* the document holds its own reference */
    return doc;
}

/* The SI unit written after a number of quantity q ("" for plain numbers). */
static const char *si_unit(vo_quantity q)
{
    switch (q) {
    case VO_Q_LENGTH: return " m";
    case VO_Q_MASS: return " kg";
    case VO_Q_FORCE: return " N";
    case VO_Q_MOMENT: return " N*m";
    case VO_Q_STIFFNESS: return " N/m";
    case VO_Q_ROT_STIFFNESS: return " N*m/rad";
    case VO_Q_DAMPING: return " N*s/m";
    case VO_Q_ROT_DAMPING: return " N*m*s/rad";
    case VO_Q_INERTIA: return " kg*m^2";
    case VO_Q_ACCELERATION: return " m/s^2";
    case VO_Q_TIME: return " s";
    case VO_Q_FREQUENCY: return " Hz";
    case VO_Q_ANGLE: return " rad";
    case VO_Q_UNBALANCE: return " kg*m";
    case VO_Q_PERCENT: case VO_Q_NONE: case VO_NQUANTITIES: return "";
    }
    return "";
}

/* A growing string. */
typedef struct sbuf {
    char *s;
    size_t len, cap;
    int bad;
} sbuf;

static void sb_add(sbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sb_add(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int w = b->bad ? 0 : vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0,
                                       fmt, ap);
        va_end(ap);
        if (b->bad || w < 0) {
            b->bad = 1;
            return;
        }
        if (b->s && b->len + (size_t)w < b->cap) {
            b->len += (size_t)w;
            return;
        }
        size_t cap = 2 * (b->cap + (size_t)w) + 64;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->bad = 1;
            return;
        }
        b->s = s, b->cap = cap;
    }
}

static void sb_num(sbuf *b, double v, vo_quantity q)
{
    sb_add(b, "%.17g%s", v, si_unit(q));
}

static void sb_vec(sbuf *b, const double *v, size_t n, vo_quantity q)
{
    sb_add(b, "[");
    for (size_t k = 0; k < n; k++) {
        sb_add(b, k ? ", " : "");
        sb_num(b, v[k], q);
    }
    sb_add(b, "]");
}

/* A node of doc from YAML text (which the node's document keeps: a copy is handed over). */
static struct fy_node *build_node(struct fy_document *doc, const char *yaml)
{
    size_t len = strlen(yaml);
    char *copy = malloc(len + 1);
    if (!copy)
        return NULL;
    memcpy(copy, yaml, len + 1);
    return fy_node_build_from_malloc_string(doc, copy, len);
}

/* Set the value at path in doc to yaml (NULL: delete; absent already is fine then). */
static int put_path(struct fy_document *doc, const char *path, const char *yaml)
{
    vo_step st[VO_STEPS_MAX];
    size_t n = vo_split_path(path, strlen(path), st, VO_STEPS_MAX);
    struct fy_node *parent = fy_document_root(doc);
    for (size_t i = 0; n && i + 1 < n && parent; i++)
        parent = vo_ychild(parent, &st[i]);
    if (!n || !parent)
        return -1;
    if (!yaml)
        return vo_ychild(parent, &st[n - 1]) ? vo_yput(doc, parent, &st[n - 1], NULL) : 0;
    struct fy_node *v = build_node(doc, yaml);
    if (!v)
        return -1;
    if (vo_yput(doc, parent, &st[n - 1], v) != 0) {
        fy_node_free(v);
        return -1;
    }
    return 0;
}

static struct fy_node *node_at(struct fy_document *doc, const char *path)
{
    vo_step st[VO_STEPS_MAX];
    size_t n = vo_split_path(path, strlen(path), st, VO_STEPS_MAX);
    struct fy_node *node = n ? fy_document_root(doc) : NULL;
    for (size_t i = 0; i < n && node; i++)
        node = vo_ychild(node, &st[i]);
    return node;
}

/* Where item i of section sec is written: "mounts[front-left]", a link's bushing
 * "links[rod].bushings.from", "tolerances", "" for the top level. */
static void item_path(const vibopt_problem *p, vo_key_sec sec, size_t i, char *buf, size_t len)
{
    switch (sec) {
    case VO_SEC_TOP: snprintf(buf, len, "%s", ""); return;
    case VO_SEC_TOL: snprintf(buf, len, "tolerances"); return;
    case VO_SEC_BODY: snprintf(buf, len, "bodies[%s]", p->bodies[i].name); return;
    case VO_SEC_LOAD: snprintf(buf, len, "loads[%s]", p->loads[i].name); return;
    case VO_SEC_MOUNT: {
        const vo_mount *m = &p->mounts[i];
        if (!m->link_end) {
            snprintf(buf, len, "mounts[%s]", m->name);
            return;
        }
        const char *end = m->link_end == 1 ? "from" : "to";
        size_t nl = strlen(m->name) - strlen(end) - 1; /* NAME.from, NAME.to */
        snprintf(buf, len, "links[%.*s].bushings.%s", (int)nl, m->name, end);
        return;
    }
    }
}

static void key_path(const vibopt_problem *p, vo_key_sec sec, size_t i, const char *key,
                     char *buf, size_t len)
{
    char item[VO_KEY_TEXT_MAX];
    item_path(p, sec, i, item, sizeof item);
    snprintf(buf, len, "%s%s%s", item, item[0] ? "." : "", key);
}

/* The file's path of key: a link's bushing named as the mount it is ("mounts[rod.from].X",
 * as the numeric keys name it) lives in the file under links[rod].bushings.from, and
 * load_cases[..] (the numeric keys' other name of the list) under loads[..]; every other
 * key is its own path. Returns key or buf. */
static const char *file_key(const vibopt_problem *p, const char *key, char *buf, size_t len)
{
    vo_step st[VO_STEPS_MAX];
    size_t n = vo_split_path(key, strlen(key), st, VO_STEPS_MAX);
    if (n && !st[0].bracket && st[0].len == 10 && !memcmp(st[0].s, "load_cases", 10)) {
        snprintf(buf, len, "loads%s", key + 10);
        return buf;
    }
    if (n < 2 || st[0].bracket || st[0].len != 6 || memcmp(st[0].s, "mounts", 6) ||
        !st[1].bracket)
        return key;
    size_t m = VIBOPT_NOT_FOUND, k = 0, digits = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        if (strlen(p->mounts[i].name) == st[1].len &&
            !memcmp(p->mounts[i].name, st[1].s, st[1].len))
            m = i;
    while (digits < st[1].len && digits < 12 && st[1].s[digits] >= '0' && st[1].s[digits] <= '9')
        k = 10 * k + (size_t)(st[1].s[digits++] - '0');
    if (m == VIBOPT_NOT_FOUND && digits == st[1].len && k < p->nmounts)
        m = k; /* an index: the file's mounts come first, the links' bushings after them */
    if (m == VIBOPT_NOT_FOUND || !p->mounts[m].link_end)
        return key;
    char item[VO_KEY_TEXT_MAX];
    item_path(p, VO_SEC_MOUNT, m, item, sizeof item);
    snprintf(buf, len, "%s%s", item, st[1].s + st[1].len + 1); /* what follows "]" */
    return buf;
}

/* The part of mount m (NULL for none). */
static const vo_part *part_of(const vibopt_problem *p, const vo_mount *m)
{
    for (size_t j = 0; m->part && j < p->design.nparts; j++)
        if (!strcmp(p->design.parts[j].name, m->part))
            return &p->design.parts[j];
    return NULL;
}

typedef struct sync_ctx {
    struct fy_document *doc;
    int failed;
} sync_ctx;

static int put_key(sync_ctx *c, const vibopt_problem *p, vo_key_sec sec, size_t i,
                   const char *key, const char *yaml)
{
    char path[2 * VO_KEY_TEXT_MAX];
    key_path(p, sec, i, key, path, sizeof path);
    if (put_path(c->doc, path, yaml) != 0)
        c->failed = 1;
    return c->failed;
}

static int write_change(void *user, const vibopt_problem *p, const vo_key_row *r, size_t i,
                        const double *v);

/* Mount m's attachment as the file now has it: the mount's own (1), or none written there
 * while its part carries one that the reader gives it (0, *q that part), or neither (0,
 * *q NULL). */
static int own_attachment(sync_ctx *c, const vibopt_problem *p, size_t m, const vo_part **q)
{
    char path[2 * VO_KEY_TEXT_MAX];
    key_path(p, VO_SEC_MOUNT, m, "attachment", path, sizeof path);
    const vo_part *part = part_of(p, &p->mounts[m]);
    *q = part && part->att.present ? part : NULL;
    return node_at(c->doc, path) != NULL;
}

/* The part's attachment (its catalogue item's text, forms and all) written into mount m as
 * the mount's own, so that rates set on it can be written. */
static int copy_part_attachment(sync_ctx *c, const vibopt_problem *p, size_t m,
                                const vo_part *q)
{
    char src[64];
    snprintf(src, sizeof src, "design.catalogue[%zu].attachment", (size_t)(q - p->design.parts));
    struct fy_node *from = node_at(c->doc, src);
    char *yaml = from ? fy_emit_node_to_string(from, FYECF_MODE_FLOW_ONELINE) : NULL;
    if (!yaml)
        c->failed = 1;
    else
        put_key(c, p, VO_SEC_MOUNT, m, "attachment", yaml);
    free(yaml);
    return c->failed;
}

/* A catalogue part chosen for mount m (by the optimiser): name it, drop the mount's curves
 * and dynamic forms where the part gives them (the reader then takes the part's, as the
 * model did), and write every number of the mount as it stands (whichever part it came
 * from before). */
static int write_part(sync_ctx *c, const vibopt_problem *p, size_t m)
{
    const vo_part *q = part_of(p, &p->mounts[m]);
    char yaml[VO_KEY_TEXT_MAX];
    snprintf(yaml, sizeof yaml, "%s", q->name);
    put_key(c, p, VO_SEC_MOUNT, m, "part", yaml);
    static const struct {
        size_t flag;
        const char *key;
    } drops[] = {
        {offsetof(vo_part, has_damping), "damping"}, {offsetof(vo_part, has_travel), "travel"},
        {offsetof(vo_part, has_curves), "curves"}, {offsetof(vo_part, has_dynamic), "dynamic"},
        {offsetof(vo_part, has_dynamic), "loss_factor"},
        {offsetof(vo_part, has_rotational), "rotational_stiffness"},
        {offsetof(vo_part, has_rotational), "rotational_damping"},
        {offsetof(vo_part, att.present), "attachment"},   /* the part's replaces the mount's */
    };
    for (size_t k = 0; k < sizeof drops / sizeof drops[0]; k++)
        if (*(const int *)(const void *)((const char *)q + drops[k].flag))
            put_key(c, p, VO_SEC_MOUNT, m, drops[k].key, NULL);
    const vo_mount *mt = &p->mounts[m];
    for (int r = 0; r < VO_NKEYS && !c->failed; r++) {
        const vo_key_row *row = &vo_key_rows[r];
        double v[VO_KEY_NMAX];
        size_t got;
        char key[VO_KEY_TEXT_MAX];
        if (row->sec != VO_SEC_MOUNT || (mt->link_end && (row->id == VO_KEY_POSITION ||
                                                          row->id == VO_KEY_ORIENTATION)))
            continue;
        snprintf(key, sizeof key, "mounts[%zu].%s", m, row->name);
        if (vibopt_problem_get(p, key, v, VO_KEY_NMAX, &got) == VIBOPT_OK)
            write_change(c, p, row, m, v);
    }
    return c->failed;
}

static int write_change(void *user, const vibopt_problem *p, const vo_key_row *r, size_t i,
                        const double *v)
{
    sync_ctx *c = user;
    if (!r)
        return write_part(c, p, i);
    sbuf b = {NULL, 0, 0, 0};
    const char *key = r->name;
    const vo_mount *m = r->sec == VO_SEC_MOUNT ? &p->mounts[i] : NULL;
    int del = 0;
    switch (r->id) {
    case VO_KEY_INERTIA: /* as the tensor, in place of the moments of inertia */
        put_key(c, p, r->sec, i, "inertia", NULL);
        key = "inertia_tensor";
        sb_add(&b, "[");
        for (int row = 0; row < 3; row++) {
            sb_add(&b, row ? ", " : "");
            sb_vec(&b, v + 3 * row, 3, r->q);
        }
        sb_add(&b, "]");
        break;
    case VO_KEY_TRAVEL:
        del = 1;
        sb_add(&b, "{");
        for (int a = 0; a < 3; a++)
            if (v[3 + a] > 0) {
                double side[2] = {v[a], v[3 + a]};
                sb_add(&b, "%s%c: ", del ? "" : ", ", "uvw"[a]);
                sb_vec(&b, side, 2, r->q);
                del = 0;
            }
        sb_add(&b, "}");
        break;
    case VO_KEY_CRANK_TORQUE:
        del = v[0] == 0;
        sb_num(&b, v[0], r->q);
        break;
    case VO_KEY_ATT_STIFFNESS: case VO_KEY_ATT_DAMPING: { /* the part's, or the mount's own */
        const vo_part *q;
        if (!own_attachment(c, p, i, &q) && q) {
            if (!memcmp(v, r->id == VO_KEY_ATT_STIFFNESS ? q->att.k : q->att.c, 3 * sizeof *v))
                return 0; /* as the part gives it: the reader takes the part's */
            if (copy_part_attachment(c, p, i, q))
                return c->failed;
        }
        sb_vec(&b, v, r->n, r->q);
        break;
    }
    case VO_KEY_LOSS_FACTOR: { /* 0 is the default, unless it keeps a part's dynamic: out */
        const vo_part *q = part_of(p, m);
        del = v[0] == 0 && !(q && q->has_dynamic && !m->dynamic);
        sb_num(&b, v[0], r->q);
        break;
    }
    case VO_KEY_FORCE: case VO_KEY_MOMENT: /* the body it acts on, as the reader needs it */
        if (p->loads[i].body < p->nbodies)
            put_key(c, p, r->sec, i, "body", p->bodies[p->loads[i].body].name);
        sb_vec(&b, v, r->n, r->q);
        break;
    default:
        if (r->n == 1)
            sb_num(&b, v[0], r->q);
        else
            sb_vec(&b, v, r->n, r->q);
        break;
    }
    if (b.bad)
        c->failed = 1;
    else
        put_key(c, p, r->sec, i, key, del ? NULL : b.s);
    free(b.s);
    return c->failed;
}

/* A mount's own curve whose axis rate moved (a stiffness set or scaled): the reader checks
 * a curve against the rate, so the curve is written scaled by k / k_ref, as the model
 * evaluates it (model/law.h). */
static void write_curves(sync_ctx *c, const vibopt_problem *p, size_t m)
{
    const vo_mount *mt = &p->mounts[m];
    char path[2 * VO_KEY_TEXT_MAX];
    for (int a = 0; a < 3 && !c->failed; a++) {
        const vo_law *L = &mt->law[a];
        char key[16];
        snprintf(key, sizeof key, "curves.%c", "uvw"[a]);
        key_path(p, VO_SEC_MOUNT, m, key, path, sizeof path);
        if (L->kind == VO_LAW_LINEAR || mt->k[a] == L->k_ref || !(L->k_ref > 0) ||
            !node_at(c->doc, path))
            continue;
        double s = mt->k[a] / L->k_ref;
        sbuf b = {NULL, 0, 0, 0};
        if (L->kind == VO_LAW_TABLE) {
            sb_add(&b, "[");
            for (size_t j = 0; j < L->npts; j++) {
                sb_add(&b, j ? ", [" : "[");
                sb_num(&b, L->d[j], VO_Q_LENGTH);
                sb_add(&b, ", ");
                sb_num(&b, L->f[j] * s, VO_Q_FORCE);
                sb_add(&b, "]");
            }
            sb_add(&b, "]");
        } else {
            double gap[2] = {L->gap_lo, L->gap_hi};
            sb_add(&b, "{snubber: {gap: ");
            sb_vec(&b, gap, 2, VO_Q_LENGTH);
            sb_add(&b, ", rate: ");
            sb_num(&b, L->rate * s, VO_Q_STIFFNESS);
            sb_add(&b, "}}");
        }
        if (b.bad || put_path(c->doc, path, b.s) != 0)
            c->failed = 1;
        free(b.s);
    }
}

/* Shock tables by absolute path, so that the text reads the same from any directory. */
static void absolute_tables(sync_ctx *c, const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nshocks && !c->failed; i++) {
        char real[PATH_MAX], path[2 * VO_KEY_TEXT_MAX];
        if (!p->shocks[i].file || p->shocks[i].file[0] == '/' ||
            !realpath(p->shocks[i].file, real))
            continue;
        snprintf(path, sizeof path, "shocks[%s].file", p->shocks[i].name);
        struct fy_node *v = fy_node_create_scalar_copy(c->doc, real, strlen(real));
        vo_step st[VO_STEPS_MAX];
        size_t n = vo_split_path(path, strlen(path), st, VO_STEPS_MAX);
        struct fy_node *parent = node_at(c->doc, "shocks");
        parent = parent ? vo_ychild(parent, &st[1]) : NULL;
        if (!v || n != 3 || !parent || vo_yput(c->doc, parent, &st[2], v) != 0) {
            fy_node_free(v);
            c->failed = 1;
        }
    }
}

/* The document of p as it now stands: its text with every change since the read written
 * in. NULL with a message on p. */
static struct fy_document *current_doc(const vibopt_problem *p, int absolute)
{
    if (!p->text || !p->snap) {
        VO_ERR(mut(p), VIBOPT_EARG, "the problem was not read from a file or text: it has "
                                    "no text to edit or write");
        return NULL;
    }
    sync_ctx c = {parse_text(p->text, strlen(p->text)), 0};
    if (!c.doc || !fy_document_root(c.doc)) {
        fy_document_destroy(c.doc);
        VO_ERR(mut(p), VIBOPT_ENOMEM, "out of memory");
        return NULL;
    }
    int rc = vo_key_changes(p, write_change, &c);
    for (size_t m = 0; m < p->nmounts && !c.failed && rc == 0; m++)
        write_curves(&c, p, m);
    if (absolute && !c.failed)
        absolute_tables(&c, p);
    if (rc != 0 || c.failed) {
        fy_document_destroy(c.doc);
        VO_ERR(mut(p), VIBOPT_ENOMEM, "%s: cannot write the changed values into the text",
               p->file ? p->file : "problem");
        return NULL;
    }
    return c.doc;
}

/* --- emitting: block style at the top, a value on one line where it fits ---------------- */

#define EMIT_WIDTH 96

/* n on one line, flow style ("[1 m, 2 m]", "{u: ..}", a scalar as quoted as it must be). */
static char *one_line(struct fy_node *n)
{
    char *s = fy_emit_node_to_string(n, FYECF_MODE_FLOW_ONELINE);
    size_t len = s ? strlen(s) : 0;
    while (len && (s[len - 1] == '\n' || s[len - 1] == ' '))
        s[--len] = '\0';
    return s;
}

static void emit_block(sbuf *b, struct fy_node *n, size_t indent, int dash);

/* A value after "key: " or "- " at column col: on that line when it fits, else below. */
static void emit_value(sbuf *b, struct fy_node *n, size_t indent, size_t col)
{
    char *one = one_line(n);
    if (!one) {
        b->bad = 1;
        return;
    }
    if (fy_node_is_scalar(n) || col + 1 + strlen(one) <= EMIT_WIDTH ||
        (fy_node_is_mapping(n) ? fy_node_mapping_item_count(n) : fy_node_sequence_item_count(n))
            == 0) {
        sb_add(b, " %s\n", one);
    } else {
        sb_add(b, "\n");
        emit_block(b, n, indent, 0);
    }
    free(one);
}

/* A mapping or sequence in block style at indent (dash: its first line follows a "- "). */
static void emit_block(sbuf *b, struct fy_node *n, size_t indent, int dash)
{
    void *it = NULL;
    int first = 1;
    if (fy_node_is_mapping(n)) {
        struct fy_node_pair *pr;
        while ((pr = fy_node_mapping_iterate(n, &it)) != NULL && !b->bad) {
            char *key = one_line(fy_node_pair_key(pr));
            if (!key) {
                b->bad = 1;
                return;
            }
            sb_add(b, "%*s%s:", first && dash ? 0 : (int)indent, "", key);
            emit_value(b, fy_node_pair_value(pr), indent + 2, indent + strlen(key) + 2);
            free(key);
            first = 0;
        }
        return;
    }
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it)) != NULL && !b->bad) {
        sb_add(b, "%*s-", first && dash ? 0 : (int)indent, "");
        char *one = fy_node_is_mapping(item) ? one_line(item) : NULL;
        if (one && strlen(one) + indent + 2 > EMIT_WIDTH && fy_node_mapping_item_count(item)) {
            sb_add(b, " ");
            emit_block(b, item, indent + 2, 1);
        } else {
            emit_value(b, item, indent + 2, indent + 1);
        }
        free(one);
        first = 0;
    }
}

static char *emit(const vibopt_problem *p, struct fy_document *doc)
{
    sbuf b = {NULL, 0, 0, 0};
    struct fy_node *root = fy_document_root(doc);
    /* aliases and merge keys become what they stand for: each value is emitted alone */
    if (fy_document_resolve(doc) != 0 || !(root = fy_document_root(doc))) {
        b.bad = 1;
    } else if (fy_node_is_mapping(root)) {
        emit_block(&b, root, 0, 0);
    } else {
        char *one = one_line(root);
        if (one)
            sb_add(&b, "%s\n", one);
        b.bad |= !one;
        free(one);
    }
    if (b.bad || !b.s) {
        free(b.s);
        VO_ERR(mut(p), VIBOPT_ENOMEM, "out of memory");
        return NULL;
    }
    return b.s;
}

char *vibopt_problem_text(const vibopt_problem *p)
{
    VO_ARG(p, NULL);
    struct fy_document *doc = current_doc(p, 1);
    char *s = doc ? emit(p, doc) : NULL;
    fy_document_destroy(doc);
    if (s)
        mut(p)->errmsg[0] = '\0';
    return s;
}

char *vibopt_problem_get_text(const vibopt_problem *p, const char *key)
{
    VO_ARG(p, NULL);
    if (!key) {
        ERR(mut(p), "vibopt_problem_get_text: NULL argument");
        return NULL;
    }
    struct fy_document *doc = current_doc(p, 0);
    if (!doc)
        return NULL;
    char buf[2 * VO_KEY_TEXT_MAX];
    struct fy_node *n = node_at(doc, file_key(p, key, buf, sizeof buf));
    char *s = n ? one_line(n) : NULL;
    if (!n)
        ERR(mut(p), "%s: no such key in the problem", key);
    else if (!s)
        VO_ERR(mut(p), VIBOPT_ENOMEM, "out of memory");
    else
        mut(p)->errmsg[0] = '\0';
    fy_document_destroy(doc);
    return s;
}

/* --- edits: change the document, re-read it, keep the result only when valid ------------ */

/* Read text as p's file would be read; on success the new problem replaces p's contents. */
static vibopt_status reread(vibopt_problem *p, const char *text)
{
    vibopt_problem *q = vibopt_problem_create();
    if (!q)
        return VO_ERR(p, VIBOPT_ENOMEM, "out of memory");
    vibopt_status st = vibopt_problem_load_string(q, text, strlen(text), p->file);
    if (st != VIBOPT_OK) {
        vo_set_error(p->errmsg, st, "%s", vibopt_errmsg(q));
        vibopt_problem_free(q);
        return st;
    }
    vibopt_problem old = *p;
    *p = *q;
    *q = old;
    vibopt_problem_free(q);
    p->errmsg[0] = '\0';
    return VIBOPT_OK;
}

typedef int (*edit_fn)(vibopt_problem *p, struct fy_document *doc, const void *arg);

static vibopt_status edit(vibopt_problem *p, edit_fn fn, const void *arg)
{
    if (p->is_view)
        return ERR(p, "an optimiser's design is read-only; copy it first (vibopt_problem_copy)");
    struct fy_document *doc = current_doc(p, 0);
    if (!doc)
        return VIBOPT_EARG;
    if (fn(p, doc, arg) != 0) {
        fy_document_destroy(doc);
        return VIBOPT_EARG;
    }
    char *text = emit(p, doc);
    fy_document_destroy(doc);
    if (!text)
        return VIBOPT_ENOMEM;
    vibopt_status st = reread(p, text);
    free(text);
    return st;
}

typedef struct set_arg {
    const char *key, *yaml;
} set_arg;

/* A key the reader takes in one of two spellings, only one at a time (a body's inertia:
 * the moments, or the tensor vibopt_problem_set writes): setting one drops the other. */
static void drop_alternative(struct fy_document *doc, struct fy_node *parent, const vo_step *st)
{
    static const char *const pairs[][2] = {{"inertia", "inertia_tensor"}};
    for (size_t k = 0; !st->bracket && fy_node_is_mapping(parent) &&
                       k < sizeof pairs / sizeof pairs[0]; k++)
        for (int s = 0; s < 2; s++)
            if (strlen(pairs[k][s]) == st->len && !memcmp(pairs[k][s], st->s, st->len) &&
                fy_node_mapping_lookup_by_string(parent, pairs[k][!s], FY_NT))
                vo_yremove_key(doc, parent, pairs[k][!s], strlen(pairs[k][!s]));
}

/* A YAML value from text: NULL with the message on p when it is not YAML. */
static struct fy_node *value_node(vibopt_problem *p, struct fy_document *doc, const char *what,
                                  const char *yaml)
{
    size_t i = strspn(yaml, " \t\r\n");
    struct fy_node *n = yaml[i] ? build_node(doc, yaml) : fy_node_create_scalar_copy(doc, "", 0);
    if (!n)
        ERR(p, "%s: the value is not YAML: '%.60s'", what, yaml);
    return n;
}

/* The document with the new value's aliases resolved (as the text writer resolves them);
 * -1 with the message on p for an alias without its anchor or inside its own (the writer
 * failed on it later, as "out of memory"). */
static int resolve_value(vibopt_problem *p, struct fy_document *doc, const char *what)
{
    if (fy_document_resolve(doc) == 0)
        return 0;
    return ERR(p, "%s: an alias (*name) in the value that cannot be resolved: its anchor "
                  "(&name) is missing or holds the alias itself; write the value out", what), -1;
}

static int set_text_fn(vibopt_problem *p, struct fy_document *doc, const void *arg)
{
    const set_arg *a = arg;
    vo_step st[VO_STEPS_MAX];
    char buf[2 * VO_KEY_TEXT_MAX];
    const char *path = file_key(p, a->key, buf, sizeof buf);
    size_t n = vo_split_path(path, strlen(path), st, VO_STEPS_MAX);
    if (!n)
        return ERR(p, "'%s': expected a key like mounts[front-left].curves", a->key), -1;
    struct fy_node *parent = fy_document_root(doc);
    for (size_t i = 0; i + 1 < n && parent; i++)
        parent = vo_ychild(parent, &st[i]);
    if (!parent)
        return ERR(p, "%s: no such value in the problem", a->key), -1;
    struct fy_node *v = value_node(p, doc, a->key, a->yaml);
    if (!v)
        return -1;
    if (vo_yis_null(v)) {
        fy_node_free(v);
        v = NULL;
    }
    if (!v && !vo_ychild(parent, &st[n - 1]))
        return 0; /* deleting what is absent */
    if (vo_yput(doc, parent, &st[n - 1], v) != 0) {
        fy_node_free(v);
        return ERR(p, "%s: cannot %s here (a key of a mapping, [index], [name] or [+] of a "
                      "list)", a->key, v ? "set" : "delete"), -1;
    }
    if (v)
        drop_alternative(doc, parent, &st[n - 1]);
    return v ? resolve_value(p, doc, a->key) : 0;
}

vibopt_status vibopt_problem_set_text(vibopt_problem *p, const char *key, const char *yaml)
{
    VO_ARG(p, VIBOPT_EARG);
    VO_ARG_MSG(p, key && yaml, "vibopt_problem_set_text: NULL argument");
    set_arg a = {key, yaml};
    return edit(p, set_text_fn, &a);
}

static const char *list_key(vibopt_item what)
{
    switch (what) {
    case VIBOPT_BODIES: return "bodies";
    case VIBOPT_MOUNTS: return "mounts";
    case VIBOPT_LOADS: return "loads";
    case VIBOPT_SHOCKS: case VIBOPT_HARMONICS: case VIBOPT_VARIABLES: case VIBOPT_NITEMS:
        return NULL;
    }
    return NULL;
}

static int add_fn(vibopt_problem *p, struct fy_document *doc, const void *arg)
{
    const set_arg *a = arg;
    struct fy_node *root = fy_document_root(doc);
    struct fy_node *v = value_node(p, doc, a->key, a->yaml);
    if (!v)
        return -1;
    if (!fy_node_is_mapping(v)) {
        fy_node_free(v);
        return ERR(p, "%s: expected a mapping {name: ..., ...}, got '%.60s'", a->key,
                   a->yaml), -1;
    }
    struct fy_node *list = fy_node_mapping_lookup_by_string(root, a->key, FY_NT);
    if (!list || vo_yis_null(list)) {
        struct fy_node *seq = fy_node_create_sequence(doc);
        struct fy_node *k = fy_node_create_scalar_copy(doc, a->key, strlen(a->key));
        if (list)
            vo_yremove_key(doc, root, a->key, strlen(a->key));
        if (!seq || !k || fy_node_mapping_append(root, k, seq) != 0) {
            fy_node_free(seq), fy_node_free(k), fy_node_free(v);
            return VO_ERR(p, VIBOPT_ENOMEM, "out of memory"), -1;
        }
        list = seq;
    }
    if (!fy_node_is_sequence(list) || fy_node_sequence_append(list, v) != 0) {
        fy_node_free(v);
        return ERR(p, "%s: not a list in the problem", a->key), -1;
    }
    return resolve_value(p, doc, a->key);
}

vibopt_status vibopt_problem_add(vibopt_problem *p, vibopt_item what, const char *yaml)
{
    VO_ARG(p, VIBOPT_EARG);
    VO_ARG_MSG(p, yaml, "vibopt_problem_add: NULL argument");
    const char *key = list_key(what);
    if (!key)
        return ERR(p, "vibopt_problem_add: items of kind %d cannot be added (bodies, mounts "
                      "and load cases can)", (int)what);
    set_arg a = {key, yaml};
    return edit(p, add_fn, &a);
}

static int remove_fn(vibopt_problem *p, struct fy_document *doc, const void *arg)
{
    const set_arg *a = arg;
    vo_step st[2] = {{a->key, strlen(a->key), 0}, {a->yaml, strlen(a->yaml), 1}};
    struct fy_node *list = vo_ychild(fy_document_root(doc), &st[0]);
    if (!list || !vo_ychild(list, &st[1]))
        return ERR(p, "%s: no item named '%s' in the file's list (a link's body or bushing "
                      "goes with its link: remove links[..] with vibopt_problem_set_text)",
                   a->key, a->yaml), -1;
    return vo_yput(doc, list, &st[1], NULL) == 0 ? 0 : (ERR(p, "%s[%s]: cannot remove it",
                                                            a->key, a->yaml), -1);
}

vibopt_status vibopt_problem_remove(vibopt_problem *p, vibopt_item what, const char *name)
{
    VO_ARG(p, VIBOPT_EARG);
    VO_ARG_MSG(p, name, "vibopt_problem_remove: NULL argument");
    const char *key = list_key(what);
    if (!key)
        return ERR(p, "vibopt_problem_remove: items of kind %d cannot be removed (bodies, "
                      "mounts and load cases can)", (int)what);
    if (vibopt_problem_find(p, what, name) == VIBOPT_NOT_FOUND)
        return ERR(p, "%s: no item named '%s'", key, name);
    set_arg a = {key, name};
    return edit(p, remove_fn, &a);
}

/* --- the file -------------------------------------------------------------------------------- */

vibopt_status vibopt_problem_write(const vibopt_problem *p, const char *path)
{
    VO_ARG(p, VIBOPT_EARG);
    VO_ARG_MSG(mut(p), path && path[0], "vibopt_problem_write: NULL or empty path");
    if (!p->text)
        return ERR(mut(p), "%s: the problem was not read from a file or text: nothing to "
                           "write", path);
    char *text = vibopt_problem_text(p);
    if (!text)
        return VIBOPT_ENOMEM;
    /* a file the reader would refuse is not written */
    vibopt_problem *q = vibopt_problem_create();
    vibopt_status st = q ? vibopt_problem_load_string(q, text, strlen(text), path)
                         : VIBOPT_ENOMEM;
    if (st != VIBOPT_OK) {
        VO_ERR(mut(p), st, "%s", q ? vibopt_errmsg(q) : "out of memory");
        vibopt_problem_free(q);
        free(text);
        return st;
    }
    vibopt_problem_free(q);
    char dir[VO_PATH_MAX];
    const char *slash = strrchr(path, '/');
    const char *name = slash ? slash + 1 : path;
    size_t dl = slash ? (size_t)(slash - path) : 0;
    if (dl >= sizeof dir) {
        free(text);
        return VO_ERR(mut(p), VIBOPT_EIO, "%s: path too long", path);
    }
    if (slash) {
        memcpy(dir, path, dl ? dl : 1);
        dir[dl ? dl : 1] = '\0';
    } else {
        strcpy(dir, ".");
    }
    vo_outfile o;
    char err[VO_ERRMSG_MAX];
    st = vo_outfile_open(&o, strcmp(dir, "/") ? dir : "", name, err);
    if (st == VIBOPT_OK) {
        fputs(text, o.f);
        st = vo_outfile_commit(&o, err);
    }
    free(text);
    if (st != VIBOPT_OK)
        return VO_ERR(mut(p), VIBOPT_EIO, "%s: cannot write the problem file (%s)", path, err);
    mut(p)->errmsg[0] = '\0';
    return VIBOPT_OK;
}
