/* Bash completion (completion/scanlit) as bash runs it: the script
 * sourced, COMP_WORDS and COMP_CWORD set as bash sets them for a line
 * being completed, COMPREPLY read back. Its words come from
 * $BUILD/scanlit --values, the program's own lists. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testpng.h"
#include "testsuite.h"

static char out[8192], err[8192];

/* The completions of word cword of words (a bash array's elements, such
 * as "--shading g"; COMP_WORDS[0] is $BUILD/scanlit), one a line, sorted,
 * into out. */
static void complete(int cword, const char *words)
{
    char cmd[4096], dir[512];
    ts_dir("tmp/completion", dir, sizeof dir);
    snprintf(cmd, sizeof cmd,
             "bash -c '. completion/scanlit; COMP_WORDS=(%s/scanlit %s); COMP_CWORD=%d;"
             " _scanlit; printf \"%%s\\n\" \"${COMPREPLY[@]}\"' | sort > %s/out.txt",
             ts_build(), words, cword, dir);
    ck_assert_int_eq(tp_run(cmd, err, sizeof err), 0);
    snprintf(cmd, sizeof cmd, "%s/out.txt", dir);
    tp_slurp(cmd, out, sizeof out);
}

START_TEST(options_complete_from_the_program_s_list)
{
    complete(1, "--sha");
    ck_assert_str_eq(out, "--shading\n--shard\n");
    complete(1, "-");
    ck_assert_ptr_nonnull(strstr(out, "\n-D\n"));
    ck_assert_ptr_nonnull(strstr(out, "\n--resume\n"));
}
END_TEST

START_TEST(shading_and_view_complete_their_names)
{
    complete(2, "--shading g");
    ck_assert_str_eq(out, "gouraud\n");
    complete(2, "--view \"\"");
    ck_assert_str_eq(out, "depth\nedges\nlit\nlod\nnormal\noverdraw\nuv\n");
}
END_TEST

/* Bash splits --format=e at the "=", or the line holds it whole. */
START_TEST(a_value_after_an_equals_sign_completes_too)
{
    complete(3, "--format = e");
    ck_assert_str_eq(out, "exr\n");
    complete(1, "--shading=p");
    ck_assert_str_eq(out, "phong\n");
}
END_TEST

/* The paths of the scene file named elsewhere on the line, each with its
 * "=" to go on with the value. */
START_TEST(set_paths_come_from_the_scene_given)
{
    complete(2, "-D camera.f examples/turntable/tetra.json");
    ck_assert_str_eq(out, "camera.fit=\n");
    complete(3, "examples/embed.json --set materials.red.s");
    ck_assert_str_eq(out, "materials.red.specular=\n");
    complete(2, "-D camera.");
    ck_assert_str_eq(out, "\n"); /* no scene yet: nothing */
}
END_TEST

/* Scene, job list and mesh files (any case), and directories; -o takes
 * images. */
START_TEST(file_arguments_complete_scene_and_mesh_files)
{
    char dir[512], words[2600];
    ts_dir("tmp/completion/files/sub", dir, sizeof dir);
    ts_dir("tmp/completion/files", dir, sizeof dir);
    snprintf(words, sizeof words, "cd %s && touch a.json b.OBJ c.ply d.txt e.png f.EXR", dir);
    ck_assert_int_eq(tp_run(words, err, sizeof err), 0);
    snprintf(words, sizeof words, "%s/", dir);
    complete(1, words);
    snprintf(words, sizeof words, "%s/a.json\n%s/b.OBJ\n%s/c.ply\n%s/sub\n", dir, dir, dir, dir);
    ck_assert_str_eq(out, words);
    snprintf(words, sizeof words, "-o %s/", dir);
    complete(2, words);
    snprintf(words, sizeof words, "%s/e.png\n%s/f.EXR\n%s/sub\n", dir, dir, dir);
    ck_assert_str_eq(out, words);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("completion");
    if (system("command -v bash >/dev/null 2>&1") != 0) {
        ts_skip("completion", 5, "bash is not installed");
        return ts_run(s);
    }
    ts_add(s, "options", options_complete_from_the_program_s_list, 0);
    ts_add(s, "names", shading_and_view_complete_their_names, 0);
    ts_add(s, "equals", a_value_after_an_equals_sign_completes_too, 0);
    ts_add(s, "set_paths", set_paths_come_from_the_scene_given, 0);
    ts_add(s, "files", file_arguments_complete_scene_and_mesh_files, 0);
    return ts_run(s);
}
