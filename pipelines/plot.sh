#!/usr/bin/env bash
# Draw one figure: put its data in the column order its gnuplot script expects
# (OUT/plot/FIG/*.dat, tables are read by column name here), then run the script
# twice, for the PNG and the PDF copy, each written atomically into FIGDIR.
# usage: plot.sh FIG OUT FIGDIR ARGS...   (the ARGS of each figure: see below)
set -euo pipefail
fig=$1 out=$2 figdir=$3
shift 3
here=$(dirname "$0")
dat=$out/plot/$fig
mkdir -p "$dat" "$figdir"

# gp SCRIPT 'VAR=VALUE; ...': both formats of this figure. The values it was drawn with
# are kept in OUT/plot/FIG/vars.gp (the pipeline test checks them against the summary).
. "$here/draw.sh"
gp() { printf '%s\n' "$2" > "$dat/vars.gp"; draw "$figdir" "$fig" "$1" "$dat" "$2"; }
# col FILE NAME...: print the named columns of a table (rows only).
col() {
    local f=$1; shift
    awk -v names="$*" '/^#/ { hdr = $0; next } NF == 0 { next }
        !ok { n = split(substr(hdr, 2), h, " "); for (i = 1; i <= n; i++) c[h[i]] = i
              k = split(names, want, " "); for (i = 1; i <= k; i++) if (!(want[i] in c)) {
                  print "plot.sh: " FILENAME ": missing column " want[i] > "/dev/stderr"; exit 1 }
              ok = 1 }
        { line = ""; for (i = 1; i <= k; i++) line = line (i > 1 ? " " : "") $c[want[i]]; print line }' "$f"
}
# interp MEAN EPS COL: linear interpolation of the mean curve's column COL at eps1.
interp() {
    awk -v e="$2" -v k="$3" '/^#/ || NF == 0 { next }
        { if ($1 >= e && n) { print py + ($k - py) * (e - px) / ($1 - px); done = 1; exit }
          px = $1; py = $k; n++ }
        END { if (!done) print py }' "$1"
}
# percentile P FILE COL: the P-th percentile of a column of numbers.
percentile() {
    awk -v k="$3" '!/^#/ && NF && $k != "NaN" { print ($k < 0 ? -$k : $k) }' "$2" | sort -g |
        awk -v p="$1" '{ v[NR] = $1 } END { i = int(p / 100 * NR); if (i < 1) i = 1; print v[i] }'
}
# errnote TABLE: what the errors of a tool's "# param value err" table are, for a legend.
errnote() {
    awk '$1 == "#" && $2 == "errors" { k = $3; n = $4 } $1 == "#" && $2 == "unconstrained" { for (i = 3; i <= NF; i++) u = u " " $i }
        $1 == "nsamp" { ns = $2 " " }
        END { if (k == "bootstrap") t = "bootstrap over " ns "whole samples (" n " resamplings)"
              else if (k == "scatter") t = "standard error over " ns "samples"
              else if (k == "curvature" || k == "profile") t = k " of the collapse quality (no bootstrap)"
              else t = "none (one sample)"
              if (u != "") t = t "\\nundetermined:" u # a second line (gnuplot double-quoted string)
              print "errors: " t }' "$1"
}
# fitlabel TABLE PARAM SYMBOL: one line for a figure's key saying what the data give
# for PARAM of a gran-collapse table, as summary.txt does: "SYMBOL = v ± e"; a two-sigma
# bound "SYMBOL > b (2σ)" / "< b"; "SYMBOL: not bounded by the data"; for a rejected fit
# the optimum without an error, "SYMBOL = v (best of a rejected fit)".
fitlabel() {
    awk -v p="$2" -v sym="$3" '$1 == "#" && $2 == "verdict" && $3 == "rejected" { rej = 1 }
        $1 == "#" && $2 == "bound" && $3 == p { b = $4; bv = $5 }
        $1 == "#" && $2 == "unconstrained" { for (i = 3; i <= NF; i++) if ($i == p) b = "none" }
        !/^#/ && $1 == p { v = $2; e = $3 }
        END { if (rej) printf "%s = %.3g (best of a rejected fit)", sym, v
              else if (b == "lower") printf "%s > %.3g (2σ)", sym, bv
              else if (b == "upper") printf "%s < %.3g (2σ)", sym, bv
              else if (b == "none") printf "%s: not bounded by the data", sym
              else printf "%s = %.3g ± %.2g", sym, v, e }' "$1"
}
# verdict TABLE: the collapse's goodness of fit for a figure's key.
verdict() {
    awk '$1 == "#" && $2 == "verdict" { printf "collapse %s: χ²/dof = %.3g (rejected above %.3g)", $3, $5, $7; f = 1 }
        END { if (!f) printf "no goodness-of-fit verdict" }' "$1"
}
stage() { cat "$out/stages/$1"; }
dmax() { cat "$out/dmax.txt"; }
words() { echo "$*" | tr ' ' '\n' | awk 'NF' | paste -sd' '; }

