#!/usr/bin/env bash
# The tables and figures of the studies over scales (pipelines/studies.mk).
#   study.sh collect OUT 'SETTING...' SUMMARY...   one long table of every summary:
#                                                  '# setting key value err kind'
#   study.sh cells TABLE OUT_ROOT BASE_SAMPLES SCALE...  add each scale's cell edge in D_max (BASE_SAMPLES: the base's sample folder, for a scale without its own)
#                                                  (key cell_over_Dmax, mean over samples)
#   study.sh wide TABLE OUT BASE                   bench/results/systematics.txt: one row per
#                                                  variant, and each variant's shifts from the
#                                                  baseline in combined standard errors
#   study.sh plot KIND DIR XNAME OUT_ROOT TITLE    DIR/KIND.png and .pdf (KIND sweep, fss,
#                                                  systematics) from DIR/summary.txt
set -euo pipefail
here=$(dirname "$0")
cmd=$1
shift
case $cmd in
collect)
    out=$1 settings=$2
    shift 2
    read -r -a names <<< "$settings"
    [ "${#names[@]}" -eq "$#" ] || { echo "study.sh: ${#names[@]} settings for $# summaries" >&2; exit 1; }
    mkdir -p "$(dirname "$out")"
    {
        echo "# one row per setting and summary key (pipelines/summary.sh: errors of the kind named)"
        echo "# setting key value err kind"
        k=0
        for f in "$@"; do
            awk -v s="${names[$k]}" '!/^#/ && NF == 4 { print s, $0 }' "$f"
            k=$((k + 1))
        done
    } > "$out.tmp"
    mv "$out.tmp" "$out"
    ;;
cells)
    table=$1 root=$2 base_samples=$3
    shift 3
    for s in "$@"; do
        # A setting's own samples, or the base's (which may be another study's folder:
        # only its ensemble samples sNN, of the size of the first, count).
        dir=$root/$s/samples
        [ -d "$dir" ] || dir=$base_samples
        n=$(awk '$1 == "n" { print $2; exit }' "$(ls "$dir"/s*.info | head -1)")
        awk -v n="$n" -v d="$(cat "$root/$s/dmax.txt")" '$1 == "n" { same = ($2 == n) } $1 == "cell" && same { c += sqrt($2 * $3); k++ }
            END { printf "%s cell_over_Dmax %.6g %.3g none\n", n, c / k / d, 0 }' "$dir"/s*.info
    done > "$table.cells"
    cat "$table.cells" >> "$table"
    rm -f "$table.cells"
    ;;
wide)
    in=$1 out=$2 base=$3
    mkdir -p "$(dirname "$out")"
    awk -v base="$base" '
        /^#/ { next }
        # The counts and the resolution of the band, and where a null ratio peaks, stay in
        # the summaries; the table keeps the numbers a reader compares.
        $2 ~ /^band_maps|_below_|_resolution|max_ratio_L_over_Dmax$/ { next }
        { if (!($1 in seen)) { seen[$1] = 1; order[++nv] = $1 }
          if (!($2 in kseen)) { kseen[$2] = 1; keys[++nk] = $2 }
          v[$1, $2] = $3; e[$1, $2] = $4; kind[$1, $2] = $5 }
        END {
            nv_kinds = "^(unconstrained|none|rejected|lower-bound|upper-bound)$"   # not a value with an error
            print "# make systematics: the study (base scale " base ") with one choice changed per row;"
            print "# every summary key with its error (pipelines/summary.sh; fit_* rows refit the baseline"
            print "# means, their other keys are the baseline'"'"'s). The last column names the keys whose"
            print "# number that is not a value with an error (not bounded, a bound, a rejected fit)."
            h = "# variant"; for (j = 1; j <= nk; j++) h = h " " keys[j] " " keys[j] "_err"; print h " unconstrained"
            for (i = 1; i <= nv; i++) {
                s = order[i]; line = s; u = ""
                for (j = 1; j <= nk; j++) {
                    k = keys[j]
                    line = line " " ((s, k) in v ? v[s, k] " " e[s, k] : "none none")
                    if (kind[s, k] ~ /^(unconstrained|none|rejected|lower-bound|upper-bound)$/) u = u (u == "" ? "" : ",") k
                }
                print line " " (u == "" ? "-" : u)
            }
            print ""
            print "# shifts from the baseline: (variant - baseline) / sqrt(err^2 + err_baseline^2), for"
            print "# the keys with errors (the variants share the baseline'"'"'s samples: the shifts of"
            print "# correlated estimates, a conservative scale; u: unconstrained in either)"
            h = "# variant"; for (j = 1; j <= nk; j++) h = h " " keys[j]; print h
            b = order[1]
            for (i = 2; i <= nv; i++) {
                s = order[i]; line = s
                for (j = 1; j <= nk; j++) {
                    k = keys[j]
                    if (kind[s, k] ~ nv_kinds || kind[b, k] ~ nv_kinds) { line = line " u"; continue }
                    if (!((s, k) in v) || !((b, k) in v) || v[s, k] == "none" || v[b, k] == "none") { line = line " none"; continue }
                    se = sqrt(e[s, k] ^ 2 + e[b, k] ^ 2)
                    line = line " " (se > 0 ? sprintf("%.2f", (v[s, k] - v[b, k]) / se) : "none")
                }
                print line
            }
        }' "$in" > "$out.tmp"
    mv "$out.tmp" "$out"
    ;;
plot)
    kind=$1 dir=$2 xname=$3 root=$4 title=$5
    dat=$root/plot/$kind
    mkdir -p "$dat"
    # One file per key: 'x value err label' (x: the setting, or its rank when the
    # settings are not all numbers; label: the setting; err -1: unconstrained).
    awk -v dat="$dat" -v fss="$([ "$kind" = fss ] && echo 1 || echo 0)" '
        /^#/ { next }
        { if (!($1 in rank)) { rank[$1] = ++n; name[n] = $1; if ($1 !~ /^[-+0-9.eE]+$/) text = 1 }
          v[$1, $2] = $3; e[$1, $2] = $4; k[$1, $2] = $5; keys[$2] = 1 }
        END {
            for (key in keys) {
                f = dat "/" key ".dat"; printf "" > f
                for (i = 1; i <= n; i++) {
                    s = name[i]
                    if (!((s, key) in v) || v[s, key] == "none") continue
                    x = fss ? v[s, "cell_over_Dmax"] : (text ? i : s)
                    # a bound, the optimum of a rejected fit, a parameter not bounded: no error bar
                    err = k[s, key] ~ /^(unconstrained|none|rejected|lower-bound|upper-bound)$/ ? -1 : e[s, key]
                    print x, v[s, key], err, s > f
                }
                close(f)
            }
        }' "$dir/summary.txt"
    textual=$(awk '!/^#/ && $1 !~ /^[-+0-9.eE]+$/ { t = 1 } END { print t + 0 }' "$dir/summary.txt")
    case $kind in sweep) size='w=14; h=6.5' ;; fss) size='w=11; h=6.5' ;; *) size='w=12; h=9' ;; esac
    . "$here/draw.sh"
    draw "$dir" "$kind" "$kind.gp" "$dat" "xname='$xname'; textual=$textual; title='$title'; $size"
    ;;
*)
    echo "study.sh: unknown command '$cmd' (collect, cells, wide, plot)" >&2
    exit 2
    ;;
esac
