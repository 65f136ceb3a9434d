/* Batch work through $BUILD/scanlit: jobs and frames, threads and shards
 * giving the same bytes, --list, --resume, failures that do not stop the
 * others, signals, and the xargs recipe of the manual (its make recipe is
 * examples/turntable, run by check_examples.c). */
#include <check.h>
#include <dirent.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "image.h"
#include "mem.h"
#include "testpng.h"
#include "testsuite.h"

static char err[16384];
static char root[1024];
/* ROOT/$BUILD/scanlit: the tests run it from other directories. */
static char bin[1536];
/* ROOT/tests/scenes, which the runs name their scenes in. */
static char scenes[1100];
/* $BUILD/tests/tmp/batch: each run works in a folder of its own in it. */
static char tmp[512];

/* Runs "cd tmp/DIR && scanlit ARGS", ARGS made of fmt and its values;
 * returns the exit status. Its standard output goes to DIR/stdout.txt. */
static int run_in(const char *dir, const char *fmt, ...)
{
    char args[4096], cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "mkdir -p %s/%s && cd %s/%s && %s %s >stdout.txt",
             tmp, dir, tmp, dir, bin, args);
    return tp_run(cmd, err, sizeof err);
}

/* Runs the shell command that fmt and its values make in tmp; returns
 * its exit status. */
