/* fuzz_table.c: libFuzzer target for measured shock tables: the bytes become the CSV file a
 * fixed problem's `pulse: table` reads, then the problem is analysed (shock included). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>
#include "fuzz_path.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char problem[] =
    "vibopt: 1\n"
    "bodies: [{name: b, mass: 100, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]\n"
    "mounts:\n"
    "  - {name: m1, body: b, position: [0.3, 0.2, 0], stiffness: [1e5, 1e5, 2e5], damping: [50, 50, 90]}\n"
    "  - {name: m2, body: b, position: [0.3, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m3, body: b, position: [-0.3, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m4, body: b, position: [-0.3, -0.2, 0], stiffness: [1e5, 1e5, 2e5], travel: [9, 9, 6]}\n"
    "shocks: [{name: rec, pulse: table, file: t.csv, direction: z, t_end: 0.5 s}]\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* one directory per fuzzing process, so parallel jobs do not share the table */
    static char dir[64], csv[96], name[96];
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/vibopt-fuzz-table-%ld", (long)getpid());
        snprintf(csv, sizeof csv, "%s/t.csv", dir);
        snprintf(name, sizeof name, "%s/fuzz.problem", dir);
        mkdir(dir, 0700);
    }
    FILE *f = fopen(csv, "wb");
    if (!f)
        return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    vibopt_problem *p = vibopt_problem_create();
    if (p && vibopt_problem_load_string(p, problem, sizeof problem - 1, name) == VIBOPT_OK &&
        !vo_fuzz_too_slow(p)) {
        vibopt_analysis *a = vibopt_analysis_create(p);
        if (a)
            (void)vibopt_analysis_run(a, p);
        vibopt_analysis_free(a);
    }
    vibopt_problem_free(p);
    return 0;
}
