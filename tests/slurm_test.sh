#!/usr/bin/env bash
# The cluster routes through a real Slurm (issue 14): a private single-node Slurm
# (scripts/slurm-local.sh: Debian's slurmctld, slurmd and munge, make deps-slurm) runs
# the tiny study
#   1. plainly (make -j2 figures), the reference;
#   2. from an allocation, every expensive job a job step:
#      salloc -n2 make -j2 figures LAUNCH='srun -n1 -c1 --exclusive';
#   3. as job arrays (scripts/slurm-study.sh): pass 1 is stopped mid-run by scancel of
#      one array task (frozen with SIGSTOP first, so that it is caught mid-run however
#      fast the machine), which leaves its checkpoint and cancels the dependent jobs;
#      the second submission sends only that task again, which resumes from the
#      checkpoint, and the windows and the final job;
# and checks that routes 2 and 3 wrote byte-identical tables, triangle tables and
# figures to the plain run's, that a third submission has nothing to do, and that no
# daemon or job process is left. Needs root (slurmd); without root and Slurm it says
# SKIPPED loudly and exits 0, except in CI (CI=true), where it fails.
# usage: tests/slurm_test.sh BIN      (KEEP=1 keeps the work folder)
set -euo pipefail
unset MAKEFLAGS MFLAGS MAKELEVEL
bin=$1
root=$(cd "$(dirname "$0")/.." && pwd)
export PATH=$PATH:/usr/sbin
fails=0
ok() { echo "slurm-test: ok   $*"; }
bad() { echo "slurm-test: FAIL $*" >&2; fails=$((fails + 1)); }
skip() {
    if [ "${CI:-}" = true ]; then echo "slurm-test: FAIL (in CI this test must run): $*" >&2; exit 1; fi
    echo "slurm-test: ################################################################" >&2
    echo "slurm-test: SKIPPED, NOT TESTED: $*" >&2
    echo "slurm-test: ################################################################" >&2
    exit 0
}
[ "$(id -u)" = 0 ] || skip "the Slurm test needs root (it starts a private slurmd); the cluster routes were not tested"
bash "$root/scripts/deps.sh" --slurm || skip "Slurm could not be installed (make deps-slurm)"

