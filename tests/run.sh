#!/bin/sh
# Runs each Check suite given, then prints one summary line: "N passed,
# N failed, N skipped". Skipped checks are those a suite did not run and
# reported on a line "skipped: NAME, N checks: WHY" (ts_skip); a suite
# that ends without Check's summary counts as one failure. Exits non-zero
# when any suite failed.
passed=0; failed=0; skipped=0; status=0
# add CHECKS FAILURES ERRORS: the numbers of one suite's summary line
add() { passed=$((passed + $1 - $2 - $3)); failed=$((failed + $2 + $3)); }
for t in "$@"; do
    out=$("$t" 2>&1); rc=$?
    printf '%s\n' "$out"
    counts=$(printf '%s\n' "$out" | sed -n \
        's/^[0-9]*%: Checks: \([0-9]*\), Failures: \([0-9]*\), Errors: \([0-9]*\).*/\1 \2 \3/p' |
        tail -n 1)
    if [ -n "$counts" ]; then add $counts; else failed=$((failed + 1)); fi
    for n in $(printf '%s\n' "$out" | sed -n 's/^skipped: [^,]*, \([0-9]*\) checks\{0,1\}: .*/\1/p'); do
        skipped=$((skipped + n))
    done
    [ $rc -eq 0 ] || status=1
done
echo "$passed passed, $failed failed, $skipped skipped"
exit $status
