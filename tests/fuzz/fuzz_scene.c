/* libFuzzer target: the scene loader on a scene, the files it includes
 * or refers to, and its overrides (fuzz.h), every job's first frame built. */
#include <stdint.h>
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_frames(data, size, SIZE_MAX, NULL);
    return 0;
}
