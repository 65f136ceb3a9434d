/* libFuzzer target: the OBJ importer, and normals for what it loads. */
#include "fuzz.h"
#include "mesh_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    file_buf b = fuzz_buf(data, size);
    sl_error err;
    mesh m;
    if (!b.data) return 0;
    if (mesh_load_obj(&m, "fuzz.obj", &b, &err) == 0) {
        if (!m.nrm) mesh_compute_normals(&m, 30.0f);
        mesh_free(&m);
    }
    file_free(&b);
    return 0;
}
