# make sweep: the study's headline numbers against one parameter (xname), one panel
# each (the saturation length L*_sat, the sweep's main result, among them), with their errors (an unconstrained exponent: an open circle, no bar).
# dir holds KEY.dat files 'x value err label'; textual = 1 when the settings are names.
set multiplot layout 2, 4 title title font ',11'
stats dir.'/eps_cv.dat' u 1 nooutput
if (textual) { set xrange [0.5:STATS_max + 0.5] } else { set logscale x; set format x '%g'; set xrange [STATS_min / 1.6:STATS_max * 1.6] }
set xlabel xname
set xtics noenhanced
unset key
keys = 'Lsat_over_Dmax eps_cv eps_peak eps_cs rho_v nu_v rho_s nu_s'
labels = 'L*_{sat}/D_{max} ε_{cv} ε_{peak} ε_{cs} ρ_v ν_v ρ_s ν_s'
do for [i=1:8] {
    f = dir.'/'.word(keys, i).'.dat'
    set ylabel word(labels, i)
    # a key no setting measured (all none): an empty panel that says so
    if (system('test -s '.f.' && echo 1') ne '1') {
        set label 9 'not measured' at graph 0.5, graph 0.5 center
        set yrange [0:1]; plot NaN notitle; unset label 9; set autoscale y
    } else {
        if (textual) {
            plot f u 1:($3 < 0 ? NaN : $2):3:xtic(4) w yerrorbars pt 7 ps 0.9 lc rgb '#b2182b', f u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 1.6 lc rgb '#b2182b'
        } else {
            plot f u 1:($3 < 0 ? NaN : $2):3 w yerrorlines pt 7 ps 0.9 lc rgb '#b2182b', f u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 1.6 lc rgb '#b2182b'
        }
    }
}
unset multiplot
