/* libFuzzer target: the OBJ importer, and normals for what it loads. */
#include "fuzz.h"

/* On two threads, as the command line reads a file big enough for them. */
static int load_obj(mesh *m, const char *path, const mesh_src *src, sl_error *err)
{
    return mesh_load_obj(m, path, src, 2, err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_mesh(data, size, "fuzz.obj", load_obj);
    return 0;
}
