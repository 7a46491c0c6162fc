/* core/json.h: a minimal streaming JSON writer for results.json (internal). */
#ifndef VO_JSON_IMPL_H
#define VO_JSON_IMPL_H

#include <stddef.h>
#include <stdio.h>

#define VO_JSON_MAXDEPTH 32

/* Non-finite numbers are written as null: NaN or infinity never reach results.json. */
typedef struct vo_json {
    FILE *f;
    int depth;
    int count[VO_JSON_MAXDEPTH]; /* items written at each level */
    int pretty;
} vo_json;

void vo_json_init(vo_json *j, FILE *f, int pretty);
/* key is NULL for array elements and the top level. */
void vo_json_object_begin(vo_json *j, const char *key);
void vo_json_object_end(vo_json *j);
void vo_json_array_begin(vo_json *j, const char *key);
void vo_json_array_end(vo_json *j);
void vo_json_number(vo_json *j, const char *key, double v);
void vo_json_int(vo_json *j, const char *key, long long v);
void vo_json_string(vo_json *j, const char *key, const char *s);
void vo_json_bool(vo_json *j, const char *key, int v);
void vo_json_null(vo_json *j, const char *key);
void vo_json_vec(vo_json *j, const char *key, const double *v, size_t n);

#endif
