/* model/export_names.c: the names of the export formats (contract 12.4), the bit of each
 * for --export and export:, and the list parser; the writers are output/export.c's table. */
#include <stdio.h>
#include <string.h>
#include "vibopt/export.h"
#include "core/error.h"

static const char *const names[] = {"nastran", "calculix"};
#define NNAMES (sizeof names / sizeof names[0])

unsigned vibopt_export_format(const char *name, size_t len)
{
    if (!name)
        return 0;
    for (size_t i = 0; i < NNAMES; i++)
        if (strlen(names[i]) == len && strncmp(names[i], name, len) == 0)
            return 1u << i;
    return 0;
}

const char *vibopt_export_known(void) { return "nastran, calculix"; }

vibopt_status vibopt_export_parse_list(const char *list, unsigned *mask, char *msg, size_t len)
{
    VO_ARG(list && mask, VIBOPT_EARG);
    *mask = 0;
    unsigned m = 0;
    const char *s = list;
    for (;;) {
        size_t n = strcspn(s, ",");
        unsigned bit = vibopt_export_format(s, n);
        if (!bit) {
            if (msg && len)
                snprintf(msg, len, n ? "unknown export format '%.*s' (known: %s)"
                                     : "empty export format%.*s (known: %s)",
                         (int)(n > 64 ? 64 : n), s, vibopt_export_known());
            return VIBOPT_EARG;
        }
        m |= bit;
        if (s[n] == '\0')
            break;
        s += n + 1;
    }
    *mask = m;
    return VIBOPT_OK;
}

