# The null test: the multi-scale curves of figures 4 and 6 (solid) and the same
# after reshuffling the triangles' gradients among the triangles (dashed, open):
# the shuffled curves lose the scaling and fall like uncorrelated noise.
set multiplot layout 1,2 margins 0.08,0.97,0.12,0.9 spacing 0.1,0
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
unset multiplot