static int sh(const char *fmt, ...)
{
    char cmd[8192];
    int st, n;
    va_list ap;
    n = snprintf(cmd, sizeof cmd, "cd %s && ", tmp);
    va_start(ap, fmt);
    vsnprintf(cmd + n, sizeof cmd - (size_t)n, fmt, ap);
    va_end(ap);
    st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* tmp/NAME, NAME made of fmt and its values, in a buffer that the next
 * call overwrites. */
static const char *at(const char *fmt, ...)
{
    static char path[1024];
    char name[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(name, sizeof name, fmt, ap);
    va_end(ap);
    snprintf(path, sizeof path, "%s/%s", tmp, name);
    return path;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++) n += *s == '\n';
    return n;
}

START_TEST(list_prints_every_output_of_the_job)
{
    char out[8192];
    ck_assert_int_eq(run_in("list", "--list %s/spin.json", scenes), 0);
    tp_slurp(at("list/stdout.txt"), out, sizeof out);
    ck_assert_int_eq(count_lines(out), 24);
    ck_assert(strncmp(out, "spin/f-001.png\nspin/f-002.png\n", 30) == 0);
    ck_assert_ptr_nonnull(strstr(out, "spin/f-024.png\n"));
    ck_assert_int_eq(run_in("list", "--list -f 3-5 %s/spin.json", scenes), 0);
    tp_slurp(at("list/stdout.txt"), out, sizeof out);
    ck_assert_str_eq(out, "spin/f-003.png\nspin/f-004.png\nspin/f-005.png\n");
}
END_TEST

START_TEST(shards_partition_the_frame_list)
{
    char all[8192], part[8192], joined[8192] = "";
    int k;
    ck_assert_int_eq(run_in("shard", "--list %s/spin.json", scenes), 0);
    tp_slurp(at("shard/stdout.txt"), all, sizeof all);
    for (k = 1; k <= 5; k++) {
        ck_assert_int_eq(run_in("shard", "--list --shard %d/5 %s/spin.json", k, scenes), 0);
        tp_slurp(at("shard/stdout.txt"), part, sizeof part);
        /* 24 frames in 5 near-equal shares: 5 5 5 5 4 */
        ck_assert_int_eq(count_lines(part), k < 5 ? 5 : 4);
        strcat(joined, part);
    }
    /* Every frame exactly once: sorted, the shares are the whole list. */
    {
        FILE *f = fopen(at("shard/joined.txt"), "w");
        fputs(joined, f);
        fclose(f);
        f = fopen(at("shard/all.txt"), "w");
        fputs(all, f);
        fclose(f);
    }
    ck_assert_int_eq(sh("sort shard/joined.txt > shard/a && sort shard/all.txt > shard/b && "
                        "cmp -s shard/a shard/b"), 0);
}
END_TEST

/* Renders spin.json with options in tmp/NAME, and the sha256 of every
 * frame into tmp/NAME.sums. */
static void render_and_hash(const char *name, const char *options)
{
    ck_assert_int_eq(run_in(name, "%s %s/spin.json", options, scenes), 0);
    ck_assert_int_eq(sh("cd %s && sha256sum spin/*.png > ../%s.sums", name, name), 0);
}

START_TEST(threads_and_shards_write_identical_bytes)
{
    char a[8192], b[8192];
    const char *runs[] = {"j2", "j8", "shards"};
    int k, i;
    render_and_hash("j1", "-j1");
    render_and_hash("j2", "-j2");
    render_and_hash("j8", "-j8");
    for (k = 1; k <= 3; k++)
        ck_assert_int_eq(run_in("shards", "-j2 --shard %d/3 %s/spin.json", k, scenes), 0);
    ck_assert_int_eq(sh("cd shards && sha256sum spin/*.png > ../shards.sums"), 0);
    tp_slurp(at("j1.sums"), a, sizeof a);
    ck_assert_int_eq(count_lines(a), 24);
    for (i = 0; i < 3; i++) {
        tp_slurp(at("%s.sums", runs[i]), b, sizeof b);
        ck_assert_msg(strcmp(a, b) == 0, "%s differs from -j1", runs[i]);
    }
    /* and the frames differ from each other: it does turn */
    ck_assert(strncmp(a, a + strcspn(a, "\n") + 1, 64) != 0);
}
END_TEST

/* A frame alone on eight threads is made whole and deflated in pieces on
 * them; frames side by side on one thread each go to the file band by
 * band: the same bytes (at 800x600, a dozen pieces). */
START_TEST(one_frame_on_many_threads_writes_the_bytes_of_a_streamed_one)
{
    char a[8192], b[8192];
    ck_assert_int_eq(run_in("alone", "-j8 -s 800x600 -f 7 %s/spin.json", scenes), 0);
    ck_assert_int_eq(sh("cd alone && sha256sum spin/*.png > ../alone.sums"), 0);
    ck_assert_int_eq(run_in("side", "-j2 -s 800x600 -f 6-7 %s/spin.json", scenes), 0);
    ck_assert_int_eq(sh("cd side && sha256sum spin/f-007.png > ../side.sums"), 0);
    tp_slurp(at("alone.sums"), a, sizeof a);
    tp_slurp(at("side.sums"), b, sizeof b);
    ck_assert_int_eq(count_lines(a), 1);
    ck_assert_str_eq(a, b);
}
END_TEST

START_TEST(resume_skips_frames_that_exist)
{
    char out[64];
    FILE *f;
    ck_assert_int_eq(sh("mkdir -p resume/spin && echo marker > resume/spin/f-002.png"), 0);
    ck_assert_int_eq(run_in("resume", "--resume -f 1-3 %s/spin.json", scenes), 0);
    tp_slurp(at("resume/spin/f-002.png"), out, sizeof out);
    ck_assert_str_eq(out, "marker\n");
    f = fopen(at("resume/spin/f-003.png"), "rb");
    ck_assert_ptr_nonnull(f);
    fclose(f);
}
END_TEST

START_TEST(a_bad_output_stops_the_run_before_any_frame)
{
    /* Frame 2's output is a directory: every output is checked first, so
     * the run exits 2 naming the job and that output, and renders nothing
     * (a frame that fails while rendering does not stop the others: the
     * api suite's run_goes_on_after_a_failed_frame). */
    ck_assert_int_eq(sh("mkdir -p fail/spin && mkdir fail/spin/f-002.png"), 0);
    ck_assert_int_eq(run_in("fail", "-j1 -f 1-3 %s/spin.json", scenes), 2);
    ck_assert_ptr_nonnull(strstr(err, "spin.json: error: job 1: output 'spin/f-002.png': "));
    ck_assert_int_ne(sh("test -e fail/spin/f-001.png || test -e fail/spin/f-003.png"), 0);
}
END_TEST

START_TEST(a_missing_mesh_is_reported_once_for_all_its_frames)
{
    /* 24 frames need the missing mesh: one message names it, at the key
     * that named it, and one line counts the frames it cost. */
    ck_assert_int_eq(tp_write(at("once24/s.json"),
                              "{\"objects\": [{\"mesh\": {\"file\": \"gone.obj\"}}], "
                              "\"jobs\": [{\"output\": \"f-##.png\", \"frames\": 24}]}"), 0);
    ck_assert_int_eq(run_in("once24", "-j2 s.json"), 1);
    ck_assert_int_eq(tp_count(err, "gone.obj"), 1);
    ck_assert_ptr_nonnull(strstr(err, "s.json:1:32: error: cannot read mesh file 'gone.obj'"));
    ck_assert_ptr_nonnull(strstr(err, "scanlit: 24 frames not rendered because of the error at s.json:1:32\n"));
    ck_assert_int_eq(sh("test ! -e once24/f-01.png"), 0);
}
END_TEST

START_TEST(files_loaded_side_by_side_fail_as_one_at_a_time)
{
    /* Two mesh files and two textures, one of each missing: on -j2 the
     * four load side by side, and the messages are those of -j1, each
     * once, at the key that named it; what loads is used. */
    static const uint8_t rgb[4 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    static const char scene[] =
        "{\"materials\": {\"m\": {\"texture\": \"t.png\"}, \"n\": {\"texture\": \"gone.png\"}},\n"
        " \"meshes\": {\"a\": {\"file\": \"a.obj\"}, \"b\": {\"file\": \"gone.obj\"}},\n"
        " \"objects\": [{\"mesh\": \"a\", \"material\": \"m\"}, {\"mesh\": \"a\", \"material\": \"n\"},\n"
        "             {\"mesh\": \"b\"}],\n"
        " \"jobs\": [{\"output\": \"f.png\", \"render\": {\"width\": 32, \"height\": 24}}]}\n";
    char one[sizeof err];
    ck_assert_int_eq(tp_write(at("ahead/a.obj"), "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvt 0 0\nvt 1 0\n"
                                                 "vt 0 1\nf 1/1 2/2 3/3\n"), 0);
    ck_assert_int_eq(tp_write_rgb8(at("ahead/t.png"), 2, 2, rgb), 0);
    ck_assert_int_eq(tp_write(at("ahead/s.json"), scene), 0);
    ck_assert_int_eq(run_in("ahead", "-j1 --check s.json"), 2);
    snprintf(one, sizeof one, "%s", err);
    ck_assert_int_eq(tp_count(one, "gone.png"), 1);
    ck_assert_int_eq(tp_count(one, "gone.obj"), 1);
    ck_assert_ptr_nonnull(strstr(one, "s.json:1:60: error: texture 'gone.png': cannot read"));
    ck_assert_ptr_nonnull(strstr(one, "s.json:2:51: error: cannot read mesh file 'gone.obj'"));
    ck_assert_int_eq(run_in("ahead", "-j2 --check s.json"), 2);
    ck_assert_str_eq(err, one);
    /* the job needs the missing files: it fails as on one thread */
    ck_assert_int_eq(run_in("ahead", "-j1 s.json"), 1);
    snprintf(one, sizeof one, "%s", err);
    ck_assert_int_eq(run_in("ahead", "-j2 s.json"), 1);
    ck_assert_str_eq(err, one);
}
END_TEST

START_TEST(an_unreadable_mesh_fails_only_the_jobs_that_need_it)
{
    /* The job list's second job renders a scene whose mesh file is
     * missing: its frame fails, the three others are written. The error
     * is printed once, at load; the frame is counted against it. */
    ck_assert_int_eq(run_in("list2", "-j2 %s/joblist.json", scenes), 1);
    ck_assert_ptr_nonnull(strstr(err, "scanlit: 1 frame not rendered because of the error at "));
    ck_assert_int_eq(tp_count(err, "cannot read mesh file"), 1);
    ck_assert_ptr_null(strstr(err, "job 1 frame"));
    ck_assert_int_eq(sh("cd list2/list && test -s spin-1.png && test -s spin-2.png && "
                        "test -s big.png && test ! -e broken.png"), 0);
    /* --check finds it, and that is an invalid run */
    ck_assert_int_eq(run_in("list2", "--check %s/joblist.json", scenes), 2);
    ck_assert_ptr_nonnull(strstr(err, "broken.json:3:31: error: cannot read mesh file"));
}
END_TEST

/* The number of images in dir: its entries but the hidden ones, which
 * the temporary files are. */
static int images_in(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d) return 0;
    while ((e = readdir(d))) n += e->d_name[0] != '.';
    closedir(d);
    return n;
}

/* Every image in dir/slow (the hidden temporary files aside) is a whole
 * PNG, and some frames were written, not all. */
static void assert_whole_images(const char *dir)
{
    char slow[700];
    DIR *d;
    struct dirent *e;
    int n = 0;
    snprintf(slow, sizeof slow, "%s/slow", dir);
    d = opendir(slow);
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d))) {
        char path[1024];
        tp_image im;
        if (e->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "%s/%s", slow, e->d_name);
        ck_assert_msg(tp_read(path, &im) == 0, "%s is not a whole PNG", path);
        tp_free(&im);
        n++;
    }
    closedir(d);
    ck_assert_int_gt(n, 0);
    ck_assert_int_lt(n, 400);
}