t0=$(date +%s)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gran-slurm.XXXXXX")
chmod 0711 "$tmp"
sl=$tmp/slurm
cleanup() {
    local rc=$?
    bash "$root/scripts/slurm-local.sh" stop "$sl" || true
    # Nothing of this test may outlive it: its daemons (by their recorded pids, stopped
    # above) and any process still working in its folder.
    local left
    left=$(ps -eo pid=,args= | grep -F "$tmp/" | grep -v -e " ps -eo" -e " grep -F" || true)
    if [ -n "$left" ]; then
        echo "slurm-test: FAIL processes left in $tmp: $left" >&2
        kill -KILL $(awk '{ print $1 }' <<< "$left") 2> /dev/null || true
        rc=1
    fi
    if [ "${KEEP:-}" = 1 ]; then echo "slurm-test: kept $tmp" >&2; else rm -rf "$tmp"; fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

daemons() { local d; for d in slurmctld slurmd slurmstepd munged; do pgrep -x "$d" || true; done | sort; }
before=$(daemons)
s=$(date +%s.%N)
eval "$(bash "$root/scripts/slurm-local.sh" start "$sl")" || { bad "the private Slurm did not start"; exit 1; }
ok "private Slurm up in $(awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s ($(sinfo -h -o '%n %c CPUs %t'))"

mk=(make --no-print-directory -C "$root" BIN="$bin" SCALE=tiny)
elapsed() { echo $(($(date +%s) - $1)); }

# 1. The reference: a plain make.
s=$(date +%s)
"${mk[@]}" -j2 figures PIPE_OUT="$tmp/plain/out" PIPE_FIG="$tmp/plain/fig" > "$tmp/plain.log" 2>&1 ||
    { tail -20 "$tmp/plain.log" >&2; bad "plain make figures failed"; exit 1; }
ok "plain make -j2 figures SCALE=tiny: $(elapsed "$s") s"
# The job list (mk/slurm.mk: pipe-slurm-plan, lines "KIND TARGET N todo"): 2 pass-1
# curves, 26 windows, 8 successive-window groups and 6 windows at eps_cs, with todo 1 for a fresh folder (listing
# writes nothing) and 0 once the plain run has made them all.
plan_todo() { # plan_todo DIR: "pass1 windows cswindows todo-count"
    "${mk[@]}" -s pipe-slurm-plan PIPE_OUT="$1/out" PIPE_FIG="$1/fig" |
        awk '$1 == "pass1" || $1 == "window" || $1 == "cswindow" { n[$1]++; t += $4 }
            END { print n["pass1"] + 0, n["window"] + 0, n["cswindow"] + 0, t + 0 }'
}
fresh=$(plan_todo "$tmp/fresh") done_=$(plan_todo "$tmp/plain")
[ "$fresh" = "2 34 6 42" ] && [ "$done_" = "2 34 6 0" ] && [ ! -e "$tmp/fresh" ] &&
    ok "the job list: 2 pass-1 curves, 34 + 6 windows, all todo in a fresh folder, none after the plain run" ||
    bad "the job list (pass1 windows cswindows todo): fresh '$fresh' (expected '2 34 6 42'), after the plain run '$done_' (expected '2 34 6 0')"

# Every table, triangle table and figure of a route against the plain run's, byte for
# byte (checkpoints, logs and the Slurm lists are not results).
same_as_plain() { # same_as_plain NAME
    local d=$tmp/$1 n=0 diff=""
    while IFS= read -r f; do
        n=$((n + 1))
        cmp -s "$tmp/plain/$f" "$d/$f" || diff="$diff $f"
    done < <(cd "$tmp/plain" && find out fig -type f \( -name '*.txt' -o -name '*.tri' -o -name '*.png' -o -name '*.pdf' -o -name '*.sum' -o -name '*.samples' \) \
        -not -path '*/ckpt/*' -not -name 'run.key' | sort)
    local extra
    extra=$(comm -13 <(cd "$tmp/plain" && find out fig -type f -not -path '*/ckpt/*' -not -path 'out/slurm/*' -not -name '*.ckpt' -not -name run.key | sort) \
        <(cd "$d" && find out fig -type f -not -path '*/ckpt/*' -not -path 'out/slurm/*' -not -name '*.ckpt' -not -name run.key | sort) | paste -sd' ')
    if [ -z "$diff" ] && [ "$n" -gt 100 ]; then ok "$1: all $n tables and figures byte-identical to the plain run's"
    else bad "$1: ${diff:-only $n files compared}: differ from the plain run's"; fi
    [ -z "$extra" ] || bad "$1: files the plain run does not have: $extra"
}

# 2. LAUNCH: from an allocation of two CPUs, every expensive job an srun step.
s=$(date +%s)
salloc -n2 -c1 -J gran-launch --quiet "${mk[@]}" -j2 figures PIPE_OUT="$tmp/launch/out" PIPE_FIG="$tmp/launch/fig" \
    LAUNCH='srun -n1 -c1 --exclusive --quiet' < /dev/null > "$tmp/launch.log" 2>&1 ||
    { tail -20 "$tmp/launch.log" >&2; bad "salloc make figures LAUNCH=srun failed"; }
launched=$(grep -c "^srun -n1 -c1 --exclusive" "$tmp/launch.log" || true)
steps=$(grep -c "launch task StepId=" "$sl/log/slurmd.log" || true)
if [ "$launched" -ge 30 ] && [ "$steps" -ge "$launched" ]; then
    ok "salloc -n2 make -j2 figures LAUNCH='srun -n1 -c1 --exclusive': $(elapsed "$s") s, $launched job steps"
else bad "LAUNCH route: $launched srun commands, $steps steps seen by slurmd"; fi
same_as_plain launch

# 3. The job arrays, one task stopped mid-run.
study=(bash "$root/scripts/slurm-study.sh" tiny -c 2)
vars=(-- BIN="$bin" PIPE_OUT="$tmp/array/out" PIPE_FIG="$tmp/array/fig")
s=$(date +%s)
"${study[@]}" "${vars[@]}" > "$tmp/submit1.log" 2>&1 || { cat "$tmp/submit1.log" >&2; bad "slurm-study.sh failed"; exit 1; }
j1=$(sed -n 's/^slurm-study: pass 1: job array \([0-9]*\) .*/\1/p' "$tmp/submit1.log")
grep -q ": 2 pass-1 tasks, 2 window tasks (34 windows)" "$tmp/submit1.log" && [ -n "$j1" ] &&
    ok "slurm-study.sh tiny: 2 pass-1 tasks, 2 window tasks (34 windows) and the final job submitted" || bad "first submission: $(cat "$tmp/submit1.log")"
run2=$tmp/array/out/run/s02
# Catch sample s02's gran-biaxial (array task 1), freeze it once it has written a kept
# checkpoint, and cancel the task: Slurm sends SIGCONT and SIGTERM to its processes.
pid="" caught=0 deadline=$(($(date +%s) + 600))
while [ "$(date +%s)" -lt "$deadline" ]; do
    [ -n "$pid" ] || pid=$(pgrep -f "gran-biaxial $tmp/array/out/samples/s02.gran" | head -1 || true)
    if [ -n "$pid" ] && kill -STOP "$pid" 2> /dev/null; then
        if [ "$(awk '!/^#/ && NF' "$run2/ckpt/index.txt" 2> /dev/null | wc -l)" -ge 2 ]; then caught=1; break; fi
        kill -CONT "$pid" 2> /dev/null || true
        sleep 0.02
    elif [ -n "$pid" ]; then
        break   # it ended before it was caught
    else
        sleep 0.01
    fi
done
if [ "$caught" = 1 ]; then
    at=$(awk '!/^#/ && NF { e = $2 } END { print e }' "$run2/ckpt/index.txt")
    scancel "${j1}_1"
    # Slurm's SIGTERM stays pending while the process is stopped: wait for it (or for the
    # process to go), then let it run to its checkpoint.
    for _ in $(seq 200); do
        pend=$(awk '$1 == "ShdPnd:" || $1 == "SigPnd:" { print $2 }' "/proc/$pid/status" 2> /dev/null | paste -sd' ' || true)
        [ -n "$pend" ] || break
        for m in $pend; do (( (16#$m >> 14) & 1 )) && break 2; done
        sleep 0.05
    done
    kill -CONT "$pid" 2> /dev/null || true
    ok "array task ${j1}_1 (sample s02) cancelled mid-run, past its kept checkpoint at eps1 $at"
else
    bad "could not catch sample s02's pass 1 mid-run"
fi
for _ in $(seq 600); do [ -z "$(squeue -h -o %i)" ] && break; sleep 0.2; done
[ -z "$(squeue -h -o %i)" ] && ok "the dependent arrays left the queue (afterok never satisfied)" || bad "jobs still queued: $(squeue -h)"
log1=$(ls "$tmp"/array/out/slurm/logs/pass1-"${j1}"_1.out 2> /dev/null || true)
if [ -f "$run2/last.ckpt" ] && [ ! -f "$run2/curve.txt" ] && grep -q "interrupted at step" "$log1"; then
    ok "the stopped task wrote its checkpoint ($(grep -o 'interrupted at step [0-9]* (eps1 [0-9.e-]*)' "$log1"))"
else bad "after scancel: last.ckpt $([ -f "$run2/last.ckpt" ] && echo present || echo missing), curve $([ -f "$run2/curve.txt" ] && echo present || echo absent), log: $(tail -3 "$log1" 2> /dev/null)"; fi
c1=$(stat -c %Y "$tmp/array/out/run/s01/curve.txt" 2> /dev/null || echo none)

"${study[@]}" --wait "${vars[@]}" > "$tmp/submit2.log" 2>&1 || { cat "$tmp/submit2.log" >&2; bad "the second submission did not complete"; }
j1b=$(sed -n 's/^slurm-study: pass 1: job array \([0-9]*\) .*/\1/p' "$tmp/submit2.log")
if grep -q ": 1 pass-1 tasks, 2 window tasks (34 windows)" "$tmp/submit2.log" && grep -q "final job .*: COMPLETED" "$tmp/submit2.log" &&
    [ "$(cat "$tmp/array/out/slurm/"*/pass1.list | tail -1)" = "$tmp/array/out/run/s02/curve.txt" ]; then
    ok "the second submission sent only s02's pass 1 again, the windows and the final job: completed in $(elapsed "$s") s in all"
else bad "second submission: $(grep slurm-study "$tmp/submit2.log" | paste -sd'|')"; fi
[ "$(stat -c %Y "$tmp/array/out/run/s01/curve.txt" 2> /dev/null || echo none)" = "$c1" ] && ok "sample s01's finished pass 1 was left alone" ||
    bad "s01's curve was rewritten"
grep -q "resuming the stopped run" "$tmp"/array/out/slurm/logs/pass1-"$j1b"_0.out 2> /dev/null &&
    ok "s02's pass 1 resumed from its checkpoint" || bad "s02's pass 1 did not resume: $(tail -5 "$tmp"/array/out/slurm/logs/pass1-"$j1b"_0.out 2> /dev/null)"
same_as_plain array
"${study[@]}" "${vars[@]}" > "$tmp/submit3.log" 2>&1 && grep -q "is complete .*nothing to submit" "$tmp/submit3.log" &&
    ok "a third submission finds nothing to do" || bad "third submission: $(cat "$tmp/submit3.log")"

bash "$root/scripts/slurm-local.sh" stop "$sl"
left=$(comm -13 <(echo "$before") <(daemons) | paste -sd' ')
for f in munged slurmctld slurmd; do [ ! -f "$sl/run/$f.pid" ] || left="$left $f"; done
[ -z "$(echo $left)" ] && ok "every daemon stopped, no job step left" || bad "left running: $left"

echo "slurm-test: $(elapsed "$t0") s in all"
if [ "$fails" -gt 0 ]; then echo "slurm-test: $fails failed" >&2; exit 1; fi
echo "slurm-test: all passed"
