/* test_limits.c: the reader's bounds on size, counts, nesting, aliases, strings and tables,
 * with the big inputs generated in memory. */
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "vibopt.h"

/* A growing text buffer. */
typedef struct sbuf {
    char *s;
    size_t len, cap;
} sbuf;

static void sb_add(sbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sb_add(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    assert_true(w >= 0);
    if (b->len + (size_t)w + 1 > b->cap) {
        b->cap = 2 * (b->len + (size_t)w + 1);
        b->s = realloc(b->s, b->cap);
        assert_non_null(b->s);
    }
    va_start(ap, fmt);
    vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
    va_end(ap);
    b->len += (size_t)w;
}

/* Load text and expect status st with msg in the message (msg NULL: any). */
static void expect_load(const char *text, size_t len, vibopt_status st, const char *msg)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    vibopt_status got = vibopt_problem_load_string(p, text, len, "limits.problem");
    if (got != st || (msg && !strstr(vibopt_errmsg(p), msg)))
        fail_msg("status %d (want %d), message: %s (want '%s')", (int)got, (int)st,
                 vibopt_errmsg(p), msg ? msg : "");
    if (st != VIBOPT_OK && strncmp(vibopt_errmsg(p), "limits.problem:", 15) != 0)
        fail_msg("message without FILE: %s", vibopt_errmsg(p));
    vibopt_problem_free(p);
}

/* A chain of nb bodies, mounts_per_body mounts each (body i on body i-1, body 0 on ground). */
static void chain(sbuf *b, size_t nb, size_t mounts_per_body)
{
    sb_add(b, "vibopt: 1\nname: chain\nbodies:\n");
    for (size_t i = 0; i < nb; i++)
        sb_add(b, "  - {name: b%zu, mass: 12.5, cog: [0, 0, %zu], inertia: {Ixx: 1.2, Iyy: 1.5, "
                  "Izz: 1.9}}\n",
               i, i);
    sb_add(b, "mounts:\n");
    for (size_t i = 0; i < nb; i++)
        for (size_t k = 0; k < mounts_per_body; k++) {
            sb_add(b, "  - {name: m%zu-%zu, body: b%zu, ", i, k, i);
            if (i)
                sb_add(b, "to: b%zu, ", i - 1);
            sb_add(b, "position: [%d.25, %d.5, %zu], stiffness: [2e5, 2e5, 4e5]}\n",
                   k & 1 ? 1 : -1, k & 2 ? 1 : -1, i);
        }
}

static void limits_should_refuse_a_file_over_16_mib(void **state)
{
    (void)state;
    size_t len = (16u << 20) + 1;
    char *big = malloc(len);
    assert_non_null(big);
    memset(big, ' ', len);
    expect_load(big, len, VIBOPT_EINPUT, "file too large");
    free(big);
    /* on disk, a sparse file: refused from its size, before reading it */
    char path[] = "/tmp/vibopt-limits-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)len), 0);
    close(fd);
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, path), VIBOPT_EINPUT);
    assert_non_null(strstr(vibopt_errmsg(p), "the limit is 16 MiB"));
    vibopt_problem_free(p);
    unlink(path);
}

static void limits_should_accept_1000_bodies_and_refuse_1001(void **state)
{
    (void)state;
    sbuf b = {0};
    chain(&b, 1000, 1);
    expect_load(b.s, b.len, VIBOPT_OK, NULL);
    b.len = 0;
    chain(&b, 1001, 1);
    expect_load(b.s, b.len, VIBOPT_EINPUT, "bodies: too many entries: 1001 (at most 1000");
    free(b.s);
}

static void limits_should_refuse_more_than_10000_mounts(void **state)
{
    (void)state;
    sbuf b = {0};
    chain(&b, 2, 5001);
    expect_load(b.s, b.len, VIBOPT_EINPUT, "mounts: too many entries: 10002 (at most 10000");
    free(b.s);
}

static void limits_should_refuse_nesting_deeper_than_64(void **state)
{
    (void)state;
    sbuf b = {0};
    sb_add(&b, "vibopt: 1\nstudy: ");
    for (int i = 0; i < 100000; i++)
        sb_add(&b, "[");
    for (int i = 0; i < 100000; i++)
        sb_add(&b, "]");
    expect_load(b.s, b.len, VIBOPT_EINPUT, "limits.problem:2:");
    expect_load(b.s, b.len, VIBOPT_EINPUT, "nested deeper than 64 levels");
    free(b.s);
}

static void limits_should_refuse_an_alias_bomb_without_expanding_it(void **state)
{
    (void)state;
    sbuf b = {0};
    /* ten levels of ten aliases each: 10^10 values once expanded, 100 as written */
    sb_add(&b, "vibopt: 1\nstudy:\n  l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n");
    for (int i = 1; i <= 10; i++) {
        sb_add(&b, "  l%d: &l%d [", i, i);
        for (int k = 0; k < 10; k++)
            sb_add(&b, "%s*l%d", k ? ", " : "", i - 1);
        sb_add(&b, "]\n");
    }
    expect_load(b.s, b.len, VIBOPT_EINPUT, "more than 1000000 values once its aliases");
    b.len = 0;
    sb_add(&b, "vibopt: 1\nstudy: &self [a, *self]\n");
    expect_load(b.s, b.len, VIBOPT_EINPUT, "limits.problem:2:");
    expect_load(b.s, b.len, VIBOPT_EINPUT, "an alias inside its own anchor");
    free(b.s);
}

