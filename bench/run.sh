#!/bin/sh
# make bench: figures in two parts; asserts nothing.
#   shared: loading speed and frame times on the shared workloads
#           (../shared/bench W1-W3, ../shared/models); skipped with a
#           message when ../shared/bench is missing.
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
#              meshes (default /tmp/scanlit-bench)
#   RUNS=n     runs per figure, the median is printed (default 3)
#   JOBS=n     render threads (default 2)
set -eu
BUILD=${BUILD:-build}
case $BUILD in /*) ;; *) BUILD=$(pwd)/$BUILD ;; esac
SHARED=${SHARED:-../shared}
WORK=${WORK:-/tmp/scanlit-bench}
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

# Prints the median wall-clock milliseconds of RUNS runs of scanlit ARGS.
median_ms() {
    for _ in $(seq "$RUNS"); do
        s=$(date +%s%N)
        "$SCANLIT" -q "$@" >/dev/null
        e=$(date +%s%N)
        echo $(( (e - s) / 1000000 ))
    done | median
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

# Prints the median wall-clock milliseconds of RUNS whole runs of glref
# ARGS (llvmpipe, 2 threads), start to PNG written, as a user runs it.
glref_ms() {
    g=$1
    shift
    for _ in $(seq "$RUNS"); do
        s=$(date +%s%N)
        GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=2 "$g" -q "$@" >/dev/null 2>&1
        e=$(date +%s%N)
        echo $(( (e - s) / 1000000 ))
    done | median
}

# W4, 25 textured cows on a textured floor, scanlit beside glref.
bench_w4() {
    g=$(build_glref)
    s=$(median_ms -j "$JOBS" -o out/w4.png w4_textured.json)
    if [ -z "$g" ]; then
        printf '%-28s %10s   (glref: not built, needs libosmesa6-dev)\n' "W4 textured" "$s"
        return 0
    fi
    r=$(glref_ms "$g" -o out/w4_gl.png w4_textured.json)
    printf '%-28s %10s   glref %s ms, ratio %s\n' "W4 textured" "$s" "$r" \
        "$(awk -v a="$s" -v b="$r" 'BEGIN {printf "%.2f", a / b}')"
}

# A subshell, so that its cd does not reach the job-scaling part.
bench_shared() (
    if [ ! -d "$SHARED/bench" ]; then
        echo "bench: shared workloads skipped: $SHARED/bench not found"
        exit 0
    fi
    mkdir -p "$WORK/out"
    cp "$SHARED"/bench/*.json "$WORK"/
    python3 "$SHARED/bench/gen.py" --data "$WORK/data" --models "$SHARED/models" >/dev/null

    echo "== mesh loading (bench_load: best and median of $RUNS)"
    for f in "$SHARED/models/nefertiti.obj" "$WORK/data/terrain_708.obj" "$SHARED/models/igea.ply"; do
        "$LOAD" "$f" "$RUNS"
    done

    cd "$WORK"
    echo "== frames (wall clock per frame including loading, median of $RUNS, -j $JOBS)"
    printf '%-28s %10s\n' workload ms/frame
    printf '%-28s %10s\n' "W1 spheres gouraud" "$(median_ms -j "$JOBS" --shading gouraud -o out/w1g.png w1_spheres.json)"
    printf '%-28s %10s\n' "W1 spheres phong" "$(median_ms -j "$JOBS" --shading phong -o out/w1p.png w1_spheres.json)"
    printf '%-28s %10s\n' "W2 terrain" "$(median_ms -j "$JOBS" -o out/w2.png w2_terrain.json)"
    t=$(median_ms -j "$JOBS" -f 1-24 -o 'out/w3/bunny-####.png' w3_bunny.json)
    printf '%-28s %10s\n' "W3 bunny turntable (24)" "$((t / 24))"
    bench_w4
    echo "== one frame's figures"
    "$SCANLIT" -q -j "$JOBS" --stats -o out/w2.png w2_terrain.json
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
