/* The command line: options, messages, outputs and exit statuses of
 * $BUILD/scanlit, run as a user would run it. */
#define _XOPEN_SOURCE 600 /* posix_openpt */
#include <check.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "testpng.h"
#include "testsuite.h"

static char err[16384];
/* $BUILD/tests/tmp/cli, where the tests' outputs go. */
static char tmp[512];

/* Runs scanlit from the project root with the arguments that fmt and its
 * values make, such as "-o %s/x.png scene.json", tmp; returns its exit
 * status. Its standard output goes to tmp/stdout.txt. */
static int scanlit(const char *fmt, ...)
{
    char args[2048], cmd[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "%s/scanlit %s >%s/stdout.txt", ts_build(), args, tmp);
    return tp_run(cmd, err, sizeof err);
}

/* tmp/name, in a buffer that the next call overwrites. */
static const char *at(const char *name)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", tmp, name);
    return path;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

START_TEST(version_prints_the_version_and_exits_0)
{
    char out[256];
    ck_assert_int_eq(scanlit("--version"), 0);
    tp_slurp(at("stdout.txt"), out, sizeof out);
    ck_assert_str_eq(out, "scanlit 0.1.0\n");
}
END_TEST

START_TEST(help_lists_the_options_and_exits_0)
{
    char out[4096];
    ck_assert_int_eq(scanlit("--help"), 0);
    tp_slurp(at("stdout.txt"), out, sizeof out);
    ck_assert_ptr_nonnull(strstr(out, "--output"));
    ck_assert_ptr_nonnull(strstr(out, "--set PATH=VALUE"));
    ck_assert_ptr_nonnull(strstr(out, "--check"));
}
END_TEST

START_TEST(usage_errors_exit_2)
{
    ck_assert_int_eq(scanlit(""), 2);
    ck_assert_ptr_nonnull(strstr(err, "no scene file given"));
    ck_assert_int_eq(scanlit("--frobnicate tests/scenes/small.json"), 2);
    ck_assert_ptr_nonnull(strstr(err, "unknown option '--frobnicate'"));
    ck_assert_int_eq(scanlit("-s 64by48 tests/scenes/small.json"), 2);
    ck_assert_ptr_nonnull(strstr(err, "WIDTHxHEIGHT"));
    ck_assert_int_eq(scanlit("--shading toon tests/scenes/small.json"), 2);
    ck_assert_int_eq(scanlit("-D nothing tests/scenes/small.json"), 2);
    ck_assert_int_eq(scanlit("-o"), 2);
    ck_assert_ptr_nonnull(strstr(err, "needs a value"));
}
END_TEST

START_TEST(invalid_scene_exits_2_with_position_and_suggestion)
{
    ck_assert_int_eq(scanlit("-o %s/typo.png tests/scenes/typo.json", tmp), 2);
    ck_assert_ptr_nonnull(strstr(err, "tests/scenes/typo.json:2:27: error: "));
    ck_assert_ptr_nonnull(strstr(err, "did you mean 'height'?"));
    ck_assert(!file_exists(at("typo.png")));
}
END_TEST

START_TEST(missing_scene_file_exits_2)
{
    ck_assert_int_eq(scanlit("tests/scenes/no-such-file.json"), 2);
    ck_assert_ptr_nonnull(strstr(err, "tests/scenes/no-such-file.json"));
}
END_TEST

START_TEST(check_validates_and_renders_nothing)
{
    ck_assert_int_eq(scanlit("--check -o %s/checked.png tests/scenes/small.json", tmp), 0);
    ck_assert(!file_exists(at("checked.png")));
    ck_assert_int_eq(scanlit("--check tests/scenes/small.json tests/scenes/typo.json"), 2);
}
END_TEST

