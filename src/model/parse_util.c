/* model/parse_util.c: key paths, locations, messages and typed field readers of the problem
 * reader. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "model/parse_impl.h"

/* ---- key path and locations ------------------------------------------------------------ */

static void path_append(vo_pctx *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void path_append(vo_pctx *c, const char *fmt, ...)
{
    va_list ap;
    size_t room = sizeof c->path - c->plen;
    va_start(ap, fmt);
    int w = vsnprintf(c->path + c->plen, room, fmt, ap);
    va_end(ap);
    if (w > 0)
        c->plen += (size_t)w < room ? (size_t)w : room - 1;
}

/* Location of a node in the source; 0 when it has none (empty collection, null value). */
static int raw_loc(struct fy_node *n, vo_loc *out, int depth)
{
    if (!n || depth > 16)
        return 0;
    if (fy_node_is_scalar(n)) {
        struct fy_token *t = fy_node_get_scalar_token(n);
        const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
        if (!m)
            return 0;
        out->line = m->line + 1;
        out->col = m->column + 1;
        return 1;
    }
    void *it = NULL;
    if (fy_node_is_mapping(n)) {
        struct fy_node_pair *pr = fy_node_mapping_iterate(n, &it);
        return pr && raw_loc(fy_node_pair_key(pr), out, depth + 1);
    }
    if (fy_node_is_sequence(n))
        return raw_loc(fy_node_sequence_iterate(n, &it), out, depth + 1);
    return 0;
}

vo_loc vo_pnode_loc(const vo_pctx *c, struct fy_node *n)
{
    vo_loc l = {0, 0};
    if (!raw_loc(n, &l, 0))
        l = c->loc;
    if (l.line <= 0 || l.col <= 0)
        l.line = 1, l.col = 1;
    return l;
}

vo_pmark vo_ppush_key(vo_pctx *c, const char *key, struct fy_node *key_node)
{
    vo_pmark m = {c->plen, c->loc};
    path_append(c, c->plen ? ".%s" : "%s", key);
    if (key_node)
        c->loc = vo_pnode_loc(c, key_node);
    return m;
}

vo_pmark vo_ppush_index(vo_pctx *c, size_t i, struct fy_node *item)
{
    vo_pmark m = {c->plen, c->loc};
    path_append(c, "[%zu]", i);
    if (item)
        c->loc = vo_pnode_loc(c, item);
    return m;
}

void vo_ppop(vo_pctx *c, vo_pmark m)
{
    c->plen = m.plen;
    c->path[c->plen] = '\0';
    c->loc = m.loc;
}

vibopt_status vo_perr(vo_pctx *c, struct fy_node *n, const char *fmt, ...)
{
    char msg[VO_ERRMSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    vo_loc l = vo_pnode_loc(c, n);
    if (c->plen)
        return VO_ERR(c->p, VIBOPT_EINPUT, "%s:%d:%d: %s: %s", c->file, l.line, l.col, c->path,
                      msg);
    return VO_ERR(c->p, VIBOPT_EINPUT, "%s:%d:%d: %s", c->file, l.line, l.col, msg);
}

vibopt_status vo_pnomem(vo_pctx *c)
{
    return VO_ERR(c->p, VIBOPT_ENOMEM, "%s: out of memory", c->file);
}

/* ---- nodes ------------------------------------------------------------------------------ */

struct fy_node *vo_pderef(struct fy_node *n)
{
    if (n && fy_node_is_alias(n))
        return fy_node_resolve_alias(n);
    return n;
}

/* A plain empty, "~" or "null" scalar: YAML's null. */
int vo_pis_null(struct fy_node *n)
{
    size_t len;
    const char *s;
    if (!n)
        return 1;
    if (!fy_node_is_scalar(n) || fy_node_get_style(n) != FYNS_PLAIN)
        return 0;
    s = fy_node_get_scalar(n, &len);
    return !s || len == 0 || (len == 1 && s[0] == '~') ||
           (len == 4 && (!memcmp(s, "null", 4) || !memcmp(s, "Null", 4) || !memcmp(s, "NULL", 4)));
}

const char *vo_pdescribe(struct fy_node *n, char *buf, size_t len)
{
    size_t sl;
    const char *s;
    if (n && fy_node_is_alias(n) && !vo_pderef(n) && (s = fy_node_get_scalar(n, &sl)) != NULL)
        snprintf(buf, len, "*%.*s, an alias of an unknown anchor", (int)(sl > 40 ? 40 : sl), s);
    else if (vo_pis_null(n))
        snprintf(buf, len, "nothing");
    else if (fy_node_is_sequence(n))
        snprintf(buf, len, "a list of %d item%s", fy_node_sequence_item_count(n),
                 fy_node_sequence_item_count(n) == 1 ? "" : "s");
    else if (fy_node_is_mapping(n))
        snprintf(buf, len, "a mapping");
    else if ((s = fy_node_get_scalar(n, &sl)) != NULL)
        snprintf(buf, len, "'%.*s%s'", (int)(sl > 48 ? 48 : sl), s, sl > 48 ? "..." : "");
    else
        snprintf(buf, len, "an unreadable value");
    return buf;
}

vibopt_status vo_pscalar(vo_pctx *c, struct fy_node *n, const char *what, const char **s,
                         size_t *len)
{
    char d[96];
    if (n && fy_node_is_alias(n) && !vo_pderef(n))
        return vo_perr(c, n, "alias to an unknown anchor");
    n = vo_pderef(n);
    if (vo_pis_null(n))
        return vo_perr(c, n, "expected %s, got nothing", what);
    if (!fy_node_is_scalar(n))
        return vo_perr(c, n, "expected %s, got %s", what, vo_pdescribe(n, d, sizeof d));
    *s = fy_node_get_scalar(n, len);
    if (!*s)
        return vo_perr(c, n, "expected %s, got an unreadable value", what);
    return VIBOPT_OK;
}

static int key_is(struct fy_node *k, const char *key)
{
    size_t len;
    const char *s = (k && fy_node_is_scalar(k)) ? fy_node_get_scalar(k, &len) : NULL;
    return s && len == strlen(key) && memcmp(s, key, len) == 0;
}

vibopt_status vo_pcheck_keys(vo_pctx *c, struct fy_node *n, const char *const *allowed)
{
    char list[512] = "", d[96];
    size_t used = 0;
    for (size_t i = 0; allowed[i]; i++) {
        int w = snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", allowed[i]);
        if (w > 0)
            used += (size_t)w < sizeof list - used ? (size_t)w : sizeof list - used - 1;
    }
    if (!n || !fy_node_is_mapping(n))
        return vo_perr(c, n, "expected a mapping with keys %s; got %s", list,
                       vo_pdescribe(n, d, sizeof d));
    void *it = NULL;
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)) != NULL) {
        struct fy_node *k = fy_node_pair_key(pr);
        size_t i = 0;
        if (!k || !fy_node_is_scalar(k))
            return vo_perr(c, k ? k : n, "expected a plain key (%s), got %s", list,
                           vo_pdescribe(k, d, sizeof d));
        while (allowed[i] && !key_is(k, allowed[i]))
            i++;
        if (!allowed[i])
            return vo_perr(c, k, "unknown key %s (expected one of: %s)",
                           vo_pdescribe(k, d, sizeof d), list);
    }
    return VIBOPT_OK;
}