case $fig in
fig1) # DIV_STAGES SHEAR_STAGES BIG_W
    div_stages=$1 shear_stages=$2 bigw=$3
    cp "$out/curves/mean.txt" "$dat/mean.dat"
    {
        echo "# eps1 epsv tau kind"
        for s in $div_stages; do e=$(stage "$s"); echo "$e $(interp "$dat/mean.dat" "$e" 2) $(interp "$dat/mean.dat" "$e" 4) 0"; done
        for s in $shear_stages; do e=$(stage "$s"); echo "$e $(interp "$dat/mean.dat" "$e" 2) $(interp "$dat/mean.dat" "$e" 4) 1"; done
    } > "$dat/stages.dat"
    for k in 0 1 2; do stage "p$k"; done > "$dat/windows.dat"
    pk=$out/curves/peaks.txt
    gete() { awk -v p="$1" '$1 == p { print $3 }' "$pk"; }
    gp fig1.gp "ecv=$(stage cv); epeak=$(stage peak); ecve=$(gete eps_cv); epeake=$(gete eps_peak); errs=\"$(errnote "$pk")\"; bigw=$bigw; h=7"
    ;;
fig2) # LEVEL W MAP0 MAP1 MAP2
    level=$1 w=$2; shift 2
    i=0
    for m in "$@"; do
        awk -v level="$level" -v field=shear -f "$here/map.awk" "$m" > "$dat/map$i.dat"
        i=$((i + 1))
    done
    cat "$dat"/map?.dat > "$dat/all.dat"
    gp fig2.gp "cbmax=$(percentile 99 "$dat/all.dat" 5); w0=$(stage p0); w1=$(stage p1); w2=$(stage p2); win=$w; w=13; h=5"
    ;;
fig3)
    d=$out/fig3/disp.txt
    # Non-affine part of the displacement: u minus the cell's homogeneous strain.
    awk '/^# cell2 / { lx2 = $3; ly2 = $4; next } /^# cell / { lx = $3; ly = $4; next }
         /^# origin / { x0 = $3; y0 = $4; next } /^#/ { hdr = $0; next } NF == 0 { next }
         !ok { n = split(substr(hdr, 2), h, " "); for (i = 1; i <= n; i++) c[h[i]] = i; ok = 1
               print "# cell", lx, ly; print "# origin", x0 + 0, y0 + 0; print "# x y r du dv" }
         { du = $c["u"] - (lx2 / lx - 1) * ($c["x"] - x0); dv = $c["v"] - (ly2 / ly - 1) * ($c["y"] - y0)
           print $c["x"], $c["y"], $c["r"], du, dv }' "$d" > "$dat/grains.dat"
    read -r lx ly < <(awk '$2 == "cell" { print $3, $4; exit }' "$dat/grains.dat")
    read -r x0 y0 < <(awk '$2 == "origin" { print $3, $4; exit }' "$dat/grains.dat")
    # Arrows scaled so that the 95th percentile is 2.5 D_min long.
    scale=$(awk '!/^#/ { print sqrt($4 * $4 + $5 * $5) }' "$dat/grains.dat" | sort -g |
        awk '{ v[NR] = $1 } END { print 2.5 / v[int(0.95 * NR)] }')
    col "$out/fig3/cg.txt" level W L div shear | sort -g -k3 > "$dat/cg.dat"
    gp fig3.gp "lx=$lx; ly=$ly; x0=$x0; y0=$y0; scale=$scale; eps=$(cat "$out/fig3/eps1"); w=12; h=5.5"
    ;;
