/* core/json.c: streaming JSON writer (a library would be overkill for this one output). */
#include <math.h>
#include "core/json.h"

void vo_json_init(vo_json *j, FILE *f, int pretty)
{
    j->f = f;
    j->depth = 0;
    j->count[0] = 0;
    j->pretty = pretty;
}

static void put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c == '\n')
            fputs("\\n", f);
        else if (*c == '\t')
            fputs("\\t", f);
        else if (*c < 0x20)
            fprintf(f, "\\u%04x", *c);
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

/* Separator, indentation and key before a value. */
static void prefix(vo_json *j, const char *key)
{
    if (j->count[j->depth]++ > 0)
        fputc(',', j->f);
    if (j->pretty && j->depth > 0) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    if (key) {
        put_string(j->f, key);
        fputs(j->pretty ? ": " : ":", j->f);
    }
}

static void open_level(vo_json *j, const char *key, char c)
{
    prefix(j, key);
    fputc(c, j->f);
    if (j->depth + 1 < VO_JSON_MAXDEPTH)
        j->depth++;
    j->count[j->depth] = 0;
}

static void close_level(vo_json *j, char c)
{
    int had = j->count[j->depth] > 0;
    if (j->depth > 0)
        j->depth--;
    if (j->pretty && had) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    fputc(c, j->f);
    if (j->depth == 0 && j->pretty)
        fputc('\n', j->f);
}

void vo_json_object_begin(vo_json *j, const char *key) { open_level(j, key, '{'); }
void vo_json_object_end(vo_json *j) { close_level(j, '}'); }
void vo_json_array_begin(vo_json *j, const char *key) { open_level(j, key, '['); }
void vo_json_array_end(vo_json *j) { close_level(j, ']'); }

static void put_number(FILE *f, double v)
{
    if (!isfinite(v))
        fputs("null", f);
    else if (v == 0)
        fputs("0", f);
    else
        fprintf(f, "%.10g", v);
}

void vo_json_number(vo_json *j, const char *key, double v)
{
    prefix(j, key);
    put_number(j->f, v);
}

void vo_json_int(vo_json *j, const char *key, long long v)
{
    prefix(j, key);
    fprintf(j->f, "%lld", v);
}

void vo_json_string(vo_json *j, const char *key, const char *s)
{
    prefix(j, key);
    if (s)
        put_string(j->f, s);
    else
        fputs("null", j->f);
}

void vo_json_bool(vo_json *j, const char *key, int v)
{
    prefix(j, key);
    fputs(v ? "true" : "false", j->f);
}

void vo_json_null(vo_json *j, const char *key)
{
    prefix(j, key);
    fputs("null", j->f);
}

/* Short numeric vectors stay on one line to keep results.json readable. */
void vo_json_vec(vo_json *j, const char *key, const double *v, size_t n)
{
    prefix(j, key);
    fputc('[', j->f);
    for (size_t i = 0; i < n; i++) {
        if (i)
            fputs(", ", j->f);
        put_number(j->f, v[i]);
    }
    fputc(']', j->f);
}