struct fy_node *vo_pget(struct fy_node *map, const char *key, struct fy_node **key_node)
{
    void *it = NULL;
    struct fy_node_pair *pr;
    if (key_node)
        *key_node = NULL;
    if (!map || !fy_node_is_mapping(map))
        return NULL;
    while ((pr = fy_node_mapping_iterate(map, &it)) != NULL) {
        if (key_is(fy_node_pair_key(pr), key)) {
            struct fy_node *v = fy_node_pair_value(pr);
            if (key_node)
                *key_node = fy_node_pair_key(pr);
            /* an unresolvable alias stays as it is, for vo_pscalar to report */
            return vo_pderef(v) ? vo_pderef(v) : v;
        }
    }
    return NULL;
}

/* ---- node readers ----------------------------------------------------------------------- */

static void what_quantity(vo_quantity q, char *buf, size_t len)
{
    if (q == VO_Q_NONE)
        snprintf(buf, len, "a number");
    else
        snprintf(buf, len, "%s (%s)", vo_quantity_a(q), vo_quantity_units(q));
}

/* "got" text of a number: as written, with the default unit when it has none. */
static void as_written(const vo_pctx *c, vo_quantity q, const char *s, size_t len, char *buf,
                       size_t blen)
{
    double v;
    const char *unit = c->units.name[q];
    if (vo_units_number(s, len, &v) && unit && unit[0] && q != VO_Q_PERCENT)
        snprintf(buf, blen, "%.*s %s", (int)(len > 48 ? 48 : len), s, unit);
    else
        snprintf(buf, blen, "%.*s", (int)(len > 48 ? 48 : len), s);
}

