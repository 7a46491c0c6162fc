/* fuzz_problem.c: libFuzzer target from file bytes to a validated model and one full
 * analysis (static, modal, shock peaks and harmonic sweeps; see fuzz_path.h). */
#include <stddef.h>
#include <stdint.h>
#include "fuzz_path.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    (void)vo_fuzz_run(data, size);
    return 0;
}
