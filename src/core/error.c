/* core/error.c: formatting a message into a handle's buffer (see core/error.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include "core/error.h"

vibopt_status vo_set_error(char *buf, vibopt_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, VO_ERRMSG_MAX, fmt, ap);
    va_end(ap);
    return status;
}

int vo_all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}
