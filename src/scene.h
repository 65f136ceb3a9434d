/* Loading a scene (scn_): the scene file, its includes or a job list,
 * the overrides, validation with every error reported, and compilation
 * into the scene model (model.h), which is all that outlives loading. */
#ifndef SL_SCENE_H
#define SL_SCENE_H

#include "model.h"
#include "scanlit.h"

/* Loads the scene file at path: JSON with comments, overrides from opt,
 * validation against the scene format, compilation into a model whose
 * every asset is loaded once. Returns NULL when anything is wrong, with
 * every error found added to diag, except that a mesh file that cannot be
 * loaded fails only the jobs that use it: its error is in diag once, the
 * model is returned, and scn_frame_build fails for those jobs with that
 * error. */
scn_doc *scn_load(const char *path, const sl_load_options *opt, sl_diag *diag);

/* The same for len bytes of text that no file holds: name stands for the
 * file in messages and in the default output name, and relative paths
 * resolve against dir (NULL or "": the current directory). The text is
 * not one of the model's files (scn_dep). */
scn_doc *scn_load_text(const char *name, const char *text, size_t len,
                       const char *dir, const sl_load_options *opt,
                       sl_diag *diag);

#endif
