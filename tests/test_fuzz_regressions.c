/* test_fuzz_regressions.c: every input the fuzzer once broke on (tests/fuzz/regressions/)
 * replayed through the fuzzed path: it must return, without crash, hang or leak. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "fuzz/fuzz_path.h"

#define REGRESSIONS "fuzz/regressions"
/* A watchdog against hangs, not a speed test (speed is make bench's): an input that has
 * not returned after this long kills the test with SIGALRM. */
#define WATCHDOG_SECONDS 120

/* Read path whole into a malloc'd buffer (NULL when unreadable). */
static unsigned char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0, got;
    *len = 0;
    unsigned char *b = malloc(cap);
    while (b && (got = fread(b + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            unsigned char *nb = realloc(b, 2 * cap);
            if (!nb)
                free(b);
            b = nb;
            cap *= 2;
        }
    }
    fclose(f);
    *len = n;
    return b;
}

static void fuzz_regressions_should_all_return(void **state)
{
    (void)state;
    DIR *dir = opendir(REGRESSIONS);
    struct dirent *de;
    size_t count = 0;
    assert_non_null(dir);
    while ((de = readdir(dir)) != NULL) {
        if (de->d_name[0] == '.')
            continue;
        char path[512];
        size_t len = 0;
        snprintf(path, sizeof path, "%s/%s", REGRESSIONS, de->d_name);
        unsigned char *data = slurp(path, &len);
        assert_non_null(data);
        alarm(WATCHDOG_SECONDS);
        (void)vo_fuzz_run(data, len);
        alarm(0);
        free(data);
        count++;
    }
    closedir(dir);
    assert_true(count > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fuzz_regressions_should_all_return),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