START_TEST(output_option_writes_a_png_of_the_scene_size)
{
    tp_image im;
    ck_assert_int_eq(scanlit("-o %s/small.png tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(tp_read(at("small.png"), &im), 0);
    ck_assert_int_eq(im.width, 64);
    ck_assert_int_eq(im.height, 48);
    ck_assert_int_eq(im.channels, 3);
    tp_free(&im);
}
END_TEST

START_TEST(size_and_set_override_the_scene)
{
    tp_image im;
    ck_assert_int_eq(scanlit("-s 40x30 -o %s/sized.png tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(tp_read(at("sized.png"), &im), 0);
    ck_assert_int_eq(im.width, 40);
    ck_assert_int_eq(im.height, 30);
    tp_free(&im);
    ck_assert_int_eq(scanlit("-D render.width=20 --set render.alpha=true -o "
                             "%s/set.png tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(tp_read(at("set.png"), &im), 0);
    ck_assert_int_eq(im.width, 20);
    ck_assert_int_eq(im.channels, 4);
    tp_free(&im);
}
END_TEST

START_TEST(bad_override_value_exits_2)
{
    ck_assert_int_eq(scanlit("-D render.width=0 tests/scenes/small.json"), 2);
    ck_assert_ptr_nonnull(strstr(err, "render.width=0"));
}
END_TEST

START_TEST(shading_option_changes_the_picture)
{
    /* A sphere: flat facets against a smooth gradient. */
    tp_image a, b;
    size_t i, n, differ = 0;
    ck_assert_int_eq(scanlit("--shading flat -D objects.box.mesh.primitive=sphere -o "
                             "%s/sflat.png tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(scanlit("--shading phong -D objects.box.mesh.primitive=sphere -o "
                             "%s/sphong.png tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(tp_read(at("sflat.png"), &a), 0);
    ck_assert_int_eq(tp_read(at("sphong.png"), &b), 0);
    n = (size_t)a.width * a.height * a.channels;
    for (i = 0; i < n; i++) differ += a.data[i] != b.data[i];
    ck_assert_uint_gt(differ, 100);
    tp_free(&a);
    tp_free(&b);
}
END_TEST

/* Runs scanlit on file (from the project root) in tmp, where its default
 * output goes; returns its exit status. */
static int scanlit_in_tmp(const char *file)
{
    char cmd[8192], cwd[1024];
    ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
    snprintf(cmd, sizeof cmd, "cd %s && %s/%s/scanlit %s/%s", tmp, cwd, ts_build(), cwd, file);
    return tp_run(cmd, err, sizeof err);
}

START_TEST(default_output_is_the_scene_name_in_the_current_directory)
{
    ck_assert_int_eq(scanlit_in_tmp("tests/scenes/small.json"), 0);
    ck_assert(file_exists(at("small.png")));
}
END_TEST

START_TEST(exr_extension_writes_openexr)
{
    FILE *f;
    unsigned char magic[4] = {0};
    ck_assert_int_eq(scanlit("-o %s/small.exr tests/scenes/small.json", tmp), 0);
    f = fopen(at("small.exr"), "rb");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fread(magic, 1, 4, f), 4);
    fclose(f);
    /* the OpenEXR magic number 20000630 */
    ck_assert(magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01);
}
END_TEST

/* The output's directory would have to be made where a file is: refused
 * before rendering, naming the job and the directory, by the render,
 * --check and --list alike (mkdir fails there whoever runs the test). */
START_TEST(unwritable_output_directory_exits_2_naming_it)
{
    static const char *const modes[] = {"", "--check", "--list"};
    char want[2048];
    FILE *f = fopen(at("afile"), "w");
    int i;
    ck_assert_ptr_nonnull(f);
    fclose(f);
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(scanlit("%s -o %s/afile/x.png tests/scenes/small.json", modes[i], tmp), 2);
        snprintf(want, sizeof want, "tests/scenes/small.json: error: job 1: output "
                 "'%s/afile/x.png': cannot create directory '%s/afile': Not a directory\n",
                 tmp, tmp);
        ck_assert_str_eq(err, want);
    }
}
END_TEST

/* A wrong extension, or an output that is a directory, is refused
 * before rendering by every mode; nothing is written. */
START_TEST(bad_output_paths_exit_2_before_rendering)
{
    static const char *const modes[] = {"", "--check", "--list"};
    int i;
    ck_assert_int_eq(mkdir(at("dir.png"), 0777) == 0 || file_exists(at("dir.png")), 1);
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(scanlit("%s -o %s/out.jpg tests/scenes/small.json", modes[i], tmp), 2);
        ck_assert_ptr_nonnull(strstr(err, "unsupported image format '.jpg': use .png or .exr"));
        ck_assert_int_eq(scanlit("%s -o %s/dir.png tests/scenes/small.json", modes[i], tmp), 2);
        ck_assert_ptr_nonnull(strstr(err, "dir.png': is a directory"));
    }
    ck_assert(!file_exists(at("out.jpg")));
    tp_slurp(at("stdout.txt"), err, sizeof err);
    ck_assert_str_eq(err, "");
}
END_TEST

/* A job's frames after its first are checked by a stat each (the
 * directory was probed for the first): one that is a directory is still
 * refused, by name. */
START_TEST(frame_output_that_is_a_directory_exits_2)
{
    static const char *const modes[] = {"", "--check", "--list"};
    char scene[1100], text[2048];
    int i;
    snprintf(scene, sizeof scene, "%s", at("frames.json"));
    snprintf(text, sizeof text,
             "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"}}],\n"
             " \"jobs\": [{\"output\": \"%s/fr/f-#.png\", \"frames\": 3}]}\n", tmp);
    ck_assert_int_eq(tp_write(scene, text), 0);
    ck_assert_int_eq(mkdir(at("fr"), 0777) == 0 || file_exists(at("fr")), 1);
    ck_assert_int_eq(mkdir(at("fr/f-2.png"), 0777) == 0 || file_exists(at("fr/f-2.png")), 1);
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(scanlit("%s -q %s", modes[i], scene), 2);
        ck_assert_ptr_nonnull(strstr(err, "f-2.png': is a directory"));
    }
    ck_assert(!file_exists(at("fr/f-1.png")));
}
END_TEST

/* Two jobs with one output would overwrite each other: known before
 * anything renders, and an invalid run however it is asked for. */
START_TEST(two_jobs_writing_one_output_exit_2_before_rendering)
{
    static const char *const modes[] = {"", "--check", "--list"};
    char scene[1100], text[4096];
    int i;
    snprintf(scene, sizeof scene, "%s", at("twice.json"));
    snprintf(text, sizeof text,
             "{\"objects\": [{\"mesh\": {\"primitive\": \"cube\"}}],\n"
             " \"jobs\": [{\"output\": \"%s/one.png\"}, {\"output\": \"%s/two.png\"},\n"
             "          {\"output\": \"%s/one.png\", \"set\": {\"ambient\": 1}}]}\n",
             tmp, tmp, tmp);
    ck_assert_int_eq(tp_write(scene, text), 0);
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(scanlit("%s -q %s", modes[i], scene), 2);
        snprintf(text, sizeof text, "%s: error: job 3 frame 1 writes '%s/one.png', which job 1 "
                 "frame 1 of %s writes too\n", scene, tmp, scene);
        ck_assert_str_eq(err, text);
    }
    ck_assert(!file_exists(at("one.png")));
    ck_assert(!file_exists(at("two.png")));
}
END_TEST

