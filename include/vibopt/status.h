/* vibopt/status.h: the one status enum of libvibopt and its texts. */
#ifndef VIBOPT_STATUS_H
#define VIBOPT_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

#if defined(VIBOPT_BUILD) && defined(__GNUC__)
#define VIBOPT_API __attribute__((visibility("default")))
#else
#define VIBOPT_API
#endif

/* Codes and texts are defined together so they cannot drift apart. */
#define VIBOPT_STATUS_LIST(X)                                         \
    X(VIBOPT_OK, 0, "success")                                        \
    X(VIBOPT_EINPUT, -1, "bad input")                                 \
    X(VIBOPT_ENOMEM, -2, "out of memory")                             \
    X(VIBOPT_EIO, -3, "input/output error")                           \
    X(VIBOPT_ESINGULAR, -4, "singular stiffness (unrestrained DOFs)") \
    X(VIBOPT_ENUMERIC, -5, "numerical failure")                       \
    X(VIBOPT_EINFEASIBLE, -6, "optimisation ended infeasible")        \
    X(VIBOPT_EINTERRUPTED, -7, "interrupted")                         \
    X(VIBOPT_EARG, -8, "invalid argument")

typedef enum vibopt_status {
#define VIBOPT_X_ENUM(name, code, text) name = code,
    VIBOPT_STATUS_LIST(VIBOPT_X_ENUM)
#undef VIBOPT_X_ENUM
} vibopt_status;

/* vibopt_strerror: static text for a status; never NULL. */
VIBOPT_API const char *vibopt_strerror(vibopt_status status);

/* The library's version: the one place it is written (the Makefile reads it from here for
 * the shared libraries' names and the .pc files). A program compiled against this header
 * may compare the macros with what vibopt_version_number() says of the library it runs
 * with. */
#define VIBOPT_VERSION_MAJOR 0
#define VIBOPT_VERSION_MINOR 1
#define VIBOPT_VERSION_PATCH 0

/* MAJOR * 10000 + MINOR * 100 + PATCH of the headers (VIBOPT_VERSION_NUMBER) and of the
 * library (vibopt_version_number). */
#define VIBOPT_VERSION_NUMBER \
    (VIBOPT_VERSION_MAJOR * 10000 + VIBOPT_VERSION_MINOR * 100 + VIBOPT_VERSION_PATCH)

/* Library version string "MAJOR.MINOR.PATCH", e.g. "0.1.0"; static. */
VIBOPT_API const char *vibopt_version(void);

/* The library's version as MAJOR * 10000 + MINOR * 100 + PATCH, e.g. 100 for 0.1.0. */
VIBOPT_API int vibopt_version_number(void);

#ifdef __cplusplus
}
#endif

#endif
