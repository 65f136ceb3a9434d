/* The examples of examples/ that drive $BUILD/scanlit, run as their
 * comments say: the turntable's Makefile renders again only the frames
 * whose inputs changed; the cluster scripts split the frame list into
 * shares that together write the bytes one process writes. (embed.c and
 * offscreen.c are built against an installation: check_install.c.) */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "testpng.h"
#include "testsuite.h"

/* The project root, ROOT/$BUILD/scanlit, and $BUILD/tests/tmp/examples
 * (absolute), where each example runs on a copy of its directory. */
static char root[1024], bin[1536], tmp[1600];
static char out[16384];

/* The script that fmt and its values make, run in tmp (tp_sh); its
 * output in out. $SCANLIT, which the examples read, names the program. */
#define run(...) tp_sh(tmp, out, sizeof out, __VA_ARGS__)
#define RUN_OK(...) ck_assert_msg(run(__VA_ARGS__) == 0, "%s", out)

/* make without the make check runs in: its jobserver is not ours. */
#define MAKE "unset MAKEFLAGS MFLAGS MAKELEVEL; make --no-print-directory SCANLIT=\"$SCANLIT\""

START_TEST(turntable_make_renders_again_only_the_frames_whose_inputs_changed)
{
    RUN_OK("rm -rf turntable && cp -r '%s/examples/turntable' . && cd turntable &&"
           MAKE " -s -j2 && ls tetra/*.png ring/*.png | wc -l", root);
    ck_assert_str_eq(out, "8\n");
    /* Up to date now; then the mesh file changes: only tetra's frames. */
    RUN_OK("cd turntable && " MAKE " -q");
    RUN_OK("cd turntable && sleep 0.05 && echo '# changed' >> tetra.obj && " MAKE " > log.txt;"
           "grep -c 'scanlit -q -j1 -f [1-4] tetra.json$' log.txt; ! grep 'ring.json$' log.txt;"
           MAKE " -q");
    ck_assert_str_eq(out, "4\n");
    /* The scene of the other job changes: only its frames. */
    RUN_OK("cd turntable && sleep 0.05 && echo ' ' >> ring.json && " MAKE " > log.txt;"
           "grep -c 'scanlit -q -j1 -f [1-4] ring.json$' log.txt; ! grep 'tetra.json$' log.txt");
    ck_assert_str_eq(out, "4\n");
}
END_TEST

/* The sums of every frame of examples/cluster/frames.json rendered by one
 * process, in tmp/single.sums. */
static void render_single(void)
{
    RUN_OK("rm -rf single && mkdir single && cd single && \"$SCANLIT\" -q '%s/examples/cluster/frames.json'"
           " && sha256sum frames/*.png > ../single.sums && wc -l < ../single.sums", root);
    ck_assert_str_eq(out, "12\n");
}

START_TEST(cluster_parallel_script_renders_every_frame_once)
{
    render_single();
    RUN_OK("rm -rf par && mkdir par && cd par && cp '%s'/examples/cluster/* . &&"
           "SHARDS=3 sh parallel.sh frames.json && sha256sum frames/*.png | diff ../single.sums -",
           root);
}
END_TEST

/* sbatch is not here: the script is checked by bash and then run as the
 * tasks of a 3-task array would run it. */
START_TEST(cluster_slurm_script_is_bash_and_its_tasks_render_every_frame_once)
{
    render_single();
    RUN_OK("bash -n '%s/examples/cluster/slurm.sbatch' && grep -q '^#SBATCH --array=' "
           "'%s/examples/cluster/slurm.sbatch'", root, root);
    RUN_OK("rm -rf slurm && mkdir slurm && cd slurm && cp '%s'/examples/cluster/* . &&"
           "for k in 1 2 3; do SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=3 "
           "SLURM_CPUS_PER_TASK=2 bash slurm.sbatch frames.json; done &&"
           "sha256sum frames/*.png | diff ../single.sums -", root);
    ck_assert_int_ne(run("cd slurm && bash slurm.sbatch frames.json"), 0);
    ck_assert_ptr_nonnull(strstr(out, "run this with sbatch"));
}
END_TEST

/* Seconds a test may take: each renders a few dozen small frames. */
#define TIMEOUT 120

int main(void)
{
    Suite *s = suite_create("examples");
    char dir[512];
    if (!getcwd(root, sizeof root)) return 1;
    snprintf(bin, sizeof bin, "%s/%s/scanlit", root, ts_build());
    if (setenv("SCANLIT", bin, 1) != 0) return 1;
    snprintf(tmp, sizeof tmp, "%s/%s", root, ts_dir("tmp/examples", dir, sizeof dir));
    ts_add(s, "turntable", turntable_make_renders_again_only_the_frames_whose_inputs_changed,
           TIMEOUT);
    if (system("parallel --version 2>/dev/null | grep -q 'GNU parallel'") == 0)
        ts_add(s, "cluster_parallel", cluster_parallel_script_renders_every_frame_once, TIMEOUT);
    else
        ts_skip("cluster_parallel", 1, "GNU parallel is not installed (Debian: parallel)");
    ts_add(s, "cluster_slurm",
           cluster_slurm_script_is_bash_and_its_tasks_render_every_frame_once, TIMEOUT);
    return ts_run(s);
}
