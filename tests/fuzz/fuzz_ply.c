/* libFuzzer target: the PLY importer, and normals for what it loads. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_mesh(data, size, "fuzz.ply", mesh_load_ply);
    return 0;
}
