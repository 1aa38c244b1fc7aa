#!/usr/bin/env bash
# Meta-check: every tool answers --help (Usage on stdout, exit 0) and --version,
# rejects an unknown option with exit 2, and has at least one golden case.
set -uo pipefail
bin=$1
repo=$(cd "$(dirname "$0")/.." && pwd)
passed=0 failed=0
fail() { echo "FAIL meta: $*" >&2; failed=$((failed + 1)); }
for src in "$repo"/tools/*.cpp; do
    t=$(basename "$src" .cpp)
    exe="$bin/$t"
    out=$("$exe" --help 2>/dev/null); rc=$?
    if [ $rc = 0 ] && [ "${out#Usage: $t }" != "$out" ]; then passed=$((passed + 1)); else fail "$t --help (exit $rc)"; fi
    out=$("$exe" --version 2>/dev/null); rc=$?
    if [ $rc = 0 ] && [ "${out#$t }" != "$out" ]; then passed=$((passed + 1)); else fail "$t --version (exit $rc)"; fi
    err=$("$exe" --no-such-option </dev/null 2>&1 >/dev/null); rc=$?
    if [ $rc = 2 ] && grep -q "Try '$t --help'" <<<"$err"; then passed=$((passed + 1)); else fail "$t --no-such-option (exit $rc)"; fi
    if grep -lq -- "$t" "$repo"/tests/golden/*/cmd 2>/dev/null; then passed=$((passed + 1)); else fail "$t has no golden case under tests/golden"; fi
done
# The library's dependency direction (DESIGN section 2): core <- io <- dem, core <- io <- strain <- scaling.
declare -A allowed=([core]="core" [io]="core io" [dem]="core io dem" [strain]="core io strain"
                    [scaling]="core io strain scaling")
for dir in "$repo"/lib/*/; do
    room=$(basename "$dir")
    for used in $(grep -ho '^#include "[a-z_]*/' "$dir"*.[ch]pp | sed 's/#include "//; s/\///' | sort -u); do
        if [[ " ${allowed[$room]:-} " == *" $used "* ]]; then passed=$((passed + 1)); else fail "lib/$room includes lib/$used"; fi
    done
done
if grep -q '#include "\(tools\|tests\)/' "$repo"/lib/*/*.[ch]pp; then fail "lib/ includes tools/ or tests/"; fi
echo "meta: $passed passed, $failed failed"
[ $failed = 0 ] && [ $passed -gt 0 ]
