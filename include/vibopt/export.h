/* vibopt/export.h: the finite-element decks of a run (contract 12.4): model.bdf (Nastran)
 * and model.inp (CalculiX/Abaqus), at the operating point's tangent rates. */
#ifndef VIBOPT_EXPORT_H
#define VIBOPT_EXPORT_H

#include <stddef.h>
#include "vibopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* vibopt_export_format: the bit of the export format NAME (the first len bytes of name:
 * "nastran", "calculix"), 0 when no format has that name. */
VIBOPT_API unsigned vibopt_export_format(const char *name, size_t len);

/* vibopt_export_known: the known format names, "nastran, calculix" (static text). */
VIBOPT_API const char *vibopt_export_known(void);

/* vibopt_export_parse_list: a comma-separated LIST ("nastran,calculix") into *mask (the
 * OR of the formats' bits). VIBOPT_EARG with "unknown export format 'X' (known: ...)" or
 * "empty export format" in msg (len bytes); *mask is then 0. */
VIBOPT_API vibopt_status vibopt_export_parse_list(const char *list, unsigned *mask, char *msg,
                                                  size_t len);

#ifdef __cplusplus
}
#endif

#endif