fig4) # LEVEL DIV_DELTAS MEAN... CURVE MAP DMAX
    level=$1 deltas=$2; shift 2
    args=("$@"); n=${#args[@]}
    means=("${args[@]:0:n-3}") curve=${args[n-3]} map=${args[n-2]}
    awk -v y=div -v lunit="$(dmax)" -f "$here/norm.awk" "${means[@]}" > "$dat/norm.dat"
    cp "$curve" "$dat/mean.dat"
    for m in "${means[@]}"; do e=$(col "$m" eps1 | head -1); echo "$e $(interp "$curve" "$e" 2)"; done > "$dat/stages.dat"
    awk -v level="$level" -v field=div -f "$here/map.awk" "$map" > "$dat/map.dat"
    gp fig4.gp "deltas='$(words $deltas)'; ecv=$(stage cv); cbmax=$(percentile 98 "$dat/map.dat" 5); w=13; h=4.6"
    ;;
fig5) # KIND (div)
    kind=$1
    # Split the collapsed table into one block per eps1 (in file order).
    col "$out/$kind/collapsed.txt" eps1 delta x y yerr used |
        awk 'NR > 1 && $1 != last { printf "\n\n" } { print; last = $1 }' > "$dat/collapsed.dat"
    get() { awk -v p="$1" '$1 == p { print $2 }' "$out/$kind/collapse.txt"; }
    gete() { awk -v p="$1" '$1 == p { print $3 }' "$out/$kind/collapse.txt"; }
    dl=$(awk 'BEGIN { RS = "" } { print $2 }' "$dat/collapsed.dat" | paste -sd' ')
    du=$(awk 'BEGIN { RS = "" } { print $6 }' "$dat/collapsed.dat" | paste -sd' ')
    c=$out/$kind/collapse.txt
    gp fig5.gp "kind='$kind'; dl='$dl'; du='$du'; ec=$(get ec); fit=\"$(fitlabel "$c" rho ρ_v),  $(fitlabel "$c" nu ν_v)\\n$(verdict "$c")\"; errs=\"$(errnote "$c")\""
    ;;
fig6) # LEVEL SHEAR_DELTAS MEAN... COLLAPSE COLLAPSED SATURATION MAP DMAX
    level=$1 deltas=$2; shift 2
    args=("$@"); n=${#args[@]}
    means=("${args[@]:0:n-5}") map=${args[n-2]}
    sat=$(awk '$1 == "saturated_from" { print $2 }' "$out/shear/saturation.txt")
    [ -n "$sat" ] || sat=1e9   # nothing saturated
    awk -v y=shear -v lunit="$(dmax)" -f "$here/norm.awk" "${means[@]}" > "$dat/norm.dat"
    col "$out/shear/collapsed.txt" eps1 delta x y yerr used |
        awk 'NR > 1 && $1 != last { printf "\n\n" } { print; last = $1 }' > "$dat/collapsed.dat"
    awk -v level="$level" -v field=shear -f "$here/map.awk" "$map" > "$dat/map.dat"
    get() { awk -v p="$1" -v k="$2" '$1 == p { print $k }' "$out/shear/collapse.txt"; }
    eps=""; for m in "${means[@]}"; do eps="$eps $(col "$m" eps1 | head -1)"; done
    dl=$(awk 'BEGIN { RS = "" } { print $2 }' "$dat/collapsed.dat" | paste -sd' ')
    du=$(awk 'BEGIN { RS = "" } { print $6 }' "$dat/collapsed.dat" | paste -sd' ')
    c=$out/shear/collapse.txt
    gp fig6.gp "dl='$dl'; du='$du'; deltas='$(words $deltas)'; eps='$(words $eps)'; sat=$sat; ec=$(get ec 2); fit=\"$(fitlabel "$c" rho ρ_s)\\n$(fitlabel "$c" nu ν_s)\\n$(fitlabel "$c" ec ε_{cs})\\n$(verdict "$c")\"; errs=\"$(errnote "$c")\"; cbmax=$(percentile 99 "$dat/map.dat" 5); w=14; h=5.8"
    ;;
fig7) # WINDOWS MEAN... DMAX
    windows=$1; shift
    args=("$@"); n=${#args[@]}
    awk -v y=shear -v lunit="$(dmax)" -f "$here/norm.awk" "${args[@]:0:n-1}" > "$dat/norm.dat"
    gp fig7.gp "windows='$(words $windows)'; ecs=$(stage cs); csnote=\"$(fitlabel "$out/shear/collapse.txt" ec ε_{cs})\""
    ;;
fig-null) # DIV_STAGES SHEAR_STAGES W
    div_stages=$1 shear_stages=$2 win=$3
    for kind in cg null; do
        awk -v y=div -v lunit="$(dmax)" -f "$here/norm.awk" $(for s in $div_stages; do echo "$out/mean/$kind/$s-w$win.txt"; done) > "$dat/div-$kind.dat"
        awk -v y=shear -v lunit="$(dmax)" -f "$here/norm.awk" $(for s in $shear_stages; do echo "$out/mean/$kind/$s-w$win.txt"; done) > "$dat/shear-$kind.dat"
    done
    # measured / reshuffled per level (gran-null), one block per stage: L/D_max R err,
    # by increasing L, without the mesh row (R = 1 there by construction).
    for f in div shear; do
        stages=$div_stages; [ $f = shear ] && stages=$shear_stages
        for s in $stages; do
            col "$out/nullratio/$s-w$win.txt" level L ${f}_ratio ${f}_ratio_err |
                awk -v d="$(dmax)" '$1 >= 0 { print $2 / d, $3, $4 }' | sort -g -k1
            printf '\n\n'
        done > "$dat/$f-ratio.dat"
    done
    gp fig-null.gp "ndiv=$(echo $div_stages | wc -w); nshear=$(echo $shear_stages | wc -w); w=12; h=9"
    ;;
