#!/usr/bin/env bash
# The study of one scale on a Slurm cluster, submitted as job arrays: nothing stays
# alive on the login node. See the README, "On a cluster".
set -euo pipefail
export LC_ALL=C
usage() {
    cat << 'EOF'
usage: scripts/slurm-study.sh SCALE [OPTION]... [-- MAKE-VARIABLE=VALUE...]

Submits the study of SCALE (any scale of pipelines/figures.mk) to Slurm as
  1. pass 1, a job array with one task per sample (preparation and curve),
  2. the windows, a job array with one task per sample (all its strain windows; or one
     task per window with --per-window), --dependency=afterok on 1,
  3. the final job: the shear fit, the windows at eps_cs, the analysis and the figures
     (make -jC GOAL), --dependency=afterok on 1 and 2.
Only what is still to do is submitted (make lists the study's jobs: mk/slurm.mk,
pipe-slurm-plan): after a failure, a cancelled or timed-out task, run the same command again. A stopped pass-1
task resumes from its checkpoint, bit-identically; a stopped window starts again from
pass 1's nearest kept checkpoint. The tools are built here first (shared file system);
add PORTABLE=1 after -- when the compute nodes' processors differ from this one's.

options:
  -t, --threads T        threads per DEM job: P_THREADS and --cpus-per-task [the scale's P_THREADS]
  -p, --partition NAME   sbatch --partition
  -A, --account NAME     sbatch --account
      --time LIMIT       time limit of every task (Slurm's format: MM, HH:MM:SS, D-HH) [estimated]
      --time-pass1 L, --time-windows L, --time-final L   the same per stage
  -c, --final-cpus C     CPUs (and make -j) of the final job [2]
      --max-running N    at most N tasks of an array at once (--array=...%N)
      --per-window       one window-array task per window instead of per sample
      --requeue          sbatch --requeue: Slurm requeues a task after a node failure or a
                         preemption, and a task near its time limit requeues itself; either
                         way it resumes from its checkpoint
      --signal-lead S    seconds before the time limit at which a task is told to stop [120]
      --goal "TARGETS"   what the final job makes [figures; scales of one sample:
                         pipe-windows fig1 fig2 fig3 fig4 fig-null]
      --sbatch "OPTIONS" more sbatch options for every job (e.g. "--mem-per-cpu=2G --qos=long")
      --wait             wait until the jobs end; exit 0 only if the final job completed
  -n, --dry-run          show what would be submitted, submit nothing
  -s, --status           show what is done and missing, and the study's jobs in the queue
  -h, --help             this text
EOF
}
die() { echo "slurm-study: $*" >&2; exit 1; }
root=$(cd "$(dirname "$0")/.." && pwd)

scale="" threads="" partition="" account="" time_all="" time1="" time2="" time3="" final_cpus=2
max_running="" per_window=0 requeue=0 lead=120 goal="" extra_sbatch="" wait=0 dry=0 status=0 vars=()
need() { [ $# -ge 2 ] || { echo "slurm-study: $1 needs a value" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
    case $1 in
    -h | --help) usage; exit 0 ;;
    -t | --threads) need "$@"; threads=$2; shift ;;
    -p | --partition) need "$@"; partition=$2; shift ;;
    -A | --account) need "$@"; account=$2; shift ;;
    --time) need "$@"; time_all=$2; shift ;;
    --time-pass1) need "$@"; time1=$2; shift ;;
    --time-windows) need "$@"; time2=$2; shift ;;
    --time-final) need "$@"; time3=$2; shift ;;
    -c | --final-cpus) need "$@"; final_cpus=$2; shift ;;
    --max-running) need "$@"; max_running=$2; shift ;;
    --requeue) requeue=1 ;;
    --per-window) per_window=1 ;;
    --signal-lead) need "$@"; lead=$2; shift ;;
    --goal) need "$@"; goal=$2; shift ;;
    --sbatch) need "$@"; extra_sbatch=$2; shift ;;
    --wait) wait=1 ;;
    -n | --dry-run) dry=1 ;;
    -s | --status) status=1 ;;
    --) shift; vars=("$@"); break ;;
    -*) echo "slurm-study: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) [ -z "$scale" ] || { echo "slurm-study: one SCALE only (got '$scale' and '$1')" >&2; exit 2; }; scale=$1 ;;
    esac
    shift
