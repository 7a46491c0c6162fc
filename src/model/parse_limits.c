/* model/parse_limits.c: bounds on what the problem reader accepts before it interprets anything:
 * UTF-8 text, nesting depth, alias-expanded size and string lengths. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

/* Length of the well-formed UTF-8 sequence at s[0..n) (1..4), 0 when it is malformed:
 * overlong forms, surrogates and code points above U+10FFFF are refused (RFC 3629). */
static size_t utf8_seq(const unsigned char *s, size_t n)
{
    unsigned char b = s[0];
    size_t len;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b < 0x80)
        return 1;
    if (b >= 0xC2 && b <= 0xDF)
        len = 2;
    else if (b >= 0xE0 && b <= 0xEF) {
        len = 3;
        if (b == 0xE0)
            lo = 0xA0;          /* overlong */
        else if (b == 0xED)
            hi = 0x9F;          /* surrogates */
    } else if (b >= 0xF0 && b <= 0xF4) {
        len = 4;
        if (b == 0xF0)
            lo = 0x90;          /* overlong */
        else if (b == 0xF4)
            hi = 0x8F;          /* above U+10FFFF */
    } else
        return 0;
    if (n < len || s[1] < lo || s[1] > hi)
        return 0;
    for (size_t i = 2; i < len; i++)
        if (s[i] < 0x80 || s[i] > 0xBF)
            return 0;
    return len;
}

vibopt_status vo_pcheck_text(vo_pctx *c, const char *text, size_t len)
{
    const unsigned char *s = (const unsigned char *)text;
    int line = 1, col = 1;
    for (size_t i = 0; i < len; col++) {
        size_t k = utf8_seq(s + i, len - i);
        if (k == 0)
            return VO_ERR(c->p, VIBOPT_EINPUT,
                          "%s:%d:%d: invalid UTF-8 byte 0x%02X (a problem file is UTF-8 text)",
                          c->file, line, col, s[i]);
        if (k == 1 && (s[i] < 0x20 || s[i] == 0x7F) && s[i] != '\t' && s[i] != '\n' &&
            s[i] != '\r')
            return VO_ERR(c->p, VIBOPT_EINPUT,
                          "%s:%d:%d: control character 0x%02X (a problem file is text; write "
                          "it as an escape in a double-quoted string)",
                          c->file, line, col, s[i]);
        if (s[i] == '\n')
            line++, col = 0;
        i += k;
    }
    return VIBOPT_OK;
}

/* Walk of the document as the reader sees it, aliases followed: every node counts once
 * per path that reaches it, so a "billion laughs" document exceeds the budget after at
 * most VO_NODES_MAX steps instead of expanding. */
/* An anchored value already walked: how many values it expands to and how deep it nests,
 * so that every further alias of it costs one lookup, not a walk (an alias bomb of a few
 * hundred bytes names a million values: walking each took seconds under the sanitizers). */
typedef struct alias_memo {
    struct fy_node *target;
    size_t count;
    int height;
} alias_memo;

typedef struct tree_walk {
    vo_pctx *c;
    size_t nodes;
    struct fy_node *alias;      /* outermost alias being expanded: where messages point */
    int deepest;                /* the deepest level reached so far */
    alias_memo *memo;           /* open addressing on the target's address; cap a power of 2 */
    size_t nmemo, cap;
} tree_walk;

static vibopt_status walk(tree_walk *w, struct fy_node *n, int depth);

static vibopt_status walk_scalar(tree_walk *w, struct fy_node *n)
{
    size_t len = 0;
    const char *s = fy_node_get_scalar(n, &len);
    if (s && len > VO_STRING_MAX)
        return vo_perr(w->c, n, "a text of %zu bytes (the longest allowed is %d)", len,
                       VO_STRING_MAX);
    return VIBOPT_OK;
}

/* The key path follows the walk, so that a message names the key (e.g. a tag's). */
static vo_pmark push_key(vo_pctx *c, struct fy_node *key)
{
    char buf[64] = "?";
    size_t len = 0;
    const char *s = fy_node_is_scalar(key) ? fy_node_get_scalar(key, &len) : NULL;
    if (s)
        snprintf(buf, sizeof buf, "%.*s", (int)(len < sizeof buf ? len : sizeof buf - 1), s);
    return vo_ppush_key(c, buf, key);
}

static vibopt_status walk_children(tree_walk *w, struct fy_node *n, int depth)
{
    void *it = NULL;
    size_t i = 0;
    if (fy_node_is_sequence(n)) {
        struct fy_node *item;
        while ((item = fy_node_sequence_iterate(n, &it)) != NULL) {
            vo_pmark m = vo_ppush_index(w->c, i++, item);
            VO_TRY(walk(w, item, depth + 1));
            vo_ppop(w->c, m);
        }
    } else if (fy_node_is_mapping(n)) {
        struct fy_node_pair *pr;
        while ((pr = fy_node_mapping_iterate(n, &it)) != NULL) {
            VO_TRY(walk(w, fy_node_pair_key(pr), depth + 1));
            vo_pmark m = push_key(w->c, fy_node_pair_key(pr));
            VO_TRY(walk(w, fy_node_pair_value(pr), depth + 1));
            vo_ppop(w->c, m);
        }
    }
    return VIBOPT_OK;
}

