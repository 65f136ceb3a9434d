#!/bin/sh
# make lint: cppcheck, then clang-tidy (.clang-tidy) over every C file of
# the project, two at a time. Passes when neither reports anything that
# tests/lint/cppcheck.supp or tests/lint/clang-tidy.supp does not
# suppress. LINT_CFLAGS holds the include flags of the dependencies,
# LINT_CJSON those of cJSON alone (cppcheck reads its header for
# cJSON_ArrayForEach, and no other library's).
# Run from the project root.
set -u
files=$(ls src/*.c src/cli/*.c tests/*.c tests/support/*.c tests/fuzz/*.c bench/*.c \
        scenes/textures/*.c)
flags="-std=c99 -D_POSIX_C_SOURCE=200809L -Iinclude -Isrc -Itests/support ${LINT_CFLAGS:-}"
status=0

echo "  cppcheck"
# shellcheck disable=SC2086 # the flags and files split on purpose
cppcheck -q --std=c99 --enable=warning,style,performance,portability --error-exitcode=1 \
    --suppressions-list=tests/lint/cppcheck.supp -D_POSIX_C_SOURCE=200809L \
    -Iinclude -Isrc -Itests/support ${LINT_CJSON:-} $files ||
    status=1

echo "  clang-tidy"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# shellcheck disable=SC2086
printf '%s\n' $files | xargs -P 2 -I {} sh -c \
    'clang-tidy --quiet "$1" -- $2 > "$3/$(echo "$1" | tr / _).log" 2>/dev/null' \
    _ {} "$flags" "$out"
# Each finding once (a header's come from every file that includes it),
# its path relative to here, less those the suppressions name.
cat "$out"/*.log | sed "s|^$(pwd)/||" | awk '
    NR == FNR {
        if ($0 !~ /^#/ && NF >= 2) supp[$1 " " $2] = 1
        next
    }
    /: (warning|error): / {
        file = $0; sub(/:.*/, "", file)
        checks = $0; sub(/.*\[/, "", checks); sub(/\]$/, "", checks)
        n = split(checks, c, ",")
        keep = 1
        for (i = 1; i <= n; i++) if ((file " " c[i]) in supp) keep = 0
        if (keep && !($0 in seen)) { seen[$0] = 1; print; found = 1 }
    }
    END { exit found }
' tests/lint/clang-tidy.supp - || status=1
[ $status -eq 0 ] && echo "lint: nothing found"
exit $status
