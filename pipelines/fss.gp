# make fss: the lengths and the exponents against the cell edge L / D_max, one point
# per system size (a tick at each), with their errors (an exponent that is not a
# measurement, a rejected fit, a bound or unconstrained: no bar, ringed by an open circle).
set multiplot layout 2, 2 title title font ',11'
stats dir.'/cell_over_Dmax.dat' u 1 nooutput
set logscale x
set xrange [STATS_min / 1.4:STATS_max * 1.4]
# A tick at each system size (its cell edge), none between.
nsize = STATS_records
set xtics () nomirror
unset mxtics
do for [i=0:nsize-1] {
    stats dir.'/cell_over_Dmax.dat' every ::i::i u 1 nooutput
    set xtics add (sprintf('%.3g', STATS_min) STATS_min)
}
set offsets 0, 0, graph 0.05, graph 0.05
set xlabel 'cell edge L / D_{max}'
set key top left
d = dir.'/'
set ylabel 'length / D_{max}'
set logscale y
plot d.'Lsat_over_Dmax.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 7 lc rgb '#b2182b' t 'L*_{sat} (shear)', \
     d.'band_width_over_Dmax.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 5 lc rgb '#2166ac' t 'band width (FWHM)', \
     d.'cell_over_Dmax.dat' u 1:($2/2) w l dt 2 lc rgb '#888888' t 'L / 2'
unset logscale y
set ylabel 'ρ'
plot d.'rho_v.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 7 lc rgb '#b2182b' t 'ρ_v', \
     d.'rho_v.dat' u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 2 lc rgb '#b2182b' notitle, \
     d.'rho_s.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 5 lc rgb '#2166ac' t 'ρ_s', \
     d.'rho_s.dat' u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 2 lc rgb '#2166ac' notitle
set ylabel 'ν'
set key top center   # the top left holds the smallest size's ν_s
set label 1 'ringed: not a measurement (a rejected fit, a bound or unconstrained)' at graph 0.98, graph 0.06 right font ',8'
plot d.'nu_v.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 7 lc rgb '#b2182b' t 'ν_v', \
     d.'nu_v.dat' u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 2 lc rgb '#b2182b' notitle, \
     d.'nu_s.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 5 lc rgb '#2166ac' t 'ν_s', \
     d.'nu_s.dat' u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 2 lc rgb '#2166ac' notitle
unset label 1
set key top left
set ylabel 'strain'
plot d.'eps_cv.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 7 lc rgb '#b2182b' t 'ε_{cv}', \
     d.'eps_peak.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 5 lc rgb '#2166ac' t 'ε_{peak}', \
     d.'eps_cs.dat' u 1:2:($3 < 0 ? 0 : $3) w yerrorlines pt 9 lc rgb '#4d9221' t 'ε_{cs}', \
     d.'eps_cs.dat' u 1:($3 < 0 ? $2 : NaN) w p pt 6 ps 2 lc rgb '#4d9221' notitle
unset multiplot
