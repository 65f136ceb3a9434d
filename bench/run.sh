#!/bin/sh
# make bench: figures in two parts; asserts nothing.
#   shared: the speed workloads of ../shared/bench (W1g, W1p, W2, W4, W1s,
#           W3; their meshes and textures generated into WORK): per
#           workload the whole process's wall time, ms per frame, Mtri/s,
#           Mpix/s and peak memory, the time split into phases (load;
#           per frame, summed: evaluate, vertices, faces, edge table,
#           fill, write), and when ../shared/tools/glref builds (Debian's
#           libosmesa6-dev) the same for glref, run alternating with
#           scanlit, the ratios scanlit / glref, and how far the two
#           images of a frame differ (../shared/tools/imgcmp); skipped
#           with a message when ../shared/bench is missing.
#   jobs:   job scaling: a scene of one inline 90,000-quad mesh (about 6 MB)
#           with 1 job and with 40 jobs that each set only render.samples
#           (to 1, as the one job, so each draws the same frame; and once
#           more cycling 1..4, for the cost of supersampling),
#           generated into $BUILD/bench/jobs; wall time and peak RSS of
#           --check and of rendering, beside the targets the loader is to
#           meet (printed as ok or over, never failing the bench).
# Variables (make bench passes those given on its command line):
#   BENCH=part shared, jobs or all (default): `make bench BENCH=jobs` runs
#              the job-scaling part alone
#   WORK=dir   writable copy of the shared workloads and their generated
#              inputs (default $BUILD/bench/shared)
#   RUNS=n     runs per figure, the median is printed (default 3)
#   JOBS=n     render threads, and glref's llvmpipe threads (default 2)
set -eu
BUILD=${BUILD:-build}
case $BUILD in /*) ;; *) BUILD=$(pwd)/$BUILD ;; esac
SHARED=${SHARED:-../shared}
WORK=${WORK:-$BUILD/bench/shared}
RUNS=${RUNS:-3}
JOBS=${JOBS:-2}
BENCH=${BENCH:-all}
SCANLIT=$BUILD/scanlit
LOAD=$BUILD/bench_load
GEN=$BUILD/bench_gen_jobs
PEAK=$BUILD/bench_peak

# Prints the median of the numbers on standard input, one a line.
median() {
    sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
}

# Builds ../shared's OpenGL reference renderer into $WORK/glref when its
# libraries are there (Debian's libosmesa6-dev), and prints its path;
# nothing when it cannot be built.
build_glref() {
    pkg-config --exists osmesa 2>/dev/null || return 0
    mkdir -p "$WORK/glref"
    cp -r "$SHARED/tools/glref/Makefile" "$SHARED/tools/glref/src" "$WORK/glref/"
    make -s -C "$WORK/glref" glref >/dev/null 2>&1 && echo "$WORK/glref/glref"
}

# Builds ../shared's image comparer into $WORK/imgcmp (libpng-dev) and
# prints its path; nothing when it cannot be built.
build_imgcmp() {
    mkdir -p "$WORK/imgcmp"
    cp "$SHARED/tools/imgcmp/Makefile" "$SHARED/tools/imgcmp/imgcmp.c" "$WORK/imgcmp/"
    make -s -C "$WORK/imgcmp" imgcmp >/dev/null 2>&1 && echo "$WORK/imgcmp/imgcmp"
}

# Prints how far scanlit's image A is from glref's image B (imgcmp's mean
# and largest difference in 8-bit levels), when both and imgcmp are there.
agreement() {
    [ -n "$IMGCMP" ] && [ -f "$1" ] && [ -f "$2" ] || return 0
    "$IMGCMP" "$1" "$2" | sed 's/^/     against glref (imgcmp, 8-bit levels): /'
}

# Runs one workload: RUNS whole processes of scanlit and, when glref was
# built, of glref, alternating, each under bench_peak (start to last PNG
# written), and prints its row: medians of wall time and peak memory,
# ms per frame, Mtri/s and Mpix/s (submitted triangles and output pixels
# over the whole wall time), scanlit/glref ratios; then the phase line of
# the last scanlit run (--stats: each frame's phases summed over frames;
# fill is summed over band threads) and load, the median --check time.
#   workload NAME FRAMES TRIANGLES PIXELS "SCANLIT ARGS" "GLREF ARGS" SL_IMAGE GL_IMAGE
# (the two images compared: scanlit's and glref's of one frame).
workload() {
    name=$1 frames=$2 tris=$3 pix=$4 sargs=$5 gargs=$6 simg=$7 gimg=$8
    : > "$name.sl" ; : > "$name.gl" ; : > "$name.load"
    for _ in $(seq "$RUNS"); do
        # shellcheck disable=SC2086
        "$PEAK" "$SCANLIT" -q --stats -j "$JOBS" $sargs >> "$name.sl" 2> "$name.stats" ||
            { echo "bench: scanlit $sargs failed" >&2; exit 1; }
        if [ -n "$GLREF" ]; then
            # shellcheck disable=SC2086
            GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=$JOBS "$PEAK" "$GLREF" -q $gargs \
                >> "$name.gl" 2>/dev/null || { echo "bench: glref $gargs failed" >&2; exit 1; }
        fi
        # shellcheck disable=SC2086
        "$PEAK" "$SCANLIT" -q --check $sargs >> "$name.load" 2>/dev/null
    done
    sl_t=$(cut -d' ' -f1 "$name.sl" | median); sl_m=$(cut -d' ' -f2 "$name.sl" | median)
    load=$(cut -d' ' -f1 "$name.load" | median)
    gl_t=-; gl_m=-
    if [ -n "$GLREF" ]; then
        gl_t=$(cut -d' ' -f1 "$name.gl" | median); gl_m=$(cut -d' ' -f2 "$name.gl" | median)
    fi
    awk -v n="$name" -v f="$frames" -v tr="$tris" -v px="$pix" -v t="$sl_t" -v m="$sl_m" \
        -v gt="$gl_t" -v gm="$gl_m" '
    BEGIN {
        printf "%-4s %8.0f %8.1f %7.1f %7.1f %8.1f", n, t * 1000, t * 1000 / f,
               tr * f / t / 1e6, px * f / t / 1e6, m / 1024
        if (gt == "-") printf "   (no glref)\n"
        else printf " %8.0f %8.1f %6.2f %6.2f\n", gt * 1000, gm / 1024, t / gt, m / gm
    }'
    grep '^total:' "$name.stats" | sed 's/.*ms (/(/' |
        awk -v l="$load" '{printf "     phases ms: load %.0f, %s\n", l * 1000, substr($0, 2, length($0) - 2)}'
    agreement "$simg" "$gimg"
}

# The shared workloads W1g, W1p, W2, W4, W1s and W3 (../shared/bench),
# their meshes and textures generated into $WORK; skipped with a message
# when ../shared/bench is missing. A subshell, so that its cd does not
# reach the job-scaling part.
bench_shared() (
    if [ ! -d "$SHARED/bench" ]; then
        echo "bench: shared workloads skipped: $SHARED/bench not found"
        exit 0
    fi
    mkdir -p "$WORK/out/w1s" "$WORK/out/w3"
    cp "$SHARED"/bench/*.json "$WORK"/
    python3 "$SHARED/bench/gen.py" --data "$WORK/data" --models "$SHARED/models" >/dev/null
    GLREF=$(build_glref)
    IMGCMP=$(build_imgcmp)

    echo "== mesh loading (bench_load: best and median of $RUNS, on 1 and on $JOBS threads)"
    for f in "$SHARED/models/nefertiti.obj" "$WORK/data/terrain_708.obj" "$SHARED/models/igea.ply"; do
        "$LOAD" "$f" "$RUNS" -1 1
        [ "$JOBS" -eq 1 ] || "$LOAD" "$f" "$RUNS" -1 "$JOBS"
    done

    cd "$WORK"
    echo "== workloads (whole process, start to last PNG written; median of $RUNS, -j $JOBS;"
    if [ -n "$GLREF" ]; then
        echo "   glref: OpenGL on llvmpipe, LP_NUM_THREADS=$JOBS, run alternating with scanlit)"
    else
        echo "   glref not built: it needs Debian's libosmesa6-dev)"
    fi
    printf '%-4s %8s %8s %7s %7s %8s %8s %8s %6s %6s\n' W "wall ms" ms/frame Mtri/s Mpix/s \
        "peak MB" "glref ms" "glref MB" time× mem×
    workload W1g 1 253952 2073600 "--shading gouraud -o out/w1g.png w1_spheres.json" \
        "--shading gouraud -o out/w1g_gl.png w1_spheres.json" out/w1g.png out/w1g_gl.png
    workload W1p 1 253952 2073600 "--shading phong -o out/w1p.png w1_spheres.json" \
        "--shading phong -o out/w1p_gl.png w1_spheres.json" out/w1p.png out/w1p_gl.png
    workload W2 1 1002528 2073600 "-o out/w2.png w2_terrain.json" "-o out/w2_gl.png w2_terrain.json" \
        out/w2.png out/w2_gl.png
    workload W4 1 146401 2073600 "-o out/w4.png w4_textured.json" "-o out/w4_gl.png w4_textured.json" \
        out/w4.png out/w4_gl.png
    workload W1s 24 253952 2073600 "-o out/w1s/sl-####.png w1s_spin.json" \
        "--spin 24 -o out/w1s/gl-####.png w1s_spin.json" out/w1s/sl-0001.png out/w1s/gl-0001.png
    workload W3 120 69451 307200 "-o out/w3/sl-####.png w3_bunny.json" \
        "--turntable 120 -o out/w3/gl-####.png w3_bunny.json" out/w3/sl-0001.png out/w3/gl-0001.png
)

# Runs scanlit ARGS RUNS times under bench_peak and writes NAME.fig: the
# median seconds and the median peak RSS in kilobytes. A failing scanlit
# stops the bench: its figures would measure an error path.
measure() {
    name=$1
    shift
    : > "$name.runs"
    for _ in $(seq "$RUNS"); do
        "$PEAK" "$SCANLIT" "$@" >> "$name.runs" ||
            { echo "bench: scanlit $* failed (exit $?)" >&2; exit 1; }
    done
    echo "$(cut -d' ' -f1 "$name.runs" | median) $(cut -d' ' -f2 "$name.runs" | median)" > "$name.fig"
}

# Prints the table from the .fig files and the scenes' sizes. Targets:
# 40 jobs within 1.3 times 1 job in time and peak, for --check and for
# rendering; the 1-job --check peak within 15 times the file size.
report_jobs() {
    awk -v size1="$(wc -c < jobs1.json)" -v size40="$(wc -c < jobs40.json)" \
        -v size40s="$(wc -c < jobs40s.json)" \
        -v runs="$RUNS" -v threads="$JOBS" '
    function fig(name,   line, f) {
        getline line < (name ".fig")
        split(line, f, " ")
        t[name] = f[1]; mb[name] = f[2] * 1024 / 1e6
    }
    function mark(x, limit) { return x <= limit ? "ok" : "over" }
    function row(label, name, size) {
        printf "%-20s %8.2f %8.2f %9.1f\n", label, size / 1e6, t[name], mb[name]
    }
    function ratio(label, a, b,   rt, rm) {
        rt = t[b] / t[a]; rm = mb[b] / mb[a]
        printf "%-20s %8.2f  <= 1.3 %-4s %8.2f  <= 1.3 %s\n", label,
               rt, mark(rt, 1.3), rm, mark(rm, 1.3)
    }
    BEGIN {
        fig("check1"); fig("check40"); fig("render1"); fig("render40"); fig("render40s")
        printf "== job scaling (one inline mesh of 90,000 quads; median of %d runs; render -j %d)\n", runs, threads
        printf "%-20s %8s %8s %9s\n", "case", "file MB", "time s", "peak MB"
        row("--check, 1 job", "check1", size1)
        row("--check, 40 jobs", "check40", size40)
        row("render, 1 job", "render1", size1)
        row("render, 40 jobs", "render40", size40)
        row("  samples 1..4", "render40s", size40s)
        printf "%-20s %8s  %-11s %8s  %s\n", "40 jobs / 1 job", "time", "target", "peak", "target"
        ratio("--check", "check1", "check40")
        ratio("render", "render1", "render40")
        printf "  (samples 1..4: %.2f times the time of 1 job, no target: supersampling is work)\n",
               t["render40s"] / t["render1"]
        r = mb["check1"] / (size1 / 1e6)
        printf "1-job --check peak / file size %.2f  <= 15 %s\n", r, mark(r, 15)
    }'
}

# A subshell, so that its cd does not reach the caller.
bench_jobs() (
    dir=$BUILD/bench/jobs
    rm -rf "$dir"
    mkdir -p "$dir"
    cd "$dir"
    "$GEN" 1 > jobs1.json
    "$GEN" 40 > jobs40.json
    "$GEN" 40 4 > jobs40s.json
    measure check1 --check jobs1.json
    measure check40 --check jobs40.json
    measure render1 -q -j "$JOBS" jobs1.json
    measure render40 -q -j "$JOBS" jobs40.json
    measure render40s -q -j "$JOBS" jobs40s.json
    report_jobs
)

case $BENCH in
    all) bench_shared; bench_jobs ;;
    shared) bench_shared ;;
    jobs) bench_jobs ;;
    *) echo "bench: BENCH must be all, shared or jobs, not '$BENCH'" >&2; exit 2 ;;
esac
