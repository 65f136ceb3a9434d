/* What the libFuzzer targets share (fuzz_): an input as the NUL-ended
 * buffer the parsers expect, and a scene input that carries the files it
 * includes and its overrides. */
#ifndef SL_FUZZ_H
#define SL_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include "file.h"
#include "mesh_io.h"
#include "scene.h"

/* The entry point libFuzzer calls with each input. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A writable copy of the size bytes at data with a NUL after them, as
 * file_read makes (not mapped); data NULL when out of memory. Freed with
 * file_free. */
file_buf fuzz_buf(const uint8_t *data, size_t size);

/* Loads a scene input: the scene text, then sections that each start on
 * a line of their own,
 *     %%file NAME      the lines up to the next section are the file NAME
 *     %%set            each line up to the next section is PATH=VALUE
 * NAME is a plain file name ([A-Za-z0-9._-], at most 32 characters, not
 * starting with '.'); the files are written to a directory of this process
 * that also links parts/, textures/ and the files of tests/scenes/, so
 * that the test scenes find what they refer to. Returns what scn_load_text
 * returns, diag getting the messages; NULL with nothing in diag when an
 * input asks for primitives finer than the fuzzer takes (fuzz_files.c). */
scn_doc *fuzz_scene(const uint8_t *data, size_t size, sl_diag *diag);

/* Loads a scene input as fuzz_scene does and builds the first frame of
 * each of its first max_jobs jobs, handing each frame built to each (NULL:
 * none) before freeing it. */
void fuzz_frames(const uint8_t *data, size_t size, size_t max_jobs,
                 void (*each)(scn_frame *f));

/* Loads the input with load (mesh_io.h) as the file name, and gives what
 * it loads normals when it has none. */
void fuzz_mesh(const uint8_t *data, size_t size, const char *name,
               int (*load)(mesh *, const char *, const mesh_src *, sl_error *));

#endif