/* A full disk under -o - is a clean failure of the frame, with the reason. */
START_TEST(full_disk_on_stdout_fails_the_frame)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "%s/scanlit -o - tests/scenes/small.json >/dev/full", ts_build());
    ck_assert_int_eq(tp_run(cmd, err, sizeof err), 1);
    ck_assert_ptr_nonnull(strstr(err, strerror(ENOSPC)));
}
END_TEST

/* "unshare -rm sh -c '...'": the commands, run as root of a mount
 * namespace of their own, after a 4 KiB tmpfs is mounted on tmp/full. */
static int in_tiny_tmpfs(const char *commands)
{
    char cmd[4096];
    mkdir(at("full"), 0777);
    snprintf(cmd, sizeof cmd, "unshare -rm sh -c 'mount -t tmpfs -o size=4k tmpfs %s/full && %s'",
             tmp, commands);
    return tp_run(cmd, err, sizeof err);
}

/* A file system that fills up during the write: the frame fails with
 * the reason, and nothing is left in the directory. */
START_TEST(full_file_system_fails_the_frame_leaving_nothing)
{
    char cmd[3000], list[256];
    snprintf(cmd, sizeof cmd, "%s/scanlit -q -s 1024x768 -o %s/full/x.png tests/scenes/small.json; "
             "echo $? > %s/full-status.txt; ls -A %s/full > %s/full-list.txt", ts_build(), tmp,
             tmp, tmp, tmp);
    ck_assert_int_eq(in_tiny_tmpfs(cmd), 0);
    ck_assert_ptr_nonnull(strstr(err, "cannot write PNG: No space left on device"));
    tp_slurp(at("full-status.txt"), list, sizeof list);
    ck_assert_str_eq(list, "1\n");
    tp_slurp(at("full-list.txt"), list, sizeof list);
    ck_assert_str_eq(list, "");
}
END_TEST

