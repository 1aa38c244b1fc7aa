# Sourced by plot.sh and study.sh (which set `here`, the pipelines folder).
# draw OUTDIR NAME SCRIPT DATADIR 'VAR=VALUE; ...': OUTDIR/NAME.png and NAME.pdf from
# common.gp and SCRIPT, written through temporaries so a failed plot leaves no figure.
draw() {
    local outdir=$1 name=$2 script=$3 data=$4 vars=$5 fmt
    for fmt in png pdf; do
        gnuplot -e "fmt='$fmt'; out='$outdir/.$name.tmp.$fmt'; dir='$data'; $vars" \
            "$here/common.gp" "$here/$script"
        # Cairo stamps the PDF with its creation time; a fixed date of the same
        # length (the cross-reference offsets stay valid) makes reruns byte-identical.
        if [ "$fmt" = pdf ]; then
            LC_ALL=C perl -pi -e 's{/CreationDate \(D:\d{14}Z\)}{/CreationDate (D:20000101000000Z)}g' "$outdir/.$name.tmp.pdf"
        fi
        mv "$outdir/.$name.tmp.$fmt" "$outdir/$name.$fmt"
    done
}
