# Figure 5: collapse of the divergence curves, y = ⟨|δε_v|⟩ L^ρ (normalised by the
# mesh row) against x = L Δ^ν, Δ = (ε_c − ε_1)/ε_c, with the fitted exponents.
stats dir.'/collapsed.dat' nooutput
nb = STATS_blocks
set logscale xy
set palette @magma
set cbrange [0:1.25]
unset colorbox
set format x '10^{%L}'
# The curves' key outside on the right and the fit's numbers under the frame: a
# rejected collapse's curves run anywhere, so no corner of the frame is safe.
set key outside right top font ',9'
set bmargin 8
set label 1 sprintf("%s\nε_c = ε_{cv} = %.4g\n%s", fit, ec, errs) at screen 0.45, screen 0.11 center font ',9'
set xlabel 'L Δ^{ν_v}'
set ylabel '⟨|δε_v|⟩ L^{ρ_v}'
set title 'collapse of the divergence curves' font ',10'
plot for [i=0:nb-1] dir.'/collapsed.dat' index i u 3:($6 > 0.5 ? $4 : NaN):5 w yerrorlines pt 7 ps 0.6 lc palette frac (nb > 1 ? 0.85*i/(nb-1.0) : 0) \
     title (word(du, i + 1) eq '1' ? sprintf('Δ = %.2g', real(word(dl, i + 1))) : ''), \
     for [i=0:nb-1] dir.'/collapsed.dat' index i u 3:($6 > 0.5 ? NaN : $4):5 w yerrorlines pt 6 ps 0.6 dt 2 lc rgb '#888888' \
     title (word(du, i + 1) eq '1' ? '' : sprintf('Δ = %.2g, not fitted', real(word(dl, i + 1))))
