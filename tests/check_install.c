/* The library as others get it: the names the shared and the static
 * library define, make install into a DESTDIR and make uninstall, and
 * the examples built against what was installed through pkg-config,
 * shared and static. Compilers run with $CC (default cc) and $SANFLAGS,
 * the flags the library was built with (make check passes them). */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "testpng.h"
#include "testsuite.h"

/* The project root (where the tests run), $BUILD/tests/tmp/install and
 * the DESTDIR that main installs into, PREFIX /usr. */
static char root[1024], tmp[512], dest[1600];
static char out[16384];

/* The script that fmt and its values make, run from the root (tp_sh);
 * its output in out. */
#define run(...) tp_sh(root, out, sizeof out, __VA_ARGS__)
/* run, failing the test with the script's output when it fails. */
#define RUN_OK(...) ck_assert_msg(run(__VA_ARGS__) == 0, "%s", out)

/* The environment that makes pkg-config find the installed scanlit.pc
 * and prefix its paths with the DESTDIR. */
#define PKG "PKG_CONFIG_PATH='%s/usr/lib/pkgconfig' PKG_CONFIG_SYSROOT_DIR='%s' pkg-config"
/* The compiler and the flags every example is built with. */
#define CC "${CC:-cc} -std=c99 -Wall -Wextra -Werror $SANFLAGS"

START_TEST(shared_library_exports_only_sl_names)
{
    RUN_OK("nm -D --defined-only \"$BUILD/libscanlit.so\" | awk 'NF == 3 {print $3}' > %s/so.txt;"
           "grep -qx sl_render_into %s/so.txt; ! grep -v '^sl_' %s/so.txt", tmp, tmp, tmp);
}
END_TEST

START_TEST(static_library_defines_only_sl_names)
{
    RUN_OK("nm -g --defined-only \"$BUILD/libscanlit.a\" | awk 'NF == 3 {print $3}' > %s/a.txt;"
           "grep -qx sl_render_into %s/a.txt; ! grep -v '^sl_' %s/a.txt", tmp, tmp, tmp);
}
END_TEST

/* A program with functions named as the library's internal ones (the
 * names of mesh.c, error.c, json.c) links with libscanlit.a, and each
 * side calls its own. */
START_TEST(static_library_links_beside_a_program_s_own_internal_names)
{
    static const char prog[] =
        "#include <stdio.h>\n#include <string.h>\n#include <scanlit.h>\n"
        "void mesh_free(void *m);\nint err_set(void);\nint js_load(int x);\n"
        "void mesh_free(void *m) { (void)m; }\n"
        "int err_set(void) { return 41; }\n"
        "int js_load(int x) { return x + 1; }\n"
        "int main(void)\n{\n"
        "    static const char t[] = \"{\\\"render\\\": {\\\"width\\\": 0}}\";\n"
        "    sl_diag d;\n"
        "    sl_diag_init(&d);\n"
        "    mesh_free(NULL);\n"
        "    if (sl_scene_load_string(\"t\", t, strlen(t), NULL, NULL, &d)) return 1;\n"
        "    printf(\"%d %d %zu\\n\", err_set(), js_load(1), sl_diag_errors(&d));\n"
        "    sl_diag_free(&d);\n"
        "    return 0;\n}\n";
    char path[600];
    snprintf(path, sizeof path, "%s/own_names.c", tmp);
    ck_assert_int_eq(tp_write(path, prog), 0);
    RUN_OK(CC " -Iinclude %s \"$BUILD/libscanlit.a\""
           " $(" PKG " --static --libs scanlit | sed 's/-lscanlit //')"
           " -o %s/own_names && %s/own_names", path, dest, dest, tmp, tmp);
    ck_assert_str_eq(out, "41 2 1\n");
}
END_TEST

/* Every file of the installation, under DESTDIR/usr. */
static const char *const installed[] = {
    "bin/scanlit", "lib/libscanlit.a", "lib/libscanlit.so", "lib/libscanlit.so.0",
    "lib/libscanlit.so.0.1.0", "include/scanlit.h", "lib/pkgconfig/scanlit.pc",
    "share/man/man1/scanlit.1", "share/man/man3/scanlit.3", "share/man/man5/scanlit-scene.5",
    "share/bash-completion/completions/scanlit"};

START_TEST(install_writes_every_file_with_the_soname_links)
{
    size_t i;
    for (i = 0; i < sizeof installed / sizeof *installed; i++)
        RUN_OK("test -f '%s/usr/%s'", dest, installed[i]);
    RUN_OK("test \"$(readlink '%s/usr/lib/libscanlit.so')\" = libscanlit.so.0 &&"
           "test \"$(readlink '%s/usr/lib/libscanlit.so.0')\" = libscanlit.so.0.1.0 &&"
           "readelf -d '%s/usr/lib/libscanlit.so.0.1.0' | grep -q 'SONAME.*\\[libscanlit.so.0\\]'",
           dest, dest, dest);
    RUN_OK(PKG " --modversion scanlit", dest, dest);
    ck_assert_str_eq(out, "0.1.0\n");
}
END_TEST