static void limits_should_refuse_strings_longer_than_4096_bytes(void **state)
{
    (void)state;
    sbuf b = {0};
    sb_add(&b, "vibopt: 1\nname: \"");
    for (int i = 0; i < 5000; i++)
        sb_add(&b, "a");
    sb_add(&b, "\"\n");
    expect_load(b.s, b.len, VIBOPT_EINPUT, "limits.problem:2:8: name: a text of 5000 bytes");
    free(b.s);
}

/* Write a CSV table of rows rows to path, then load a one-body problem shocked by it. */
static void table_problem(const char *csv, size_t rows, vibopt_status st, const char *msg)
{
    FILE *f = fopen(csv, "w");
    assert_non_null(f);
    fprintf(f, "t [ms], a [g]\n");
    for (size_t i = 0; i < rows; i++)
        fprintf(f, "%zu,%d\n", i, (int)(i % 3));
    fclose(f);
    sbuf b = {0};
    chain(&b, 1, 4);
    sb_add(&b, "shocks:\n  - {name: s, pulse: table, file: %s, direction: z}\n", csv);
    expect_load(b.s, b.len, st, msg);
    free(b.s);
}

static void limits_should_refuse_tables_over_a_million_rows(void **state)
{
    (void)state;
    char path[] = "/tmp/vibopt-table-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    table_problem(path, 1000001, VIBOPT_EINPUT, "more than 1000000 rows");
    unlink(path);
}

/* A one-body problem whose mount m0-0 has a w table of npoints points through [0, 0] with
 * the axis' rate (4e5 N/m). */
static void curve_problem(sbuf *b, size_t npoints)
{
    sb_add(b, "vibopt: 1\nname: curve\nbodies:\n  - {name: b, mass: 12.5, cog: [0, 0, 0], "
              "inertia: {Ixx: 1.2, Iyy: 1.5, Izz: 1.9}}\nmounts:\n");
    for (int k = 0; k < 4; k++)
        sb_add(b, "  - name: m%d\n    body: b\n    position: [%d.25, %d.5, 0]\n"
                  "    stiffness: [2e5, 2e5, 4e5]\n", k, k & 1 ? 1 : -1, k & 2 ? 1 : -1);
    sb_add(b, "    curves:\n      w: [");
    for (size_t i = 0; i < npoints; i++) {
        long k = (long)i - (long)(npoints / 2);
        sb_add(b, "%s[%ld.0e-6, %ld.0e-1]", i ? ", " : "", k, 4 * k);
    }
    sb_add(b, "]\n");
}

static void limits_should_accept_10000_curve_points_and_refuse_10001(void **state)
{
    (void)state;
    sbuf b = {0};
    curve_problem(&b, 10000);
    expect_load(b.s, b.len, VIBOPT_OK, NULL);
    b.len = 0;
    curve_problem(&b, 10001);
    expect_load(b.s, b.len, VIBOPT_EINPUT, "mounts[3].curves.w: too many points: 10001 (at most 10000)");
    free(b.s);
}

/* A small problem with a study of n variants (and the baseline). */
static void study_problem(sbuf *b, size_t n)
{
    chain(b, 1, 4);
    sb_add(b, "study:\n  variants:\n");
    for (size_t i = 0; i < n; i++)
        sb_add(b, "    - {name: v%zu, set: {\"mounts[m0-1].stiffness\": [%zu, 2e5, 4e5]}}\n", i,
               100000 + i);
}

static void limits_should_accept_10000_study_variants_and_refuse_10001(void **state)
{
    (void)state;
    sbuf b = {0};
    study_problem(&b, 10000);
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, b.s, b.len, "limits.problem"), VIBOPT_OK);
    assert_true(vibopt_problem_has_study(p));
    vibopt_problem_free(p);
    b.len = 0;
    study_problem(&b, 10001);
    expect_load(b.s, b.len, VIBOPT_EINPUT,
                "limits.problem:12:8: study.variants: too many entries: 10001 (at most 10000");
    free(b.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(limits_should_refuse_a_file_over_16_mib),
        cmocka_unit_test(limits_should_accept_1000_bodies_and_refuse_1001),
        cmocka_unit_test(limits_should_refuse_more_than_10000_mounts),
        cmocka_unit_test(limits_should_refuse_nesting_deeper_than_64),
        cmocka_unit_test(limits_should_refuse_an_alias_bomb_without_expanding_it),
        cmocka_unit_test(limits_should_refuse_strings_longer_than_4096_bytes),
        cmocka_unit_test(limits_should_refuse_tables_over_a_million_rows),
        cmocka_unit_test(limits_should_accept_10000_curve_points_and_refuse_10001),
        cmocka_unit_test(limits_should_accept_10000_study_variants_and_refuse_10001),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
