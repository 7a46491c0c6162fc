/* core/error.h: the one way a handle's message is set (internal). */
#ifndef VO_ERROR_H
#define VO_ERROR_H

#include "vibopt/status.h"

#define VO_PI 3.14159265358979323846
#define VO_ERRMSG_MAX 1024   /* size of every handle's message buffer */

/* Format a message into a handle's buffer and return status (printf-style). */
vibopt_status vo_set_error(char *buf, vibopt_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
#define VO_ERR(handle, status, ...) vo_set_error((handle)->errmsg, (status), __VA_ARGS__)

#endif
