/* output/csv_time.c: the header of a time-history CSV (shock-NAME.csv, event-NAME.csv),
 * written once for both writers (below them, so neither calls into the other). */
#include <stdio.h>
#include "output/csv.h"
#include "solve/assemble_impl.h"

void vo_csv_time_header(FILE *f, const vibopt_problem *p)
{
    fputs("t", f);
    for (size_t k = 0; k < 6 * p->nbodies; k++) {
        char lab[160];
        vo_dof_label(p, k, lab, sizeof lab);
        fprintf(f, ",%s", lab);
    }
    for (size_t m = 0; m < p->nmounts; m++)
        fprintf(f, ",%s.u,%s.v,%s.w", p->mounts[m].name, p->mounts[m].name, p->mounts[m].name);
    for (size_t m = 0; m < p->nmounts; m++) {
        const char *nm = p->mounts[m].name;
        fprintf(f, ",%s.force_u,%s.force_v,%s.force_w", nm, nm, nm);
    }
    fputc('\n', f);
}
