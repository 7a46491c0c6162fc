/* core/error.h: the one way a handle's message is set (internal). */
#ifndef VO_ERROR_H
#define VO_ERROR_H

#include <stddef.h>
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

/* Argument checks of a public function, one line each at its top (include/vibopt.h,
 * "Arguments"): return ret when ok is false, with VO_ARG_MSG also a message on the handle h
 * (non-NULL) naming the function. VO_NO_HANDLE is what an errmsg getter gives for NULL. */
#define VO_ARG(ok, ret) do { if (!(ok)) return (ret); } while (0)
#define VO_ARG_VOID(ok) do { if (!(ok)) return; } while (0)
#define VO_ARG_MSG(h, ok, ...) \
    do { if (!(ok)) return VO_ERR(h, VIBOPT_EARG, __VA_ARGS__); } while (0)
#define VO_NO_HANDLE "invalid argument: NULL handle"

/* 1 when x[0..n) are all finite (x may be NULL when n is 0). */
int vo_all_finite(const double *x, size_t n);

#endif