/* -f that meets no job's frames is an error listing what the jobs have;
 * one that meets some job's frames is not. */
START_TEST(frames_outside_every_job_exit_2_naming_their_ranges)
{
    ck_assert_int_eq(scanlit("--list -f 30-40 tests/scenes/tetra.json tests/scenes/small.json"), 2);
    ck_assert_str_eq(err, "scanlit: error: -f 30-40: no job has these frames (tests/scenes/"
                          "tetra.json job 1: 1-3, tests/scenes/small.json job 1: 1)\n");
    ck_assert_int_eq(scanlit("--list -f 3-40 tests/scenes/tetra.json tests/scenes/small.json"), 0);
}
END_TEST

/* A bad value is reported under the option that gave it, as written. */
START_TEST(bad_option_value_names_the_option)
{
    ck_assert_int_eq(scanlit("--check --samples 9 tests/scenes/small.json"), 2);
    ck_assert_str_eq(err, "--samples 9: error: 'samples' must be 1..8, not 9\n");
    ck_assert_int_eq(scanlit("--check tests/scenes/small.json -s 0x48"), 2);
    ck_assert_str_eq(err, "-s 0x48: error: 'width' must be 1..16384, not 0\n");
    ck_assert_int_eq(scanlit("--check --set=render.cull=frnt tests/scenes/small.json"), 2);
    ck_assert_ptr_nonnull(strstr(err, "--set=render.cull=frnt: error: unknown cull mode 'frnt'"));
}
END_TEST

START_TEST(missing_output_directories_are_created)
{
    ck_assert_int_eq(scanlit("-o %s/new/deeper/x.png tests/scenes/small.json", tmp), 0);
    ck_assert(file_exists(at("new/deeper/x.png")));
}
END_TEST

/* tmp/name is a width x height image with something drawn at its centre
 * and the background in its top left corner. */
static void assert_framed(const char *name, int width, int height)
{
    tp_image im;
    ck_assert_int_eq(tp_read(at(name), &im), 0);
    ck_assert_int_eq(im.width, width);
    ck_assert_int_eq(im.height, height);
    ck_assert_uint_gt(im.data[((size_t)height / 2 * width + width / 2) * 3], 0);
    ck_assert_uint_eq(im.data[0], 0);
    tp_free(&im);
}

