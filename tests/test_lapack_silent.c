/* test_lapack_silent.c: the vibopt command's LAPACK error hooks (src/cli/xerbla.c) replace
 * OpenBLAS's and LAPACKE's printing ones: a deliberate argument error prints nothing and
 * still fails with info < 0. The command links the same way (static libvibopt, shared
 * OpenBLAS and LAPACKE, hooks in the executable). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include <lapacke.h>
#include "../src/cli/xerbla.c"

/* Runs the two argument errors with stdout and stderr sent to a file; returns its size. */
static long printed_by_errors(lapack_int *info_work, lapack_int *info_nan)
{
    FILE *cap = tmpfile();
    assert_non_null(cap);
    fflush(NULL);
    int out = dup(1), err = dup(2);
    dup2(fileno(cap), 1);
    dup2(fileno(cap), 2);
    double a[4] = {1, 0, 0, 1}, wr[2], wi[2], vr[4], work[64], dummy = 0;
    /* lda 0 < n: DGEEV's XERBLA (parameter 5) */
    *info_work = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', 2, a, 0, wr, wi, &dummy, 1, vr,
                                    2, work, 64);
    /* a NaN: LAPACKE's own check, LAPACKE_xerbla */
    a[0] = NAN;
    *info_nan = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', 2, a, 2, wr, wi, &dummy, 1, vr, 2);
    fflush(NULL);
    dup2(out, 1);
    dup2(err, 2);
    close(out);
    close(err);
    fseek(cap, 0, SEEK_END);
    long n = ftell(cap);
    fclose(cap);
    return n;
}

static void lapack_argument_errors_should_print_nothing(void **state)
{
    (void)state;
    lapack_int iw = 0, in = 0;
    assert_int_equal(printed_by_errors(&iw, &in), 0);
    assert_true(iw < 0);
    assert_true(in < 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lapack_argument_errors_should_print_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
