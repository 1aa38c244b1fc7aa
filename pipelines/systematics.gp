# make systematics: the exponents and the null-test ratios per variant (one choice
# changed from the baseline, the first point), with their errors; the baseline's
# value is the dashed line. An unconstrained exponent: an open circle, no bar.
set multiplot layout 3, 2 title title font ',11'
set xrange [0.5:*]
set offsets 0, 0.5, graph 0.05, graph 0.05
set xtics rotate by 35 right font ',8' noenhanced
set ytics font ',8'
set format y '%.3g'
unset key
keys = 'rho_v nu_v rho_s nu_s null_div_max_ratio null_shear_max_ratio'
labels = 'ρ_v ν_v ρ_s ν_s "null ratio, divergence (max)" "null ratio, shear (max)"'
do for [i=1:6] {
    f = dir.'/'.word(keys, i).'.dat'
    set ylabel word(labels, i)
    # a key no setting measured (all none): an empty panel that says so
    if (system('test -s '.f.' && echo 1') ne '1') {
        set label 9 'not measured' at graph 0.5, graph 0.5 center
        set yrange [0:1]; plot NaN notitle; unset label 9; set autoscale y
    } else {
        stats f u 2 every ::0::0 nooutput
        base = STATS_min
        set ylabel word(labels, i)
        # open circles: unconstrained (no error bar: the data do not bound it)
        plot f u 1:($3 < 0 ? NaN : $2):3:xtic(4) w yerrorbars pt 7 ps 0.9 lc rgb '#b2182b', \
             f u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 1.6 lc rgb '#b2182b', base w l dt 2 lc rgb '#888888'
    }
}
unset multiplot