/* The last key of c's path ("ratio" of "mounts[0].dynamic.ratio", "position" of
 * "mounts[1].position[2]") into buf; NULL when the path has none. */
static const char *last_key(const vo_pctx *c, char *buf, size_t blen)
{
    const char *dot = strrchr(c->path, '.');
    const char *k = dot ? dot + 1 : c->path;
    size_t n = strcspn(k, "[");
    if (n == 0 || n >= blen)
        return NULL;
    memcpy(buf, k, n);
    buf[n] = '\0';
    return buf;
}

vibopt_status vo_pnum_node(vo_pctx *c, struct fy_node *n, vo_quantity q, unsigned flags,
                           double *out)
{
    char what[96], err[VO_UNITS_ERR_MAX], got[96], key[64];
    const char *s;
    size_t len;
    double v;
    what_quantity(q, what, sizeof what);
    VO_TRY(vo_pscalar(c, n, what, &s, &len));
    n = vo_pderef(n);
    if (vo_units_parse(&c->units, q, s, len, &v, err) != VIBOPT_OK)
        return vo_perr(c, n, "%s", err);
    if (((flags & VO_POS) && !(v > 0)) || ((flags & VO_NONNEG) && v < 0)) {
        as_written(c, q, s, len, got, sizeof got);
        return vo_perr(c, n, "must be %s, got %s", (flags & VO_POS) ? "positive" : "non-negative",
                       got);
    }
    if (!vo_units_plausible(q, last_key(c, key, sizeof key), v, err, sizeof err))
        return vo_perr(c, n, "%s", err);
    *out = v;
    return VIBOPT_OK;
}

vibopt_status vo_pseq_node(vo_pctx *c, struct fy_node *n, size_t *count)
{
    char d[96];
    n = vo_pderef(n);
    if (!n || !fy_node_is_sequence(n))
        return vo_perr(c, n, "expected a list, got %s", vo_pdescribe(n, d, sizeof d));
    int k = fy_node_sequence_item_count(n);
    *count = k > 0 ? (size_t)k : 0;
    return VIBOPT_OK;
}