/* A tag (`!foo 250 kg`, `!!str`) would be dropped by the reader, which reads every value by
 * its key: refused rather than ignored. */
static vibopt_status check_tag(tree_walk *w, struct fy_node *n)
{
    size_t len = 0;
    const char *tag = fy_node_get_tag(n, &len);
    if (!tag || len == 0)
        return VIBOPT_OK;
    return vo_perr(w->c, n, "YAML tag '%.*s': a problem file uses no tags (remove it)",
                   (int)(len > 48 ? 48 : len), tag);
}

static size_t memo_slot(const tree_walk *w, const struct fy_node *n)
{
    size_t h = (size_t)((uintptr_t)n >> 4) * (size_t)0x9E3779B97F4A7C15ull, i = h & (w->cap - 1);
    while (w->memo[i].target && w->memo[i].target != n)
        i = (i + 1) & (w->cap - 1);
    return i;
}

/* Remember target's expansion; 0 when out of memory (the walk then simply walks again). */
static int memo_put(tree_walk *w, struct fy_node *n, size_t count, int height)
{
    if (2 * (w->nmemo + 1) > w->cap) {
        size_t cap = w->cap ? 2 * w->cap : 64;
        alias_memo *old = w->memo, *m = calloc(cap, sizeof *m);
        if (!m)
            return 0;
        size_t ocap = w->cap;
        w->memo = m;
        w->cap = cap;
        for (size_t i = 0; i < ocap; i++)
            if (old[i].target)
                w->memo[memo_slot(w, old[i].target)] = old[i];
        free(old);
    }
    alias_memo *e = &w->memo[memo_slot(w, n)];
    w->nmemo += !e->target;
    *e = (alias_memo){n, count, height};
    return 1;
}

static vibopt_status too_many(tree_walk *w, struct fy_node *n)
{
    return vo_perr(w->c, w->alias ? w->alias : n,
                   "the document has more than %d values once its aliases are expanded "
                   "(an alias bomb?)",
                   VO_NODES_MAX);
}

static vibopt_status too_deep(tree_walk *w, struct fy_node *n)
{
    return vo_perr(w->c, n,
                   "values nested deeper than %d levels once aliases are followed (an alias "
                   "inside its own anchor?)",
                   VO_DEPTH_MAX);
}

/* An alias of target at depth: its expansion counted and checked, walked only the first
 * time (its values' own checks, tags and lengths, are then done). */
static vibopt_status walk_alias(tree_walk *w, struct fy_node *n, struct fy_node *target,
                                int depth)
{
    int outer = !w->alias;
    if (outer)
        w->alias = n;
    vibopt_status st = VIBOPT_OK;
    const alias_memo *e = w->cap ? &w->memo[memo_slot(w, target)] : NULL;
    if (e && e->target) {
        if (w->nodes + e->count > VO_NODES_MAX)
            return too_many(w, n);
        if (depth + 1 + e->height > VO_DEPTH_MAX)
            return too_deep(w, n);
        w->nodes += e->count;
        w->deepest = depth + 1 + e->height > w->deepest ? depth + 1 + e->height : w->deepest;
    } else {
        size_t before = w->nodes;
        int deepest = w->deepest;
        w->deepest = depth + 1;
        st = walk(w, target, depth + 1);
        if (st == VIBOPT_OK)
            (void)memo_put(w, target, w->nodes - before, w->deepest - (depth + 1));
        w->deepest = w->deepest > deepest ? w->deepest : deepest;
    }
    if (outer && st == VIBOPT_OK)
        w->alias = NULL;
    return st;
}

static vibopt_status walk(tree_walk *w, struct fy_node *n, int depth)
{
    if (!n)
        return VIBOPT_OK;
    if (depth > w->deepest)
        w->deepest = depth;
    if (++w->nodes > VO_NODES_MAX)
        return too_many(w, n);
    if (depth > VO_DEPTH_MAX)
        return too_deep(w, n);
    VO_TRY(check_tag(w, n));
    if (fy_node_is_alias(n)) {
        struct fy_node *target = fy_node_resolve_alias(n);
        /* an unknown anchor is reported where the reader meets it */
        if (!target || target == n)
            return VIBOPT_OK;
        return walk_alias(w, n, target, depth);
    }
    if (fy_node_is_scalar(n))
        return walk_scalar(w, n);
    return walk_children(w, n, depth);
}

vibopt_status vo_pcheck_tree(vo_pctx *c, struct fy_node *root)
{
    tree_walk w = {c, 0, NULL, 0, NULL, 0, 0};
    c->plen = 0;
    c->path[0] = '\0';
    vibopt_status st = walk(&w, root, 0);
    free(w.memo);
    c->plen = 0;
    c->path[0] = '\0';
    return st;
}
