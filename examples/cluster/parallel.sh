#!/bin/sh
# Renders the scenes given in SHARDS processes on this machine with GNU
# parallel (Debian's package parallel), each process rendering its own
# share of the frame list on one thread. The shares are disjoint and
# together the whole list, and the bytes do not depend on the split.
# --resume lets a stopped run pick up where it left off.
#
#     SHARDS=8 sh parallel.sh frames.json
#
# SCANLIT names the program (default: scanlit on PATH). The exit status
# is that of the share that failed worst, as parallel counts them.
set -eu
shards=${SHARDS:-4}
scanlit=${SCANLIT:-scanlit}
[ $# -gt 0 ] || { echo "usage: parallel.sh SCENE..." >&2; exit 2; }
seq 1 "$shards" |
    parallel -q -j "$shards" "$scanlit" -q -j1 --resume --shard "{}/$shards" "$@"
