# shellcheck shell=bash disable=SC2034 # start, dem_options: for the sourcing script
# Sourced by pipelines/window.sh and pipelines/windows.sh (not run on its own): where a
# pass-2 run starts.
#
# ckpt_start CKPT_DIR EPS SAMPLE [DEM OPTION]...
#   Sets the arrays start and dem_options for gran-biaxial. With a kept checkpoint at or
#   below EPS in CKPT_DIR/index.txt ("# file eps1 step"; the largest such eps1, a
#   relative file name taken relative to CKPT_DIR): start=(--resume CHECKPOINT) and no
#   DEM options (the run's physics options come from the checkpoint). Otherwise (the
#   stage lies before the first checkpoint): start=(SAMPLE) and the DEM options given.
ckpt_start() {
    local ckdir=$1 e=$2 sample=$3 ck
    shift 3
    ck=$(awk -v e="$e" '
        /^#/ { if ($2 == "file") for (i = 2; i <= NF; i++) c[$i] = i - 1; next }
        NF && $c["eps1"] <= e && (best == "" || $c["eps1"] > bestv) { best = $c["file"]; bestv = $c["eps1"] }
        END { print best }' "$ckdir/index.txt")
    if [ -n "$ck" ]; then
        case $ck in /*) ;; *) ck=$ckdir/$ck ;; esac
        start=(--resume "$ck")
        dem_options=()
    else
        start=("$sample")
        dem_options=("$@")
    fi
}
