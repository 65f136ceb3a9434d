#!/bin/sh
# make bench: loading speed and frame times on the shared workloads
# (../shared/bench W1-W3, ../shared/models). Prints figures; asserts nothing.
#   WORK=dir  writable copy of the workloads and their generated meshes
#             (default /tmp/scanlit-bench)
#   RUNS=n    runs per figure, the median is printed (default 3)
set -eu
BUILD=${BUILD:-build}
SHARED=${SHARED:-../shared}
WORK=${WORK:-/tmp/scanlit-bench}
RUNS=${RUNS:-3}
SCANLIT=$(pwd)/$BUILD/scanlit
LOAD=$(pwd)/$BUILD/bench_load

if [ ! -d "$SHARED/bench" ]; then
    echo "bench: skipped: $SHARED/bench not found"
    exit 0
fi
mkdir -p "$WORK/out"
cp "$SHARED"/bench/*.json "$WORK"/
python3 "$SHARED/bench/gen.py" --data "$WORK/data" --models "$SHARED/models" >/dev/null

echo "== mesh loading (bench_load: best and median of $RUNS)"
for f in "$SHARED/models/nefertiti.obj" "$WORK/data/terrain_708.obj" "$SHARED/models/igea.ply"; do
    "$LOAD" "$f" "$RUNS"
done

# Prints the median wall-clock milliseconds of RUNS runs of scanlit ARGS.
median_ms() {
    for r in $(seq "$RUNS"); do
        s=$(date +%s%N)
        "$SCANLIT" -q "$@" >/dev/null
        e=$(date +%s%N)
        echo $(( (e - s) / 1000000 ))
    done | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
}

cd "$WORK"
echo "== frames (wall clock per frame including loading, median of $RUNS, -j ${JOBS:-2})"
printf '%-28s %10s\n' workload ms/frame
printf '%-28s %10s\n' "W1 spheres gouraud" "$(median_ms -j "${JOBS:-2}" --shading gouraud -o out/w1g.png w1_spheres.json)"
printf '%-28s %10s\n' "W1 spheres phong" "$(median_ms -j "${JOBS:-2}" --shading phong -o out/w1p.png w1_spheres.json)"
printf '%-28s %10s\n' "W2 terrain" "$(median_ms -j "${JOBS:-2}" -o out/w2.png w2_terrain.json)"
t=$(median_ms -j "${JOBS:-2}" -f 1-24 -o 'out/w3/bunny-####.png' w3_bunny.json)
printf '%-28s %10s\n' "W3 bunny turntable (24)" "$((t / 24))"
echo "== one frame's figures"
"$SCANLIT" -q -j "${JOBS:-2}" --stats -o out/w2.png w2_terrain.json
