/* core/status.c: status texts and the library version. */
#include "vibopt/status.h"

const char *vibopt_strerror(vibopt_status status)
{
    switch (status) {
#define VIBOPT_X_CASE(name, code, text) case name: return text;
        VIBOPT_STATUS_LIST(VIBOPT_X_CASE)
#undef VIBOPT_X_CASE
    }
    return "unknown status";
}

#define VO_STR2(x) #x
#define VO_STR(x) VO_STR2(x)

const char *vibopt_version(void)
{
    return VO_STR(VIBOPT_VERSION_MAJOR) "." VO_STR(VIBOPT_VERSION_MINOR) "." VO_STR(
        VIBOPT_VERSION_PATCH);
}

int vibopt_version_number(void) { return VIBOPT_VERSION_NUMBER; }
