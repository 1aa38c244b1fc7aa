# Figure 7: the multi-scale shear at ε_cs for windows δε_w from 5·10^{-6} to
# 2.4·10^{-3} (log-spaced), each normalised by its mesh-scale value.
stats dir.'/norm.dat' nooutput
nb = STATS_blocks
set logscale xy
set palette @magma
set cbrange [0:1.25]
unset colorbox
set key bottom right
set xlabel 'L / D_{max}'
set ylabel '⟨δγ⟩(L) / ⟨δγ⟩_{mesh}'
set title sprintf("shear at ε_1 = %.4g for several strain windows (the shear fit: %s)", ecs, csnote) font ',10'
plot for [i=0:nb-1] dir.'/norm.dat' index i u 1:2:3 w yerrorlines pt 7 ps 0.6 lc palette frac (nb > 1 ? 0.85*i/(nb-1.0) : 0) \
     title sprintf('δε_w = %s', word(windows, i + 1))