vibopt_status vo_pvec_node(vo_pctx *c, struct fy_node *n, vo_quantity q, unsigned flags,
                           size_t count, double *out)
{
    char d[96];
    const char *qn = q == VO_Q_NONE ? "number" : vo_quantity_name(q);
    n = vo_pderef(n);
    if (!n || !fy_node_is_sequence(n) || (size_t)fy_node_sequence_item_count(n) != count)
        return vo_perr(c, n, "expected a list of %zu %s%s%s%s%s, got %s", count, qn,
                       count == 1 ? "" : "s", q == VO_Q_NONE ? "" : " [",
                       q == VO_Q_NONE ? "" : vo_quantity_units(q), q == VO_Q_NONE ? "" : "]",
                       vo_pdescribe(n, d, sizeof d));
    void *it = NULL;
    struct fy_node *item;
    for (size_t i = 0; (item = fy_node_sequence_iterate(n, &it)) != NULL; i++) {
        vo_pmark m = vo_ppush_index(c, i, item);
        VO_TRY(vo_pnum_node(c, item, q, flags, &out[i]));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

/* Axis names accepted as directions. */
static const struct {
    const char *name;
    double v[3];
} axes[] = {
    {"x", {1, 0, 0}},  {"y", {0, 1, 0}},  {"z", {0, 0, 1}},  {"+x", {1, 0, 0}},
    {"+y", {0, 1, 0}}, {"+z", {0, 0, 1}}, {"-x", {-1, 0, 0}}, {"-y", {0, -1, 0}},
    {"-z", {0, 0, -1}},
};

vibopt_status vo_pdir_node(vo_pctx *c, struct fy_node *n, double dir[3])
{
    char d[96];
    double v[3];
    n = vo_pderef(n);
    if (n && fy_node_is_scalar(n) && !vo_pis_null(n)) {
        size_t len;
        const char *s = fy_node_get_scalar(n, &len);
        for (size_t i = 0; s && i < sizeof axes / sizeof axes[0]; i++)
            if (strlen(axes[i].name) == len && memcmp(axes[i].name, s, len) == 0) {
                memcpy(dir, axes[i].v, sizeof v);
                return VIBOPT_OK;
            }
        return vo_perr(c, n, "expected an axis (x, y, z, -x, -y, -z) or a vector [x, y, z], got %s",
                       vo_pdescribe(n, d, sizeof d));
    }
    if (!n || !fy_node_is_sequence(n))
        return vo_perr(c, n, "expected an axis (x, y, z, -x, -y, -z) or a vector [x, y, z], got %s",
                       vo_pdescribe(n, d, sizeof d));
    VO_TRY(vo_pvec_node(c, n, VO_Q_NONE, 0, 3, v));
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0) || !isfinite(len))
        return vo_perr(c, n, "direction must have a non-zero length, got [%g, %g, %g]", v[0],
                       v[1], v[2]);
    for (int i = 0; i < 3; i++)
        dir[i] = v[i] / len;
    return VIBOPT_OK;
}

int vo_psafe_name(const char *s, size_t len)
{
    if (len == 0 || len > VO_NAME_MAX || s[0] == '.')
        return 0;
    for (size_t i = 0; i < len; i++) {
        char ch = s[i];
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '.' || ch == '_' || ch == '-'))
            return 0;
    }
    return 1;
}

vibopt_status vo_pname_node(vo_pctx *c, struct fy_node *n, char **out)
{
    const char *s;
    size_t len;
    char d[96];
    VO_TRY(vo_pscalar(c, n, "a name", &s, &len));
    n = vo_pderef(n);
    if (!vo_psafe_name(s, len))
        return vo_perr(c, n,
                       "expected a name of letters, digits, '.', '_' and '-' (at most %d, "
                       "not starting with '.'), got %s",
                       VO_NAME_MAX, vo_pdescribe(n, d, sizeof d));
    *out = malloc(len + 1);
    if (!*out)
        return vo_pnomem(c);
    memcpy(*out, s, len);
    (*out)[len] = '\0';
    return VIBOPT_OK;
}

/* ---- field readers ---------------------------------------------------------------------- */

/* Look key up; when present push it on the path. */
static int field(vo_pctx *c, struct fy_node *map, const char *key, struct fy_node **val,
                 vo_pmark *m, int *has)
{
    struct fy_node *k;
    *val = vo_pget(map, key, &k);
    if (has)
        *has = k != NULL;
    if (!k)
        return 0;
    *m = vo_ppush_key(c, key, k);
    return 1;
}

static vibopt_status missing(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags)
{
    if (flags & VO_REQ)
        return vo_perr(c, map, "missing required key '%s'", key);
    return VIBOPT_OK;
}