/* Starts scanlit on the slow scene in tmp/NAME, sends sig once the first
 * frame is written (however long that takes with this build on this
 * machine), and returns the pid with its wait status in *st. */
static pid_t interrupt_slow(const char *name, int sig, int *st)
{
    char dir[600], slow[700], scene[1200];
    pid_t pid;
    struct timespec pause = {0, 10000000};
    snprintf(dir, sizeof dir, "%s/%s", tmp, name);
    snprintf(slow, sizeof slow, "%s/slow", dir);
    snprintf(scene, sizeof scene, "%s/slow.json", scenes);
    mkdir(dir, 0777);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        if (chdir(dir) != 0) _exit(99);
        if (!freopen("/dev/null", "w", stderr)) _exit(97);
        execl(bin, bin, "-j2", scene, (char *)NULL);
        _exit(98);
    }
    while (images_in(slow) == 0) {
        ck_assert_int_eq(waitpid(pid, st, WNOHANG), 0);
        nanosleep(&pause, NULL);
    }
    kill(pid, sig);
    ck_assert_int_eq(waitpid(pid, st, 0), pid);
    return pid;
}

/* Interrupts the slow scene with sig and checks the exit status, that
 * only complete images are left and no temporary file. */
static void interrupt_with(int sig, int want)
{
    char name[32];
    int st;
    snprintf(name, sizeof name, "sig%d", sig);
    interrupt_slow(name, sig, &st);
    ck_assert(WIFEXITED(st));
    ck_assert_int_eq(WEXITSTATUS(st), want);
    ck_assert_int_eq(sh("test -z \"$(find %s -name '.*' -type f)\"", name), 0);
    assert_whole_images(at("%s", name));
}