START_TEST(fit_option_frames_what_the_camera_misses)
{
    tp_image im;
    /* small.json's cube moved far off to the side: only --fit sees it */
    ck_assert_int_eq(scanlit("-D objects.box.translate=[40,0,0] -o %s/missed.png "
                             "tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(tp_read(at("missed.png"), &im), 0);
    ck_assert_uint_eq(im.data[(24 * 64 + 32) * 3], 0);
    tp_free(&im);
    ck_assert_int_eq(scanlit("--fit -D objects.box.translate=[40,0,0] -o %s/fitted.png "
                             "tests/scenes/small.json", tmp), 0);
    assert_framed("fitted.png", 64, 48);
}
END_TEST

START_TEST(mesh_file_renders_framed_to_its_name_in_the_current_directory)
{
    remove(at("tetra.png"));
    ck_assert_int_eq(scanlit_in_tmp("tests/scenes/tetra.obj"), 0);
    assert_framed("tetra.png", 640, 480);
}
END_TEST

START_TEST(options_apply_to_a_mesh_file)
{
    tp_image im;
    ck_assert_int_eq(scanlit("-s 64x48 -D ambient=1 -o %s/quad.png tests/data/quad_ascii.ply",
                             tmp), 0);
    ck_assert_int_eq(tp_read(at("quad.png"), &im), 0);
    ck_assert_int_eq(im.width, 64);
    ck_assert_int_eq(im.height, 48);
    tp_free(&im);
    ck_assert_int_eq(scanlit("-M tests/scenes/tetra.obj"), 0);
    tp_slurp(at("stdout.txt"), err, sizeof err);
    ck_assert_str_eq(err, "tetra.png: tests/scenes/tetra.obj\n\ntests/scenes/tetra.obj:\n");
}
END_TEST

/* The implied scene is no file: what is reported there has no position. */
START_TEST(missing_mesh_file_is_reported_without_a_position)
{
    ck_assert_int_eq(scanlit("-o %s/none.png tests/scenes/no-such.obj", tmp), 1);
    ck_assert_ptr_nonnull(strstr(err, "tests/scenes/no-such.obj: error: cannot read mesh file "
                                      "'tests/scenes/no-such.obj'"));
    ck_assert_ptr_null(strstr(err, "no-such.obj:1"));
    ck_assert_ptr_null(strstr(err, "note:"));
}
END_TEST

/* Three frames of one job, all empty: one warning, saying why and what
 * to do; -q silences it. */
START_TEST(frames_that_draw_nothing_warn_once_per_job)
{
    ck_assert_int_eq(scanlit("-D objects.0.translate=[0,0,50] -o %s/away-#.png "
                             "tests/scenes/tetra.json", tmp), 0);
    ck_assert_int_eq(tp_count(err, "drew nothing"), 1);
    /* whichever frame finishes first */
    ck_assert_ptr_nonnull(strstr(err, "tests/scenes/tetra.json: warning: job 1 frame "));
    ck_assert_ptr_nonnull(strstr(err, " drew nothing: of its 4 polygons: 4 behind the camera "
                                      "or outside its view\n"));
    ck_assert_ptr_nonnull(strstr(err, "--fit"));
    ck_assert_int_eq(scanlit("-q -D objects.0.translate=[0,0,50] -o %s/away-#.png "
                             "tests/scenes/tetra.json", tmp), 0);
    ck_assert_str_eq(err, "");
}
END_TEST

/* Whether the files at a and b hold the same bytes. */
static int same_bytes(const char *a, const char *b)
{
    char cmd[5200];
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", a, b);
    return system(cmd) == 0;
}

/* -o - writes to standard output the bytes the file would hold: PNG,
 * or OpenEXR with --format exr; --format alone is a usage error. */
START_TEST(stdout_output_holds_the_file_s_bytes)
{
    char file[1100], out[1100];
    tp_image im;
    ck_assert_int_eq(scanlit("-o %s/file.png tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(scanlit("-o - tests/scenes/small.json"), 0);
    snprintf(file, sizeof file, "%s", at("file.png"));
    snprintf(out, sizeof out, "%s", at("stdout.txt"));
    ck_assert(same_bytes(out, file));
    ck_assert_int_eq(tp_read(out, &im), 0);
    ck_assert_int_eq(im.width, 64);
    tp_free(&im);
    ck_assert_int_eq(scanlit("-o %s/file.exr tests/scenes/small.json", tmp), 0);
    ck_assert_int_eq(scanlit("--format exr -o - tests/scenes/small.json"), 0);
    snprintf(file, sizeof file, "%s", at("file.exr"));
    ck_assert(same_bytes(out, file));
    ck_assert_int_eq(scanlit("--format exr -o %s/x.png tests/scenes/small.json", tmp), 2);
    ck_assert_ptr_nonnull(strstr(err, "--format is the format of -o -"));
}
END_TEST

/* "-" reads the scene from standard input: relative paths from the
 * current directory, messages and the default output under "stdin". */
START_TEST(stdin_scene_renders_like_the_file)
{
    char cmd[4096], cwd[1024];
    snprintf(cmd, sizeof cmd, "cat tests/scenes/small.json | %s/scanlit - -o %s/piped.png",
             ts_build(), tmp);
    ck_assert_int_eq(tp_run(cmd, err, sizeof err), 0);
    ck_assert_int_eq(scanlit("-o %s/direct.png tests/scenes/small.json", tmp), 0);
    snprintf(cmd, sizeof cmd, "%s", at("piped.png"));
    ck_assert(same_bytes(cmd, at("direct.png")));
    snprintf(cmd, sizeof cmd, "echo '{\"meshes\": {\"t\": {\"file\": \"tests/scenes/tetra.obj\"}},"
             " \"objects\": [{\"mesh\": \"t\"}], \"render\": {\"width\": 0}}' | %s/scanlit -",
             ts_build());
    ck_assert_int_eq(tp_run(cmd, err, sizeof err), 2);
    ck_assert_str_eq(err, "stdin:1:103: error: 'width' must be 1..16384, not 0\n");
    remove(at("stdin.png"));
    ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
    snprintf(cmd, sizeof cmd, "cd %s && echo '{\"objects\": []}' | %s/%s/scanlit -q -", tmp, cwd,
             ts_build());
    ck_assert_int_eq(tp_run(cmd, err, sizeof err), 0);
    ck_assert(file_exists(at("stdin.png")));
}
END_TEST

/* A pseudo terminal for scanlit's output: its master, whose reads give
 * what was written to the slave at path; the slave is kept open in
 * *slave so that the output stays to be read after scanlit exits. */
static int pty_open(char *path, size_t size, int *slave)
{
    int fd = posix_openpt(O_RDWR | O_NOCTTY);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(grantpt(fd), 0);
    ck_assert_int_eq(unlockpt(fd), 0);
    snprintf(path, size, "%s", ptsname(fd));
    *slave = open(path, O_RDWR | O_NOCTTY);
    ck_assert_int_ge(*slave, 0);
    ck_assert_int_eq(fcntl(fd, F_SETFL, O_NONBLOCK), 0);
    return fd;
}

/* Runs "ENV scanlit ARGS" with standard error on a pseudo terminal and
 * standard output in tmp/stdout.txt; what the terminal got goes into
 * out. Returns the exit status. */
static int scanlit_on_terminal(const char *env, const char *args, char *out, size_t size)
{
    char tty[256], cmd[4096];
    int slave, fd = pty_open(tty, sizeof tty, &slave), st;
    ssize_t n;
    snprintf(cmd, sizeof cmd, "%s %s/scanlit %s 2>%s >%s", env, ts_build(), args, tty,
             at("stdout.txt"));
    st = system(cmd);
    n = read(fd, out, size - 1);
    out[n > 0 ? n : 0] = '\0';
    close(slave);
    close(fd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* An image is not sent to a terminal: standard output on a pseudo
 * terminal makes -o - a usage error, and nothing is rendered. */
START_TEST(stdout_output_to_a_terminal_is_refused)
{
    char cmd[2048], tty[256];
    int slave, fd = pty_open(tty, sizeof tty, &slave);
    snprintf(cmd, sizeof cmd, "%s/scanlit -o - tests/scenes/small.json >%s", ts_build(), tty);
    ck_assert_int_eq(tp_run(cmd, err, sizeof err), 2);
    ck_assert_ptr_nonnull(strstr(err, "standard output, which is a terminal"));
    close(slave);
    close(fd);
}
END_TEST

/* On a terminal, messages are coloured as gcc colours them: the place in
 * bold, error bold red, warning bold magenta, note bold cyan; not with
 * NO_COLOR set, and never into a file (the other tests). */
START_TEST(messages_on_a_terminal_are_coloured)
{
    char out[8192];
    ck_assert_int_eq(scanlit_on_terminal("", "--check tests/scenes/typo.json", out, sizeof out),
                     2);
    ck_assert_ptr_nonnull(strstr(out, "\033[01mtests/scenes/typo.json:2:27:\033[m "
                                      "\033[01;31merror:\033[m unknown key 'hieght'"));
    ck_assert_int_eq(scanlit_on_terminal("", "-D objects.box.translate=[0,0,50] -o - "
                                         "tests/scenes/small.json", out, sizeof out), 0);
    ck_assert_ptr_nonnull(strstr(out, "\033[01;35mwarning:\033[m job 1 frame 1 drew nothing"));
    ck_assert_ptr_nonnull(strstr(out, "\033[01;36mnote:\033[m --fit"));
    ck_assert_int_eq(scanlit_on_terminal("NO_COLOR=1", "--check tests/scenes/typo.json", out,
                                         sizeof out), 2);
    ck_assert_ptr_null(strchr(out, '\033'));
    ck_assert_ptr_nonnull(strstr(out, "tests/scenes/typo.json:2:27: error: unknown key"));
    ck_assert_int_eq(scanlit("--check tests/scenes/typo.json"), 2);
    ck_assert_ptr_null(strchr(err, '\033'));
}
END_TEST

/* Seconds a test may take: each test runs $BUILD/scanlit. */
#define TIMEOUT 60

/* --stats: one line per frame in frame order, whatever order the two
 * threads finish them in, with its figures named, then a summary. */
START_TEST(stats_are_named_in_frame_order_with_a_summary)
{
    char out[16384], want[640], *at_line = out;
    int f;
    ck_assert_int_eq(scanlit("-q -j2 --stats -f 1-8 -o %s/st/f-###.png tests/scenes/spin.json", tmp), 0);
    tp_slurp(at("stdout.txt"), out, sizeof out);
    for (f = 1; f <= 8; f++) {
        snprintf(want, sizeof want, "%s/st/f-%03d.png: faces ", tmp, f);
        ck_assert_msg((at_line = strstr(at_line, want)) != NULL, "frame %d out of order:\n%s", f, out);
        at_line += strlen(want);
    }
    ck_assert_ptr_nonnull(strstr(out, ", polygons drawn "));
    ck_assert_ptr_nonnull(strstr(out, ", samples shaded "));
    ck_assert_ptr_nonnull(strstr(at_line, "\ntotal: 8 frames rendered, faces "));
}
END_TEST

/* --progress off a terminal: a line per frame saying rendered or skipped
 * (--resume), then the totals. */
START_TEST(progress_lines_say_rendered_or_skipped)
{
    ck_assert_int_eq(scanlit("-q -j1 -f 1-2 -o %s/pr/f-###.png tests/scenes/spin.json", tmp), 0);
    ck_assert_int_eq(scanlit("-j1 --progress --resume -f 1-3 -o %s/pr/f-###.png "
                             "tests/scenes/spin.json", tmp), 0);
    ck_assert_ptr_nonnull(strstr(err, "scanlit: 1/3 skipped "));
    ck_assert_ptr_nonnull(strstr(err, "scanlit: 2/3 skipped "));
    ck_assert_ptr_nonnull(strstr(err, "scanlit: 3/3 rendered "));
    ck_assert_ptr_nonnull(strstr(err, "scanlit: 1 rendered, 2 skipped, 0 failed in "));
}
END_TEST

/* On a terminal the line counts rendered and skipped frames apart and
 * ends with the totals and the time taken. */
START_TEST(progress_on_a_terminal_counts_skipped_frames_apart)
{
    char args[1024], out[8192];
    ck_assert_int_eq(scanlit("-q -j1 -f 1-2 -o %s/pt/f-###.png tests/scenes/spin.json", tmp), 0);
    snprintf(args, sizeof args, "-j1 --resume -f 1-4 -o %s/pt/f-###.png tests/scenes/spin.json", tmp);
    ck_assert_int_eq(scanlit_on_terminal("NO_COLOR=1", args, out, sizeof out), 0);
    ck_assert_msg(strstr(out, "rendered, 2 skipped") != NULL, "%s", out);
    ck_assert_msg(strstr(out, "scanlit: 2 rendered, 2 skipped, 0 failed in ") != NULL, "%s", out);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cli");
    char cmd[1200];
    int pty;
    ts_dir("tmp/cli", tmp, sizeof tmp);
    snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", tmp, tmp);
    if (system(cmd) != 0) return 1;
    ts_add(s, "version", version_prints_the_version_and_exits_0, TIMEOUT);
    ts_add(s, "help", help_lists_the_options_and_exits_0, TIMEOUT);
    ts_add(s, "usage_errors", usage_errors_exit_2, TIMEOUT);
    ts_add(s, "invalid_scene",
           invalid_scene_exits_2_with_position_and_suggestion, TIMEOUT);
    ts_add(s, "missing_scene", missing_scene_file_exits_2, TIMEOUT);
    ts_add(s, "check", check_validates_and_renders_nothing, TIMEOUT);
    ts_add(s, "output", output_option_writes_a_png_of_the_scene_size, TIMEOUT);
    ts_add(s, "overrides", size_and_set_override_the_scene, TIMEOUT);
    ts_add(s, "bad_override", bad_override_value_exits_2, TIMEOUT);
    ts_add(s, "shading_option", shading_option_changes_the_picture, TIMEOUT);
    ts_add(s, "default_output",
           default_output_is_the_scene_name_in_the_current_directory, TIMEOUT);
    ts_add(s, "exr", exr_extension_writes_openexr, TIMEOUT);
    ts_add(s, "unwritable_output", unwritable_output_directory_exits_2_naming_it, TIMEOUT);
    ts_add(s, "bad_output_paths", bad_output_paths_exit_2_before_rendering, TIMEOUT);
    ts_add(s, "frame_output_directory", frame_output_that_is_a_directory_exits_2, TIMEOUT);
    ts_add(s, "same_output", two_jobs_writing_one_output_exit_2_before_rendering, TIMEOUT);
    ts_add(s, "full_disk_stdout", full_disk_on_stdout_fails_the_frame, TIMEOUT);
    /* a tmpfs to fill takes a mount namespace, which not every machine
     * lets a user make */
    if (in_tiny_tmpfs("true") == 0)
        ts_add(s, "full_file_system", full_file_system_fails_the_frame_leaving_nothing,
               TIMEOUT);
    else
        ts_skip("full_file_system", 1, "cannot mount a tmpfs here (unshare -rm)");
    ts_add(s, "frames_outside", frames_outside_every_job_exit_2_naming_their_ranges, TIMEOUT);
    ts_add(s, "option_named", bad_option_value_names_the_option, TIMEOUT);
    ts_add(s, "mkdir", missing_output_directories_are_created, TIMEOUT);
    ts_add(s, "fit", fit_option_frames_what_the_camera_misses, TIMEOUT);
    ts_add(s, "mesh_file", mesh_file_renders_framed_to_its_name_in_the_current_directory,
           TIMEOUT);
    ts_add(s, "mesh_file_options", options_apply_to_a_mesh_file, TIMEOUT);
    ts_add(s, "mesh_file_missing", missing_mesh_file_is_reported_without_a_position, TIMEOUT);
    ts_add(s, "drew_nothing", frames_that_draw_nothing_warn_once_per_job, TIMEOUT);
    ts_add(s, "stdout", stdout_output_holds_the_file_s_bytes, TIMEOUT);
    ts_add(s, "stdin", stdin_scene_renders_like_the_file, TIMEOUT);
    ts_add(s, "stats_order", stats_are_named_in_frame_order_with_a_summary, TIMEOUT);
    ts_add(s, "progress_lines", progress_lines_say_rendered_or_skipped, TIMEOUT);
    /* without a pseudo terminal there is no terminal to refuse */
    if ((pty = posix_openpt(O_RDWR | O_NOCTTY)) >= 0) {
        close(pty);
        ts_add(s, "stdout_terminal", stdout_output_to_a_terminal_is_refused, TIMEOUT);
        ts_add(s, "colours", messages_on_a_terminal_are_coloured, TIMEOUT);
        ts_add(s, "progress_terminal", progress_on_a_terminal_counts_skipped_frames_apart, TIMEOUT);
    } else {
        ts_skip("stdout_terminal", 1, "no pseudo terminal to stand for one");
        ts_skip("colours", 1, "no pseudo terminal to stand for one");
        ts_skip("progress_terminal", 1, "no pseudo terminal to stand for one");
    }
    return ts_run(s);
}
