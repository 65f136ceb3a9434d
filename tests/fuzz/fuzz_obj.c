/* libFuzzer target: the OBJ importer, and normals for what it loads. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_mesh(data, size, "fuzz.obj", mesh_load_obj);
    return 0;
}
