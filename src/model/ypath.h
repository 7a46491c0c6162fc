/* model/ypath.h: key paths into a YAML document ("mounts[front-left].stiffness"): split,
 * walk, set and delete; shared by the study's variants (model/parse_study.c) and the
 * problem's text edits (model/problem_text.c). Internal. */
#ifndef VO_YPATH_H
#define VO_YPATH_H

#include <stddef.h>
#include <libfyaml.h>

/* One step of a path: a key, [index], [name] or [+] (append). */
typedef struct vo_step {
    const char *s;
    size_t len;
    int bracket;
} vo_step;

#define VO_STEPS_MAX 32   /* longest path, steps */

/* vo_split_path: "mounts[front-left].stiffness" into at most max steps; 0 when malformed. */
size_t vo_split_path(const char *s, size_t len, vo_step *st, size_t max);

/* vo_ychild: the value of step st under n (a mapping's key, a list's item whose name: is
 * [name], else its [index]: a name that is a number first); NULL when absent. */
struct fy_node *vo_ychild(struct fy_node *n, const vo_step *st);

/* vo_yremove_key: remove key s from mapping map and free the pair. 0 on success. */
int vo_yremove_key(struct fy_document *doc, struct fy_node *map, const char *s, size_t len);

/* vo_yput: put v (a node of doc; NULL: delete) at the last step st under parent. A key
 * that is absent is appended; [+] appends to a list. 0 on success. */
int vo_yput(struct fy_document *doc, struct fy_node *parent, const vo_step *st,
            struct fy_node *v);

/* vo_yis_null: a YAML null (core schema): absent, ~, null, Null, NULL or empty, unquoted. */
int vo_yis_null(struct fy_node *n);

#endif