/* SIGKILL cannot be caught: what is left is whole images and, at most,
 * the killed run's temporary files, which a later run in the directory
 * removes (one is made in case the kill came between two writes). */
START_TEST(sigkill_leaves_whole_images_and_temporaries_the_next_run_removes)
{
    char slow[700], left[800], *tmpl, *mark;
    pid_t pid;
    int st, fd;
    pid = interrupt_slow("sigkill", SIGKILL, &st);
    ck_assert(WIFSIGNALED(st));
    ck_assert_int_eq(WTERMSIG(st), SIGKILL);
    assert_whole_images(at("sigkill"));
    /* each hidden file is the killed run's temporary: ".NAME.tmp-HOST-PID-" */
    tmpl = img_temp_name("", 0, "", (long)pid);
    ck_assert_ptr_nonnull(tmpl);
    mark = tmpl + 1;
    mark[strlen(mark) - 6] = '\0';
    ck_assert_int_eq(sh("test -z \"$(find sigkill/slow -name '.*' ! -name '.f-*.png%s*')\"", mark),
                     0);
    mem_free(tmpl);
    snprintf(slow, sizeof slow, "%s/", at("sigkill/slow"));
    tmpl = img_temp_name(slow, strlen(slow), "f-400.png", (long)pid);
    ck_assert_ptr_nonnull(tmpl);
    snprintf(left, sizeof left, "%s", tmpl);
    mem_free(tmpl);
    fd = mkstemp(left);
    ck_assert_int_ge(fd, 0);
    close(fd);
    ck_assert_int_eq(run_in("sigkill", "-q --resume -f 1 %s/slow.json", scenes), 0);
    ck_assert_int_eq(sh("test -z \"$(find sigkill -name '.*' -type f)\""), 0);
    assert_whole_images(at("sigkill"));
}
END_TEST

