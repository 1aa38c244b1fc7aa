# The null test: the multi-scale curves of figures 4 and 6 (solid) and the same
# after reshuffling the triangles' gradients among the triangles (dashed, open):
# the shuffled curves lose the scaling and fall like uncorrelated noise. Below, the
# same as a number: measured / reshuffled per level with its bootstrap error over
# samples (gran-null); 1 means no correlation at that scale.
set multiplot layout 2,2 margins 0.08,0.97,0.07,0.95 spacing 0.1,0.14
set logscale xy
set palette @magma
set cbrange [0:1.25]
unset colorbox
set key bottom left font ',8'
set xlabel 'L / D_{max}'
set ylabel '⟨|δε_v|⟩(L) / ⟨|δε_v|⟩_{mesh}'
set title 'divergence: measured and reshuffled' font ',10'
plot for [i=0:ndiv-1] dir.'/div-cg.dat' index i u 1:2:3 w yerrorlines pt 7 ps 0.5 lc palette frac (ndiv > 1 ? 0.85*i/(ndiv-1.0) : 0) notitle, \
     for [i=0:ndiv-1] dir.'/div-null.dat' index i u 1:2:3 w yerrorlines pt 6 ps 0.5 dt 2 lc palette frac (ndiv > 1 ? 0.85*i/(ndiv-1.0) : 0) notitle, \
     NaN w lp pt 7 lc rgb 'black' title 'measured', NaN w lp pt 6 dt 2 lc rgb 'black' title 'reshuffled'
set ylabel '⟨δγ⟩(L) / ⟨δγ⟩_{mesh}'
set title 'shear: measured and reshuffled' font ',10'
plot for [i=0:nshear-1] dir.'/shear-cg.dat' index i u 1:2:3 w yerrorlines pt 7 ps 0.5 lc palette frac (nshear > 1 ? 0.85*i/(nshear-1.0) : 0) notitle, \
     for [i=0:nshear-1] dir.'/shear-null.dat' index i u 1:2:3 w yerrorlines pt 6 ps 0.5 dt 2 lc palette frac (nshear > 1 ? 0.85*i/(nshear-1.0) : 0) notitle, \
     NaN w lp pt 7 lc rgb 'black' title 'measured', NaN w lp pt 6 dt 2 lc rgb 'black' title 'reshuffled'
# Ratios: linear in R, the stages in the colours above (dark: far from the critical
# stage, light: close to it), a small horizontal offset per stage to keep bars apart.
unset logscale y
set key top left font ',8'
set ylabel 'measured / reshuffled'
set title 'divergence: ratio per scale (bootstrap error over samples)' font ',10'
plot 1 w l lc rgb '#888888' lw 1.5 title 'R = 1: uncorrelated', \
     for [i=0:ndiv-1] dir.'/div-ratio.dat' index i u ($1*(1+0.03*(i-ndiv/2.0))):2:3 w yerrorlines pt 7 ps 0.5 lc palette frac (ndiv > 1 ? 0.85*i/(ndiv-1.0) : 0) notitle
set title 'shear: ratio per scale (bootstrap error over samples)' font ',10'
plot 1 w l lc rgb '#888888' lw 1.5 title 'R = 1: uncorrelated', \
     for [i=0:nshear-1] dir.'/shear-ratio.dat' index i u ($1*(1+0.03*(i-nshear/2.0))):2:3 w yerrorlines pt 7 ps 0.5 lc palette frac (nshear > 1 ? 0.85*i/(nshear-1.0) : 0) notitle
unset multiplot