done
[ -n "$scale" ] || { usage >&2; exit 2; }
for v in "${vars[@]}"; do [[ $v == *=* ]] || { echo "slurm-study: '$v' after -- is not NAME=VALUE" >&2; exit 2; }; done
posint() { [[ $2 =~ ^[1-9][0-9]*$ ]] || { echo "slurm-study: $1 must be a positive integer (got '$2')" >&2; exit 2; }; }
[ -z "$threads" ] || posint --threads "$threads"
posint --final-cpus "$final_cpus"
[ -z "$max_running" ] || posint --max-running "$max_running"
posint --signal-lead "$lead"

mk=(make --no-print-directory -C "$root" SCALE="$scale" "${vars[@]}")
[ -z "$threads" ] || mk+=(P_THREADS="$threads")
if [ "$dry" = 0 ] && [ "$status" = 0 ]; then
    command -v sbatch > /dev/null || die "sbatch not found: run this on a Slurm login node (or make deps-slurm and scripts/slurm-local.sh for a private one)"
fi

# --- the study's job list, written by make (mk/slurm.mk: pipe-slurm-plan) ----------
# Each target with whether it is still to do (it does not exist yet); a target that
# exists but is out of date is remade by the final job, whose make makes all its goal needs.
plan=$("${mk[@]}" -s pipe-slurm-plan) || die "make could not list SCALE=$scale (see above)"
field() { awk -v k="$1" '$1 == k { $1 = ""; sub(/^ /, ""); print }' <<< "$plan"; }
out=$(field out)
[ -n "$goal" ] || goal=$(field goal)
[ -n "$threads" ] || threads=$(field threads)
[ -n "$threads" ] || threads=1
mkdir -p "$out"
out_abs=$(cd "$out" && pwd)
case $out in /*) ;; *) out=$root/$out ;; esac
# Jobs are named after the scale and the output folder, so two studies never mix.
tag=gran-$scale-$(printf '%s' "$out_abs" | cksum | cut -c1-6)

# The tools first, here (quietly when they are up to date).
if [ "$status" = 0 ]; then
    "${mk[@]}" -q tools 2> /dev/null || "${mk[@]}" tools >&2 || die "building the tools failed"
fi

# The job list's lines "KIND TARGET N todo": pick KIND gives the targets still to make.
pick() { awk -v k="$1" '$1 == k && $4 == 1 { print $2 }' <<< "$plan"; }
total() { awk -v k="$1" '$1 == k { n++ } END { print n + 0 }' <<< "$plan"; }
p1=$(pick pass1) win=$(pick window) csw=$(pick cswindow)
n1=$(grep -c . <<< "$p1" || true) nw=$(grep -c . <<< "$win" || true) n3=$(grep -c . <<< "$csw" || true)
final=0   # the goals are phony: make -q (its exit status) says whether any work is left
LC_ALL=C "${mk[@]}" -q $goal 2> /dev/null || final=1

queued() { squeue -h -u "$(id -un)" -o '%i %j %T %M %l %R' 2> /dev/null | awk -v t="$tag" 'index($2, t) == 1' || true; }
if [ "$status" = 1 ]; then
    echo "slurm-study: SCALE=$scale in $out"
    echo "  pass 1:  $(( $(total pass1) - n1 )) of $(total pass1) samples done"
    echo "  windows: $(( $(total window) - nw )) of $(total window) done; at eps_cs: $(( $(total cswindow) - n3 )) of $(total cswindow)"
    [ "$final" = 0 ] && echo "  $goal: up to date" || echo "  $goal: to be made"
    q=""
    ! command -v squeue > /dev/null || q=$(queued)
    [ -z "$q" ] && echo "  no job of this study in the queue" || { echo "  in the queue (id name state time limit reason):"; sed 's/^/    /' <<< "$q"; }
    exit 0
fi
if [ "$final" = 0 ]; then
    echo "slurm-study: SCALE=$scale is complete in $out: nothing to submit"
    exit 0
fi
if [ "$dry" = 0 ]; then
    q=$(queued)
    [ -z "$q" ] || die "jobs of this study are still in the queue; wait for them (or scancel them) and run this again:
$q"
fi

# --- time limits: the C++ cost model's seconds (pipe-slurm-plan's cost lines), three
# times over plus five minutes ---------------------------------------------------------
cost() { # cost pass1 N | cost succ N | cost window N W: seconds of one such job
    awk -v k="$1" -v n="$2" -v w="${3:-}" '$1 == "cost" && $2 == k && $3 == n && (k != "window" || $4 == w) { print $NF; f = 1 }
        END { if (!f) print 0 }' <<< "$plan"
}
grains() { awk -v t="$1" '$2 == t { print $3; exit }' <<< "$plan"; }
# Seconds of the longest task of a list (one task a line of targets), on CPUS CPUs.
longest() { # longest CPUS < LIST
    local line t n w s m=0
    while read -r line; do
        [ -n "$line" ] || continue
        s=0
        for t in $line; do
            n=$(grains "$t")
            case $t in
            */curve.txt) s=$(awk -v a="$s" -v b="$(cost pass1 "$n")" 'BEGIN { print a + b }') ;;
            */succ/*-k1.tri) s=$(awk -v a="$s" -v b="$(cost succ "$n")" -v n="$n" 'BEGIN { print a + b + n * 2e-5 }') ;;
            *.tri) w=${t%.tri}; w=${w##*-w}; s=$(awk -v a="$s" -v b="$(cost window "$n" "$w")" -v n="$n" 'BEGIN { print a + b + n * 2e-5 }') ;;
            esac
        done
        m=$(awk -v a="$m" -v s="$s" -v c="$1" 'BEGIN { print (s / c > a ? s / c : a) }')
    done
    printf '%.0f\n' "$m"
}
minutes() { awk -v s="$1" 'BEGIN { m = (3 * s + 300) / 60; printf "%d\n", (m == int(m) ? m : int(m) + 1) }'; }
# Windows are grouped by sample (one array task makes every window of its sample, one
# after the other), unless --per-window: a window alone is often shorter than a job's
# start-up and make's reading of the pipeline.
if [ "$per_window" = 1 ]; then groups=$win
else groups=$(awk 'NF { n = split($1, part, "/"); s = part[n - 1]; g[s] = g[s] (s in g ? " " : "") $1 } END { for (k in g) print g[k] }' <<< "$win" | sort); fi
n2=$(grep -c . <<< "$groups" || true)
s1=$(longest 1 <<< "$p1")
s2=$(longest 1 <<< "$groups")
# The final job: the windows at eps_cs on C CPUs, then the analysis of every window
# (about 0.2 s per window of 10 000 grains on this machine) and the figures.
s3=$(awk -v s="$(echo $csw | longest "$final_cpus")" -v n="$(( $(total window) + $(total cswindow) ))" \
    -v N="$(awk '$1 == "pass1" { print $3; exit }' <<< "$plan")" 'BEGIN { printf "%.0f\n", 60 + s + n * N * 2e-5 }')
t1=${time1:-${time_all:-$(minutes "$s1")}}
t2=${time2:-${time_all:-$(minutes "$s2")}}
t3=${time3:-${time_all:-$(minutes "$s3")}}

# --- submission -------------------------------------------------------------------
stamp=$(date +%Y%m%d-%H%M%S)
sub=$out/slurm/$stamp
logs=$out/slurm/logs
mkdir -p "$sub" "$logs"
sb=(sbatch --parsable --chdir="$root" --open-mode=append --kill-on-invalid-dep=yes --signal="B:USR1@$lead")
[ -z "$partition" ] || sb+=(--partition="$partition")
[ -z "$account" ] || sb+=(--account="$account")
if [ "$requeue" = 1 ]; then sb+=(--requeue); else sb+=(--no-requeue); fi
# shellcheck disable=SC2206 # the user's sbatch options, split as a shell would
[ -z "$extra_sbatch" ] || sb+=($extra_sbatch)
task=("$root/scripts/slurm-task.sh")
[ "$requeue" = 0 ] || task+=(--requeue)
array() { # array N -> --array=0-(N-1)[%M]
    echo "--array=0-$(($1 - 1))${max_running:+%$max_running}"
}
submit() { # submit WHAT SBATCH-ARGS... : prints the job id
    if [ "$dry" = 1 ]; then
        printf '%q ' "${sb[@]}" "${@:2}" >&2
        echo >&2
        echo "DRY-$1"
    else
        "${sb[@]}" "${@:2}" | cut -d';' -f1
    fi
}
deps() { # deps ID... -> --dependency=afterok:ID:ID (nothing without ids)
    local ids=("$@")
    [ ${#ids[@]} = 0 ] || { local IFS=:; echo "--dependency=afterok:${ids[*]}"; }
}
echo "slurm-study: SCALE=$scale in $out: $n1 pass-1 tasks, $n2 window tasks ($nw windows), the final job ($n3 windows at eps_cs, then $goal)"
echo "slurm-study: time limits ${t1}, ${t2}, ${t3} (minutes unless given; estimated from bench/results as 3 x ${s1} s, ${s2} s, ${s3} s + 5 min)"
j1="" j2="" j3=""
if [ "$n1" -gt 0 ]; then
    echo "$p1" > "$sub/pass1.list"
    j1=$(submit pass1 --job-name="$tag-pass1" "$(array "$n1")" --cpus-per-task="$threads" --time="$t1" \
        --output="$logs/pass1-%A_%a.out" "${task[@]}" "$sub/pass1.list" - - -- "${mk[@]}")
    echo "slurm-study: pass 1: job array $j1 ($n1 tasks; list $sub/pass1.list)"
fi
if [ "$n2" -gt 0 ]; then
    echo "$groups" > "$sub/windows.list"
    field shared | tr ' ' '\n' | grep . > "$sub/shared.list"
    j2=$(submit windows --job-name="$tag-windows" "$(array "$n2")" --cpus-per-task="$threads" --time="$t2" \
        $(deps $j1) --output="$logs/windows-%A_%a.out" \
        "${task[@]}" "$sub/windows.list" "$sub/shared.list" "$out/slurm/.lock" -- "${mk[@]}")
    echo "slurm-study: windows: job array $j2 ($n2 tasks, $nw windows${j1:+, after $j1}; list $sub/windows.list)"
fi
# shellcheck disable=SC2086 # a list of job ids
j3=$(submit final --job-name="$tag-final" --cpus-per-task="$final_cpus" --time="$t3" $(deps $j1 $j2) \
    --output="$logs/final-%j.out" "${task[@]}" - - - -- "${mk[@]}" -j"$final_cpus" $goal)
after=$(echo $j1 $j2)
echo "slurm-study: final: job $j3 (make -j$final_cpus $goal${after:+, after $after})"
echo "slurm-study: logs in $logs; squeue -u $(id -un) -n $tag-pass1,$tag-windows,$tag-final"
[ "$dry" = 0 ] || exit 0

if [ "$wait" = 1 ]; then
    ids=$(echo $j1 $j2 $j3 | tr ' ' ',')
    while [ -n "$(squeue -h -j "$ids" -o %i 2> /dev/null)" ]; do sleep 1; done
    state=$(scontrol show job "$j3" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
    echo "slurm-study: final job $j3: ${state:-unknown}"
    [ "$state" = COMPLETED ] || exit 1
fi
