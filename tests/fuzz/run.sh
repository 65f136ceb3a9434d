#!/bin/sh
# Runs each libFuzzer target named for FUZZ_SECONDS (default 60): new
# inputs go to BUILD/fuzz/corpus/TARGET, read after the seeds that the
# target's line below names, with its dictionary; a crash, leak or hang
# is left as BUILD/fuzz/TARGET-crash-* and fails the run. Each target's
# log is BUILD/fuzz/TARGET.log; its closing figures are printed.
# Extra libFuzzer flags come from FUZZ_FLAGS. Run from the project root.
# Usage: run.sh BUILD TARGET...
set -u
build=$1; shift
seconds=${FUZZ_SECONDS:-60}
status=0
for t in "$@"; do
    case $t in
    scene|render) seeds="tests/fuzz/scene scenes tests/scenes tests/bad tests/bad/parts"
                  dict=$build/fuzz/scene.dict ;;
    obj)          seeds="tests/fuzz/obj tests/data tests/scenes"; dict=tests/fuzz/obj.dict ;;
    ply)          seeds="tests/fuzz/ply tests/data"; dict=tests/fuzz/ply.dict ;;
    png)          seeds="tests/fuzz/png scenes/textures"; dict=tests/fuzz/png.dict ;;
    exr)          seeds="tests/fuzz/exr"; dict=tests/fuzz/exr.dict ;;
    *)            echo "run.sh: unknown target $t" >&2; exit 2 ;;
    esac
    corpus=$build/fuzz/corpus/$t
    log=$build/fuzz/$t.log
    mkdir -p "$corpus"
    echo "  fuzz $t for ${seconds}s (log $log)"
    # An input taking 25 s is a hang: the slowest take milliseconds, but a
    # loaded machine can stall one for seconds.
    # A texture header may ask for the largest texture lim.h allows,
    # 16384 x 16384 texels and their mip levels (4.3 GB), before its data
    # is found missing: such an allocation is no finding as long as the
    # memory a run touches stays under the RSS limit.
    # shellcheck disable=SC2086 # the seed list and FUZZ_FLAGS split on purpose
    if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=25 \
            -rss_limit_mb=2048 -malloc_limit_mb=5000 -print_final_stats=1 -dict="$dict" \
            -artifact_prefix="$build/fuzz/$t-" ${FUZZ_FLAGS:-} \
            "$corpus" $seeds > "$log" 2>&1; then
        tail -n 60 "$log"
        echo "fuzz $t: FAILED (input above, in $build/fuzz/$t-*)"
        status=1
    fi
    grep -E '^(#[0-9]+[[:space:]]+DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$log" |
        sed "s/^/    $t: /"
done
exit $status