vibopt_status vo_pnum(vo_pctx *c, struct fy_node *map, const char *key, vo_quantity q,
                      unsigned flags, double *out, int *has)
{
    struct fy_node *v;
    vo_pmark m;
    if (!field(c, map, key, &v, &m, has))
        return missing(c, map, key, flags);
    VO_TRY(vo_pnum_node(c, v, q, flags, out));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_pvec(vo_pctx *c, struct fy_node *map, const char *key, vo_quantity q,
                      unsigned flags, size_t count, double *out, int *has)
{
    struct fy_node *v;
    vo_pmark m;
    if (!field(c, map, key, &v, &m, has))
        return missing(c, map, key, flags);
    VO_TRY(vo_pvec_node(c, v, q, flags, count, out));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* Integer text: [+-]digits (a JSON/YAML integer), in [min, max]. */
static int parse_long(const char *s, size_t len, long min, long max, long *out)
{
    char buf[32];
    char *end;
    while (len && (*s == ' ' || *s == '\t'))
        s++, len--;
    while (len && (s[len - 1] == ' ' || s[len - 1] == '\t'))
        len--;
    if (len == 0 || len >= sizeof buf)
        return 0;
    memcpy(buf, s, len);
    buf[len] = '\0';
    for (size_t i = (buf[0] == '-' || buf[0] == '+') ? 1 : 0; i < len; i++)
        if (buf[i] < '0' || buf[i] > '9')
            return 0;
    errno = 0;
    long v = strtol(buf, &end, 10);
    if (errno || *end || v < min || v > max)
        return 0;
    *out = v;
    return 1;
}

vibopt_status vo_pint(vo_pctx *c, struct fy_node *map, const char *key, long min, long max,
                      unsigned flags, long *out, int *has)
{
    struct fy_node *v;
    vo_pmark m;
    const char *s;
    size_t len;
    char d[96];
    if (!field(c, map, key, &v, &m, has))
        return missing(c, map, key, flags);
    VO_TRY(vo_pscalar(c, v, "an integer", &s, &len));
    if (!parse_long(s, len, min, max, out)) {
        if (max == LONG_MAX)
            return vo_perr(c, v, "expected an integer >= %ld, got %s", min,
                           vo_pdescribe(v, d, sizeof d));
        return vo_perr(c, v, "expected an integer from %ld to %ld, got %s", min, max,
                       vo_pdescribe(v, d, sizeof d));
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_pbool(vo_pctx *c, struct fy_node *map, const char *key, int *out, int *has)
{
    static const char *const yes[] = {"true", "True", "TRUE"}, *const no[] = {"false", "False",
                                                                            "FALSE"};
    struct fy_node *v;
    vo_pmark m;
    const char *s;
    size_t len;
    char d[96];
    if (!field(c, map, key, &v, &m, has))
        return VIBOPT_OK;
    VO_TRY(vo_pscalar(c, v, "true or false", &s, &len));
    for (int i = 0; i < 3; i++) {
        if (len == strlen(yes[i]) && !memcmp(s, yes[i], len)) {
            *out = 1;
            vo_ppop(c, m);
            return VIBOPT_OK;
        }
        if (len == strlen(no[i]) && !memcmp(s, no[i], len)) {
            *out = 0;
            vo_ppop(c, m);
            return VIBOPT_OK;
        }
    }
    return vo_perr(c, v, "expected true or false, got %s", vo_pdescribe(v, d, sizeof d));
}

vibopt_status vo_pdir(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags,
                      double dir[3], int *has)
{
    struct fy_node *v;
    vo_pmark m;
    if (!field(c, map, key, &v, &m, has))
        return missing(c, map, key, flags);
    VO_TRY(vo_pdir_node(c, v, dir));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_pstr(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags,
                      const char **s, size_t *len, int *has)
{
    struct fy_node *v;
    vo_pmark m;
    if (!field(c, map, key, &v, &m, has))
        return missing(c, map, key, flags);
    VO_TRY(vo_pscalar(c, v, "a text", s, len));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static const char *name_at(const void *arr, size_t i, size_t stride)
{
    return *(char *const *)(const void *)((const char *)arr + i * stride);
}

size_t vo_pfind(const void *arr, size_t n, size_t stride, const char *s, size_t len)
{
    for (size_t i = 0; i < n; i++) {
        const char *nm = name_at(arr, i, stride);
        if (nm && strlen(nm) == len && memcmp(nm, s, len) == 0)
            return i;
    }
    return VO_NONE;
}

vibopt_status vo_pname(vo_pctx *c, struct fy_node *map, const char *key, void *arr, size_t i,
                       size_t stride, const char *what)
{
    struct fy_node *v;
    vo_pmark m;
    char **out = (char **)(void *)((char *)arr + i * stride);
    if (!field(c, map, key, &v, &m, NULL))
        return missing(c, map, key, VO_REQ);
    VO_TRY(vo_pname_node(c, v, out));
    size_t first = vo_pfind(arr, i, stride, *out, strlen(*out));
    if (first != VO_NONE)
        return vo_perr(c, v, "duplicate %s name '%s' (already used by item %zu)", what, *out,
                       first);
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_pref(vo_pctx *c, struct fy_node *map, const char *key, const char *what,
                      const void *arr, size_t n, size_t stride, unsigned flags, size_t *out,
                      int *has)
{
    struct fy_node *v;
    vo_pmark m;
    const char *s;
    size_t len, idx, used = 0;
    char known[256] = "", d[96];
    if (!field(c, map, key, &v, &m, has))
        return missing(c, map, key, flags);
    VO_TRY(vo_pscalar(c, v, "a name", &s, &len));
    idx = vo_pfind(arr, n, stride, s, len);
    if (idx == VO_NONE) {
        for (size_t i = 0; i < n && used + 1 < sizeof known; i++) {
            int w = snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "",
                             name_at(arr, i, stride));
            if (w > 0)
                used += (size_t)w < sizeof known - used ? (size_t)w : sizeof known - used - 1;
        }
        return vo_perr(c, v, "unknown %s %s (%s%s)", what, vo_pdescribe(v, d, sizeof d),
                       n ? "known: " : "none defined", known);
    }
    *out = idx;
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* Largest list of each kind: the model and its workspaces grow with the square (modal)
 * or the product (shock outputs) of these, so a typo of a generator must not go unnoticed. */
static size_t list_max(const char *key)
{
    static const struct {
        const char *key;
        size_t max;
    } limits[] = {{"bodies", VO_BODIES_MAX}, {"mounts", VO_MOUNTS_MAX}};
    for (size_t i = 0; i < sizeof limits / sizeof limits[0]; i++)
        if (strcmp(limits[i].key, key) == 0)
            return limits[i].max;
    return VO_LIST_MAX;
}

vibopt_status vo_plist(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags,
                       const char *what, size_t stride, void **arr, size_t *n, vo_pitem_fn fn)
{
    struct fy_node *v, *item;
    vo_pmark m;
    size_t count;
    void *it = NULL;
    if (!field(c, map, key, &v, &m, NULL)) {
        if (flags & VO_REQ)
            return vo_perr(c, map, "missing required key '%s' (at least one %s)", key, what);
        return VIBOPT_OK;
    }
    VO_TRY(vo_pseq_node(c, v, &count));
    v = vo_pderef(v);
    if (count == 0 && (flags & VO_REQ))
        return vo_perr(c, v, "at least one %s required, got an empty list", what);
    if (count > list_max(key))
        return vo_perr(c, v, "too many entries: %zu (at most %zu, one %s each)", count,
                       list_max(key), what);
    *arr = calloc(count ? count : 1, stride);
    if (!*arr)
        return vo_pnomem(c);
    *n = count;
    for (size_t i = 0; (item = fy_node_sequence_iterate(v, &it)) != NULL && i < count; i++) {
        vo_pmark mi = vo_ppush_index(c, i, item);
        VO_TRY(fn(c, vo_pderef(item) ? vo_pderef(item) : item, i));
        vo_ppop(c, mi);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_pbands(vo_pctx *c, struct fy_node *n, double **bands, size_t *nbands)
{
    size_t count;
    void *it = NULL;
    struct fy_node *item;
    VO_TRY(vo_pseq_node(c, n, &count));
    n = vo_pderef(n);
    double *b = realloc(*bands, (*nbands + count + 1) * 2 * sizeof *b);
    if (!b)
        return vo_pnomem(c);
    *bands = b;
    for (size_t i = 0; (item = fy_node_sequence_iterate(n, &it)) != NULL && i < count; i++) {
        vo_pmark m = vo_ppush_index(c, i, item);
        double ab[2];
        VO_TRY(vo_pvec_node(c, item, VO_Q_FREQUENCY, VO_NONNEG, 2, ab));
        if (!(ab[0] < ab[1]))
            return vo_perr(c, item, "expected a band [low, high] with low < high, got [%g, %g] Hz",
                           ab[0], ab[1]);
        b[2 * *nbands] = ab[0];
        b[2 * *nbands + 1] = ab[1];
        (*nbands)++;
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

/* ---- files ------------------------------------------------------------------------------ */

vibopt_status vo_pread_file(const char *path, char **buf, size_t *len, char *err, size_t errlen)
{
    struct stat st;
    FILE *f = fopen(path, "rb");
    *buf = NULL;
    *len = 0;
    if (!f) {
        snprintf(err, errlen, "cannot read: %s", strerror(errno));
        return VIBOPT_EIO;
    }
    if (fstat(fileno(f), &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            fclose(f);
            snprintf(err, errlen, "cannot read: %s", strerror(EISDIR));
            return VIBOPT_EIO;
        }
        if (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > VO_FILE_MAX) {
            fclose(f);
            snprintf(err, errlen, "file too large (%lld bytes; the limit is 16 MiB)",
                     (long long)st.st_size);
            return VIBOPT_EINPUT;
        }
    }
    size_t cap = 65536, n = 0;
    char *b = malloc(cap + 1);
    while (b) {
        if (n == cap) {
            char *nb = realloc(b, 2 * cap + 1);
            if (!nb) {
                free(b);
                b = NULL;
                break;
            }
            b = nb, cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - n, f);
        n += got;
        if (got == 0 || n > VO_FILE_MAX)
            break;
    }
    int rerr = ferror(f) ? errno : 0;
    fclose(f);
    if (!b || rerr || n > VO_FILE_MAX) {
        free(b);
        if (rerr)
            snprintf(err, errlen, "cannot read: %s", strerror(rerr));
        else if (n > VO_FILE_MAX)
            snprintf(err, errlen, "file too large (more than 16 MiB)");
        else
            snprintf(err, errlen, "cannot read: out of memory");
        return n > VO_FILE_MAX && !rerr ? VIBOPT_EINPUT : VIBOPT_EIO;
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    return VIBOPT_OK;
}

const char *vo_pshow(const vo_pctx *c, vo_quantity q, double si, char *buf, size_t len)
{
    const char *u = c->units.name[q];
    snprintf(buf, len, "%.6g%s%s", si / c->units.scale[q], u && u[0] ? " " : "", u ? u : "");
    return buf;
}

static vibopt_status travel_axis(vo_pctx *c, struct fy_node *n, vo_travel *t, int a)
{
    double lh[2];
    VO_TRY(vo_pvec_node(c, n, VO_Q_LENGTH, 0, 2, lh));
    char lo[64], hi[64];
    if (!(lh[0] < 0 && lh[1] > 0))
        return vo_perr(c, n, "expected [lo, hi], the negative and positive side's limits, "
                       "with lo < 0 < hi, got "
                       "[%s, %s]", vo_pshow(c, VO_Q_LENGTH, lh[0], lo, sizeof lo),
                       vo_pshow(c, VO_Q_LENGTH, lh[1], hi, sizeof hi));
    t->lo[a] = lh[0];
    t->hi[a] = lh[1];
    return VIBOPT_OK;
}

vibopt_status vo_ptravel(vo_pctx *c, struct fy_node *map, vo_travel *t, double sym[3], int *has)
{
    static const char *const axis_keys[] = {"u", "v", "w", NULL};
    struct fy_node *k, *v = vo_pderef(vo_pget(map, "travel", &k));
    *has = k != NULL;
    if (!k)
        return VIBOPT_OK;
    if (!v || !fy_node_is_mapping(v)) {
        VO_TRY(vo_pvec(c, map, "travel", VO_Q_LENGTH, VO_POS, 3, sym, NULL));
        for (int a = 0; a < 3; a++) {
            t->lo[a] = -sym[a];
            t->hi[a] = sym[a];
        }
        return VIBOPT_OK;
    }
    vo_pmark m = vo_ppush_key(c, "travel", k);
    VO_TRY(vo_pcheck_keys(c, v, axis_keys));
    for (int a = 0; a < 3; a++) {
        struct fy_node *ak, *av = vo_pderef(vo_pget(v, axis_keys[a], &ak));
        if (!ak)
            continue;
        vo_pmark ma = vo_ppush_key(c, axis_keys[a], ak);
        VO_TRY(travel_axis(c, av, t, a));
        vo_ppop(c, ma);
        sym[a] = fmin(-t->lo[a], t->hi[a]);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}
