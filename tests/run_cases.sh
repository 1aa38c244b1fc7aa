#!/usr/bin/env bash
# Runs data-driven test cases: one folder per case holding `cmd` (a bash snippet),
# `expected.out`, and optionally `expected.err`, `expected.rc` (default 0) and
# `tolerance` (relative, compared with numdiff; exact diff otherwise).
# Each case runs in a fresh temporary directory holding a copy of the case's other
# files and a `data` link to data_samples/, with the tools first on PATH. A case
# expected to fail must also leave that directory as it found it (no partial output).
#
#   tests/run_cases.sh [--update] BIN_DIR CASES_DIR
set -uo pipefail
update=0
if [ "${1:-}" = --update ]; then update=1; shift; fi
bin=$(cd "$1" && pwd) || { echo "run_cases: no such bin directory '$1'" >&2; exit 2; }
cases_dir=$(cd "$2" && pwd) || { echo "run_cases: no such case directory '$2'" >&2; exit 2; }
repo=$(cd "$(dirname "$0")/.." && pwd)
name=$(basename "$cases_dir")
passed=0 failed=0
failures=()
tmp_root=$(mktemp -d)
trap 'rm -rf "$tmp_root"' EXIT

for case in "$cases_dir"/*/; do
    case=${case%/}
    [ -f "$case/cmd" ] || continue
    id=$(basename "$case")
    work="$tmp_root/$id"
    mkdir -p "$work"
    for f in "$case"/*; do
        case $(basename "$f") in cmd|expected.*|tolerance) ;; *) cp -r "$f" "$work/" ;; esac
    done
    ln -s "$repo/data_samples" "$work/data"
    before=$(cd "$work" && find . -mindepth 1 | LC_ALL=C sort)
    (cd "$work" && PATH="$bin:$PATH" LC_ALL=C timeout 300 bash -o pipefail "$case/cmd" \
        >"$tmp_root/$id.out" 2>"$tmp_root/$id.err" </dev/null)
    rc=$?
    if [ $update = 1 ]; then
        cp "$tmp_root/$id.out" "$case/expected.out"
        if [ $rc != 0 ] || [ -f "$case/expected.err" ]; then cp "$tmp_root/$id.err" "$case/expected.err"; fi
        if [ $rc != 0 ]; then echo $rc > "$case/expected.rc"; else rm -f "$case/expected.rc"; fi
        echo "updated $id (exit $rc)"
        continue
    fi
    want_rc=$(cat "$case/expected.rc" 2>/dev/null || echo 0)
    why=""
    if [ "$rc" != "$want_rc" ]; then
        why="exit $rc, expected $want_rc"
    elif [ -f "$case/tolerance" ]; then
        tol=$(cat "$case/tolerance")
        if ! numdiff -q -r "$tol" -a 1e-300 "$case/expected.out" "$tmp_root/$id.out" >/dev/null 2>&1; then
            why="standard output differs beyond relative tolerance $tol"
        fi
    elif ! cmp -s "$case/expected.out" "$tmp_root/$id.out"; then
        why="standard output differs"
    fi
    if [ -z "$why" ] && [ -f "$case/expected.err" ] && ! cmp -s "$case/expected.err" "$tmp_root/$id.err"; then
        why="standard error differs"
    fi
    if [ -z "$why" ] && [ "$want_rc" != 0 ]; then
        after=$(cd "$work" && find . -mindepth 1 | LC_ALL=C sort)
        [ "$before" = "$after" ] || why="left files behind: $(comm -13 <(echo "$before") <(echo "$after") | tr '\n' ' ')"
    fi
    if [ -z "$why" ]; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        failures+=("$id")
        echo "FAIL $name/$id: $why" >&2
        if [ "$why" != "${why#standard}" ]; then
            if [ "${why#standard error}" != "$why" ]; then diff "$case/expected.err" "$tmp_root/$id.err" | head -10 >&2
            else diff "$case/expected.out" "$tmp_root/$id.out" | head -10 >&2; fi
        else
            head -5 "$tmp_root/$id.err" >&2
        fi
    fi
done
[ $update = 1 ] && exit 0
echo "$name: $passed passed, $failed failed"
if [ $((passed + failed)) = 0 ]; then echo "$name: no test case found in $cases_dir" >&2; exit 1; fi
[ $failed = 0 ]
