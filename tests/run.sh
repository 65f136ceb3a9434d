#!/bin/sh
# Runs each Check suite given, then prints one summary line. Exits non-zero
# when any suite failed.
passed=0; failed=0; status=0
for t in "$@"; do
    out=$("$t" 2>&1); rc=$?
    printf '%s\n' "$out"
    line=$(printf '%s\n' "$out" | grep -E '^[0-9]+%: Checks: ' | tail -n 1)
    n=$(printf '%s' "$line" | sed -n 's/.*Checks: \([0-9]*\).*/\1/p')
    f=$(printf '%s' "$line" | sed -n 's/.*Failures: \([0-9]*\), Errors: \([0-9]*\).*/\1 \2/p')
    nf=$(( $(echo "$f" | cut -d' ' -f1) + $(echo "$f" | cut -d' ' -f2) ))
    passed=$((passed + ${n:-0} - nf)); failed=$((failed + nf))
    [ $rc -eq 0 ] || status=1
done
echo "$passed passed, $failed failed"
exit $status
