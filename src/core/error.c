/* core/error.c: formatting a message into a handle's buffer (see core/error.h). */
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