fig-fluct) # DIV_WINS: raw (both fields) and fluctuation means per divergence window
    wins=$1 stages=""
    for w in $wins; do
        e=$(col "$out/mean/cgall/$w.txt" eps1 | head -1)
        stages="$stages $e"
        for k in raw:cgall fluct:fcg; do
            { echo "# level W L div div_err shear shear_err n eps1"
              col "$out/mean/${k#*:}/$w.txt" level W L div div_err shear shear_err n eps1; } > "$dat/${k%%:*}-$e.txt"
        done
    done
    { echo "# delta rho rho_err chi2_dof Lmin Lmax"; col "$out/obs/fluct-slopes.txt" delta rho rho_err chi2_dof Lmin Lmax; } > "$dat/fluct-slopes.txt"
    nrho=$(awk '!/^#/ && NF && $2 != "none" { n++ } END { print n + 0 }' "$dat/fluct-slopes.txt")
    gp fig-fluct.gp "dir='$dat'; stages='$(words $stages)'; dmax=$(dmax); nrho=$nrho; w=17; h=5"
    ;;
fig-corr) # DIV_STAGES: C(r) and xi per divergence stage (out/corr/)
    stages=""
    for s in $1; do
        e=$(stage "$s")
        stages="$stages $e"
        { echo "# r C C_err lags n eps1"; col "$out/corr/$s.txt" r C C_err lags n eps1; } > "$dat/corr-$e.txt"
    done
    { echo "# xi xi_err found bin cell level n n_xi eps1 delta"
      col "$out/corr/xi.txt" xi xi_err found bin cell level n n_xi eps1 delta; } > "$dat/xi.txt"
    gp fig-corr.gp "dir='$dat'; stages='$(words $stages)'; w=12; h=5"
    ;;
fig-plateau) # the raw divergence means' crossovers (out/div/crossover.txt) and the means
    { echo "# eps1 Lstar Lstar_err rho rho_err found saturated Lonset Lonset_err onset_found plateau plateau_err"
      col "$out/div/crossover.txt" eps1 Lstar Lstar_err rho rho_err found saturated Lonset Lonset_err onset_found plateau plateau_err
    } > "$dat/crossover.txt"
    { echo "# level W L div div_err shear shear_err n eps1"   # a divergence mean has no shear: NaN
      col "$out/div/long.txt" level W L div div_err n eps1 | awk '{ print $1, $2, $3, $4, $5, "NaN", "NaN", $6, $7 }'
    } > "$dat/long.txt"
    gp fig-plateau.gp "dir='$dat'; ec=$(stage cv); w=12; h=5"
    ;;
*) echo "plot.sh: unknown figure '$fig'" >&2; exit 2 ;;
esac
