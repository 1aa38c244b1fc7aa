# Figure 4: (a) the multi-scale divergence ⟨|δε_v|⟩(L) normalised by its mesh-scale
# value, at the stages up to eps_cv (ensemble mean ± standard error); (b) those
# stages on the eps_v curve; (c) the divergence map at eps_cv (one sample).
set multiplot layout 1,3 margins 0.06,0.9,0.13,0.92 spacing 0.08,0
stats dir.'/norm.dat' nooutput
nb = STATS_blocks
set logscale xy
set key top right
set xlabel 'L / D_{max}'
set ylabel '⟨|δε_v|⟩(L) / ⟨|δε_v|⟩_{mesh}'
set title '(a) divergence across scales' font ',10'
set palette @magma
set cbrange [0:1]
unset colorbox
plot for [i=0:nb-1] dir.'/norm.dat' index i u 1:2:3 w yerrorlines pt 7 ps 0.6 lc palette frac (nb > 1 ? 0.85*i/(nb-1.0) : 0) \
     title sprintf('Δ = %s', word(deltas, i + 1))
unset logscale
set autoscale
set key bottom center   # the empty corner under the ε_v maximum
set xlabel 'ε_1'
set ylabel 'ε_v'
set title '(b) the stages on the ε_v curve' font ',10'
set arrow 1 from ecv, graph 0 to ecv, graph 1 nohead dt 2 lc rgb '#1b7837'
set xrange [0:2*ecv]
plot dir.'/mean.dat' u 1:2 w l lw 1.5 lc rgb '#006d2c' title 'ε_v', \
     dir.'/stages.dat' u 1:2:(0.85*column(0)/(nb > 1 ? nb-1.0 : 1)) w p pt 7 ps 1.2 lc palette title 'stages', \
     NaN w l dt 2 lc rgb '#1b7837' title sprintf('ε_{cv} = %.4g', ecv)
unset arrow 1
unset grid
unset key
set size ratio -1
set autoscale
set xlabel 'x'
set ylabel 'y'
set title '(c) divergence map at ε_{cv}' font ',10'
set palette @diverging
set cbrange [-cbmax:cbmax]
set cblabel 'δε_v'
set format cb '%.1e'
set colorbox
mapfile = dir.'/map.dat'
@map_range
plot mapfile @map_using @map_style
unset multiplot