/* The pixel examples/embed.c prints of examples/embed.json's background
 * (0.1 linear, 89 in sRGB) and of its ball. */
static const char corner[] = "pixel 1,1: 89 89 89 255\n";

START_TEST(embed_builds_and_runs_against_the_installed_shared_library)
{
    RUN_OK(CC " examples/embed.c $(" PKG " --cflags --libs scanlit) -o %s/embed-shared &&"
           "readelf -d %s/embed-shared | grep -q 'NEEDED.*libscanlit.so.0'",
           dest, dest, tmp, tmp);
    RUN_OK("LD_LIBRARY_PATH='%s/usr/lib' %s/embed-shared examples/embed.json 1 1", dest, tmp);
    ck_assert_str_eq(out, corner);
    RUN_OK("LD_LIBRARY_PATH='%s/usr/lib' %s/embed-shared examples/embed.json 32 24", dest, tmp);
    ck_assert_str_ne(out, "pixel 32,24: 89 89 89 255\n");
}
END_TEST

/* --static adds Libs.private and the Requires.private libraries; the
 * archive replaces -lscanlit, and the program needs no libscanlit.so. */
START_TEST(embed_builds_and_runs_against_the_installed_static_library)
{
    RUN_OK(CC " examples/embed.c $(" PKG " --cflags scanlit)"
           " $(" PKG " --static --libs scanlit | sed 's/-lscanlit /-l:libscanlit.a /')"
           " -o %s/embed-static && ! readelf -d %s/embed-static | grep -q libscanlit",
           dest, dest, dest, dest, tmp, tmp);
    RUN_OK("%s/embed-static examples/embed.json 1 1", tmp);
    ck_assert_str_eq(out, corner);
}
END_TEST

/* The PNG offscreen.c encodes in memory is the file it writes, and a PNG
 * of the size it says. */
START_TEST(offscreen_encodes_a_png_in_memory)
{
    tp_image im;
    char png[600];
    snprintf(png, sizeof png, "%s/offscreen.png", tmp);
    remove(png);
    RUN_OK(CC " examples/offscreen.c $(" PKG " --cflags --libs scanlit) -o %s/offscreen",
           dest, dest, tmp);
    RUN_OK("LD_LIBRARY_PATH='%s/usr/lib' %s/offscreen %s > %s/said.txt; grep -x"
           " \"offscreen: 96x96 PNG, $(wc -c < %s) bytes in memory, written to %s\" %s/said.txt",
           dest, tmp, png, tmp, png, png, tmp);
    ck_assert_int_eq(tp_read(png, &im), 0);
    ck_assert_int_eq(im.width, 96);
    ck_assert_int_eq(im.height, 96);
    tp_free(&im);
}
END_TEST

/* uninstall leaves the DESTDIR as it was before install: the files that
 * were there stay, nothing of scanlit's does. */
START_TEST(uninstall_removes_exactly_what_install_wrote)
{
    RUN_OK("d=%s/again; rm -rf \"$d\"; mkdir -p \"$d/usr/lib\" \"$d/usr/bin\";"
           "echo other > \"$d/usr/lib/libother.so\"; echo other > \"$d/usr/bin/other\";"
           "(cd \"$d\" && find . ! -type d | sort) > %s/before.txt;"
           "make -s --no-print-directory install DESTDIR=\"$d\" PREFIX=/usr BUILD=\"$BUILD\";"
           "test -f \"$d/usr/lib/libscanlit.so.0.1.0\";"
           "make -s --no-print-directory uninstall DESTDIR=\"$d\" PREFIX=/usr BUILD=\"$BUILD\";"
           "(cd \"$d\" && find . ! -type d | sort) | diff %s/before.txt -",
           tmp, tmp, tmp);
}
END_TEST

/* Seconds a test may take: compiling and linking a program or two. */
#define TIMEOUT 120

int main(void)
{
    Suite *s = suite_create("install");
    if (!getcwd(root, sizeof root)) return 1;
    ts_dir("tmp/install", tmp, sizeof tmp);
    snprintf(dest, sizeof dest, "%s/%s/dest", root, tmp);
    if (run("rm -rf '%s'; make -s --no-print-directory install DESTDIR='%s' PREFIX=/usr"
            " BUILD=\"$BUILD\"", dest, dest) != 0)
        fprintf(stderr, "make install failed:\n%s", out);
    ts_add(s, "so_names", shared_library_exports_only_sl_names, TIMEOUT);
    ts_add(s, "a_names", static_library_defines_only_sl_names, TIMEOUT);
    ts_add(s, "own_names", static_library_links_beside_a_program_s_own_internal_names, TIMEOUT);
    ts_add(s, "install", install_writes_every_file_with_the_soname_links, TIMEOUT);
    ts_add(s, "embed_shared", embed_builds_and_runs_against_the_installed_shared_library,
           TIMEOUT);
    ts_add(s, "embed_static", embed_builds_and_runs_against_the_installed_static_library,
           TIMEOUT);
    ts_add(s, "offscreen", offscreen_encodes_a_png_in_memory, TIMEOUT);
    ts_add(s, "uninstall", uninstall_removes_exactly_what_install_wrote, TIMEOUT);
    return ts_run(s);
}
