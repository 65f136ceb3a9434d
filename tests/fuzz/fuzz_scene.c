/* libFuzzer target: the scene loader on a scene, the files it includes
 * or refers to, and its overrides (fuzz.h), every job's frames built. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sl_diag diag;
    scn_doc *doc;
    sl_diag_init(&diag);
    doc = fuzz_scene(data, size, &diag);
    if (doc) {
        size_t j, n = scn_job_count(doc);
        for (j = 0; j < n; j++) {
            sl_job_info info;
            scn_frame f;
            sl_error err;
            if (scn_job(doc, j, &info) == 0 &&
                scn_frame_build(doc, j, info.first, &f, &err) == 0)
                scn_frame_free(&f);
        }
    }
    scn_free(doc);
    sl_diag_free(&diag);
    return 0;
}
