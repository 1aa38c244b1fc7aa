# Figure 6: (a) the multi-scale shear ⟨δγ⟩(L) normalised by its mesh-scale value at
# the stages up to the peak (curves past saturation dashed grey, left out of the
# fit); (b) their collapse with the fitted ρ_s, ν_s, ε_cs; (c) the shear map at ε_cs.
set multiplot layout 1,3 margins 0.05,0.93,0.26,0.93 spacing 0.07,0
stats dir.'/norm.dat' nooutput
nb = STATS_blocks
set logscale xy
set palette @magma
set cbrange [0:1.25]
unset colorbox
set key top right font ',8'
set xlabel 'L / D_{max}'
set ylabel '⟨δγ⟩(L) / ⟨δγ⟩_{mesh}'
set title '(a) shear across scales' font ',10'
issat(i) = real(word(eps, i + 1)) >= sat
plot for [i=0:nb-1] dir.'/norm.dat' index i u 1:(issat(i) ? NaN : $2):3 w yerrorlines pt 7 ps 0.6 \
     lc palette frac (nb > 1 ? 0.85*i/(nb-1.0) : 0) title (issat(i) ? '' : sprintf('Δ_{peak} = %s', word(deltas, i + 1))), \
     for [i=0:nb-1] dir.'/norm.dat' index i u 1:(issat(i) ? $2 : NaN):3 w yerrorlines pt 6 ps 0.6 dt 2 \
     lc rgb '#888888' title (issat(i) ? sprintf('Δ_{peak} = %s, past saturation', word(deltas, i + 1)) : '')
stats dir.'/collapsed.dat' nooutput
nc = STATS_blocks
set xlabel 'L Δ^{ν_s}'
set ylabel '⟨δγ⟩ L^{ρ_s}'
set title '(b) collapse of the unsaturated curves' font ',10'
# Wide ranges of L Δ^ν (a large ν_s) need powers of ten on the axis.
set format x '10^{%L}'
# The curves' key and the fit's numbers under panel (b): a collapse that fails (or a
# negative rho_s) runs anywhere in the frame, so no corner is safe. The curves left
# out of the fit are drawn grey without a key entry (panel (a) names them).
set key at screen 0.34, screen 0.18 left top maxrows 4 font ',8'
set label 1 sprintf("%s\n%s", fit, errs) at screen 0.53, screen 0.155 left font ',8'
plot for [i=0:nc-1] dir.'/collapsed.dat' index i u 3:($6 > 0.5 ? $4 : NaN):5 w yerrorlines pt 7 ps 0.6 lc palette frac (nc > 1 ? 0.85*i/(nc-1.0) : 0) \
     title (word(du, i + 1) eq '1' ? sprintf('Δ = %.2g', real(word(dl, i + 1))) : ''), \
     for [i=0:nc-1] dir.'/collapsed.dat' index i u 3:($6 > 0.5 ? NaN : $4):5 w yerrorlines pt 6 ps 0.6 dt 2 lc rgb '#888888' \
     notitle
set format x '% h'
unset label 1
unset logscale
unset grid
unset key
set size ratio -1
set autoscale
set xlabel 'x'
set ylabel 'y'
set title sprintf('(c) shear map at ε_1 = %.4g (the fit'."'".'s ε_{cs})', ec) font ',10'
set cbrange [0:cbmax]
set colorbox
set cblabel 'δγ'
mapfile = dir.'/map.dat'
@map_range
plot mapfile @map_using @map_style
unset multiplot
