/* model/ypath.c: key paths into a YAML document: split, walk, set, delete (model/ypath.h). */
#include <string.h>
#include <stdlib.h>
#include "model/ypath.h"

/* Split "mounts[front-left].stiffness" into steps; 0 when malformed. */
size_t vo_split_path(const char *s, size_t len, vo_step *st, size_t max)
{
    size_t n = 0, i = 0;
    while (i < len && n < max) {
        if (s[i] == '[') {
            size_t j = i + 1;
            while (j < len && s[j] != ']')
                j++;
            if (j >= len || j == i + 1)
                return 0;
            st[n++] = (vo_step){s + i + 1, j - i - 1, 1};
            i = j + 1;
            if (i < len && s[i] == '.')
                i++;
            continue;
        }
        size_t j = i;
        while (j < len && s[j] != '.' && s[j] != '[')
            j++;
        if (j == i)
            return 0;
        st[n++] = (vo_step){s + i, j - i, 0};
        i = j < len && s[j] == '.' ? j + 1 : j;
    }
    return i >= len ? n : 0;
}

static int scalar_is(struct fy_node *n, const char *s, size_t len)
{
    size_t l;
    const char *t = n && fy_node_is_scalar(n) ? fy_node_get_scalar(n, &l) : NULL;
    return t && l == len && !memcmp(t, s, len);
}

/* The sequence item selected by a bracket step: the item whose name is s, else an index (a
 * name that is a number names its own item first, as the numeric keys take it:
 * model/problem_keys.c, find_item). */
static struct fy_node *seq_item(struct fy_node *seq, const vo_step *st)
{
    char *end;
    char buf[32];
    void *it = NULL;
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(seq, &it)) != NULL)
        if (fy_node_is_mapping(item) &&
            scalar_is(fy_node_mapping_lookup_by_string(item, "name", 4), st->s, st->len))
            return item;
    if (st->len < sizeof buf) {
        memcpy(buf, st->s, st->len);
        buf[st->len] = '\0';
        long i = strtol(buf, &end, 10);
        if (*end == '\0' && i >= 0 && i < fy_node_sequence_item_count(seq))
            return fy_node_sequence_get_by_index(seq, (int)i);
    }
    return NULL;
}

struct fy_node *vo_ychild(struct fy_node *n, const vo_step *st)
{
    if (!n)
        return NULL;
    if (st->bracket)
        return fy_node_is_sequence(n) ? seq_item(n, st) : NULL;
    return fy_node_is_mapping(n) ? fy_node_mapping_lookup_by_string(n, st->s, st->len) : NULL;
}

/* Remove key s from mapping map and free the pair (fy_node_mapping_remove only unlinks). */
int vo_yremove_key(struct fy_document *doc, struct fy_node *map, const char *s, size_t len)
{
    struct fy_node *k = fy_node_create_scalar_copy(doc, s, len);
    if (!k)
        return -1;
    struct fy_node *v = fy_node_mapping_remove_by_key(map, k);
    fy_node_free(v);
    return 0;
}

/* Put v (a node of doc, NULL: delete) at the last step under parent. 0 on success. */
int vo_yput(struct fy_document *doc, struct fy_node *parent, const vo_step *st,
               struct fy_node *v)
{
    if (st->bracket && st->len == 1 && st->s[0] == '+')
        return v && fy_node_is_sequence(parent) ? fy_node_sequence_append(parent, v) : -1;
    if (st->bracket) {
        struct fy_node *old = fy_node_is_sequence(parent) ? seq_item(parent, st) : NULL;
        if (!old || (v && fy_node_sequence_insert_before(parent, old, v) != 0))
            return -1;
        fy_node_sequence_remove(parent, old);
        fy_node_free(old);
        return 0;
    }
    if (!fy_node_is_mapping(parent))
        return -1;
    struct fy_node_pair *pr = fy_node_mapping_lookup_pair_by_string(parent, st->s, st->len);
    if (pr && !v)
        return vo_yremove_key(doc, parent, st->s, st->len);
    if (pr)
        return fy_node_pair_set_value(pr, v);
    if (!v)
        return -1;
    struct fy_node *k = fy_node_create_scalar_copy(doc, st->s, st->len);
    return k ? fy_node_mapping_append(parent, k, v) : -1;
}

/* A YAML null (core schema): absent, ~, null, Null, NULL or empty, when not quoted. */
int vo_yis_null(struct fy_node *n)
{
    static const char *const nulls[] = {"~", "null", "Null", "NULL", ""};
    size_t len;
    if (!n)
        return 1;
    if (!fy_node_is_scalar(n) || fy_node_get_style(n) != FYNS_PLAIN)
        return 0;
    const char *s = fy_node_get_scalar(n, &len);
    for (size_t i = 0; s && i < sizeof nulls / sizeof nulls[0]; i++)
        if (strlen(nulls[i]) == len && !memcmp(nulls[i], s, len))
            return 1;
    return 0;
}

