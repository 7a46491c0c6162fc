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

const char *vibopt_version(void) { return VIBOPT_VERSION_STRING; }
