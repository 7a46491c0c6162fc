/* test_input.c: the reader's edges from issue 21 (item 14): a file over the size limit named
 * with a line, a UTF-8 byte order mark skipped (and not counted as a column), YAML tags
 * refused (tests/bad/yaml-tag*.problem are checked by test_parse). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "vibopt.h"

static void expect_message(const char *text, size_t len, const char *want)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, len, "x.problem"), VIBOPT_EINPUT);
    if (strncmp(vibopt_errmsg(p), want, strlen(want)) != 0)
        fail_msg("message '%s' does not start with '%s'", vibopt_errmsg(p), want);
    vibopt_problem_free(p);
}

static void a_file_over_16_mib_should_be_named_at_line_1(void **state)
{
    (void)state;
    size_t len = (16u << 20) + 1;
    char *big = malloc(len);
    assert_non_null(big);
    memset(big, '\n', len);
    expect_message(big, len, "x.problem:1:1: file too large (16777217 bytes");
    free(big);
    char path[] = "/tmp/vibopt-input-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)len), 0);
    close(fd);
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, path), VIBOPT_EINPUT);
    char want[128];
    snprintf(want, sizeof want, "%s:1:1: file too large", path);
    if (strncmp(vibopt_errmsg(p), want, strlen(want)) != 0)
        fail_msg("message '%s' does not start with '%s'", vibopt_errmsg(p), want);
    vibopt_problem_free(p);
    remove(path);
}

/* The mark is no column of line 1: messages there point where an editor shows the text. */
static void a_byte_order_mark_should_be_skipped(void **state)
{
    (void)state;
    static const char version[] = "\xEF\xBB\xBFvibopt: 2\n";
    expect_message(version, sizeof version - 1, "x.problem:1:9: vibopt: unsupported");
    static const char control[] = "\xEF\xBB\xBFvibopt: 1\x01\n";
    expect_message(control, sizeof control - 1, "x.problem:1:10: control character 0x01");
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "problems/bom.problem"), VIBOPT_OK);
    assert_string_equal(vibopt_problem_name(p), "bom");
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_file_over_16_mib_should_be_named_at_line_1),
        cmocka_unit_test(a_byte_order_mark_should_be_skipped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