START_TEST(sigint_stops_the_run_with_130_leaving_no_partial_file)
{
    interrupt_with(SIGINT, 130);
}
END_TEST

START_TEST(sigterm_stops_the_run_with_143_leaving_no_partial_file)
{
    interrupt_with(SIGTERM, 143);
}
END_TEST

START_TEST(xargs_runs_the_shards_in_parallel)
{
    /* The manual's recipe: one process per shard, two at a time. */
    char sums[8192], ref[8192];
    render_and_hash("xref", "-j1");
    ck_assert_int_eq(sh("mkdir -p xargs && cd xargs && "
                        "seq 1 4 | xargs -P 2 -I K %s -q -j1 --shard K/4 %s/spin.json && "
                        "sha256sum spin/*.png > ../xargs.sums", bin, scenes), 0);
    tp_slurp(at("xargs.sums"), sums, sizeof sums);
    tp_slurp(at("xref.sums"), ref, sizeof ref);
    ck_assert_int_eq(count_lines(sums), 24);
    ck_assert_str_eq(sums, ref);
}
END_TEST

/* Seconds a test may take: each test runs $BUILD/scanlit many times. */
#define TIMEOUT 120

int main(void)
{
    Suite *s = suite_create("batch");
    char cmd[1200];
    if (!getcwd(root, sizeof root)) return 1;
    snprintf(bin, sizeof bin, "%s/%s/scanlit", root, ts_build());
    snprintf(scenes, sizeof scenes, "%s/tests/scenes", root);
    ts_dir("tmp/batch", tmp, sizeof tmp);
    snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", tmp, tmp);
    if (system(cmd) != 0) return 1;
    ts_add(s, "list", list_prints_every_output_of_the_job, TIMEOUT);
    ts_add(s, "shards", shards_partition_the_frame_list, TIMEOUT);
    ts_add(s, "identical_bytes",
           threads_and_shards_write_identical_bytes, TIMEOUT);
    ts_add(s, "one_frame_on_many_threads_writes_the_bytes_of_a_streamed_one",
           one_frame_on_many_threads_writes_the_bytes_of_a_streamed_one, TIMEOUT);
    ts_add(s, "resume", resume_skips_frames_that_exist, TIMEOUT);
    ts_add(s, "bad_output", a_bad_output_stops_the_run_before_any_frame, TIMEOUT);
    ts_add(s, "missing_mesh_once", a_missing_mesh_is_reported_once_for_all_its_frames,
           TIMEOUT);
    ts_add(s, "unreadable_mesh",
           an_unreadable_mesh_fails_only_the_jobs_that_need_it, TIMEOUT);
    ts_add(s, "sigint",
           sigint_stops_the_run_with_130_leaving_no_partial_file, TIMEOUT);
    ts_add(s, "sigterm",
           sigterm_stops_the_run_with_143_leaving_no_partial_file, TIMEOUT);
    ts_add(s, "sigkill",
           sigkill_leaves_whole_images_and_temporaries_the_next_run_removes, TIMEOUT);
    ts_add(s, "xargs", xargs_runs_the_shards_in_parallel, TIMEOUT);
    ts_add(s, "files_loaded_side_by_side_fail_as_one_at_a_time",
           files_loaded_side_by_side_fail_as_one_at_a_time, TIMEOUT);
    return ts_run(s);
}
