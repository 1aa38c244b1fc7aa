# Figure 1: the macroscopic response, tau and eps_v against eps_1 (ensemble mean,
# the band is one standard error), eps_cv and the peak marked, and the stages of
# the later figures: divergence stages (circles), shear stages (triangles), the
# three large windows of fig2 (shaded).
set multiplot layout 2,1 margins 0.12,0.97,0.08,0.97 spacing 0,0.04
set xrange [0:*]
set autoscale xfixmax
unset xlabel
set format x ''
set ylabel 'τ = (σ_1 − σ_3)/σ_3'
# Keys and labels in the empty corners: below the τ plateau on the right (the peak's
# label is at the bottom), and under the ε_v curve.
set key right center
set arrow 1 from epeak, graph 0 to epeak, graph 1 nohead dt 2 lc rgb '#b2182b'
set label 1 sprintf('peak ε_1 = %.4g ± %.2g', epeak, epeake) at epeak, graph 0.1 offset 0.5,0 font ',9' tc rgb '#b2182b'
do for [k=0:2] {
    a = real(system(sprintf("sed -n %dp '%s/windows.dat'", k + 1, dir)))
    set object k + 1 rect from a, graph 0 to a + bigw, graph 1 fc rgb (k % 2 ? '#e0e0f0' : '#d0d0e8') fs solid 0.6 noborder behind
}
plot dir.'/mean.dat' u 1:($4-$5):($4+$5) w filledcurves lc rgb '#c6dbef' notitle, \
     '' u 1:4 w l lw 1.5 lc rgb '#08519c' title 'τ (ensemble mean)', \
     dir.'/stages.dat' u ($4 == 1 ? $1 : NaN):3 w p pt 9 ps 1.3 lc rgb '#b2182b' title 'shear stages (figs 6, null)', \
     NaN w boxes fc rgb '#d0d0e8' title 'large windows (fig 2)'
unset object 1; unset object 2; unset object 3
set format x '%g'
set xlabel 'ε_1'
set ylabel 'ε_v'
set key top right
set arrow 1 from ecv, graph 0 to ecv, graph 1 nohead dt 2 lc rgb '#1b7837'
set label 1 sprintf('ε_{cv} = %.4g ± %.2g', ecv, ecve) at ecv, graph 0.1 offset 0.5,0 font ',9' tc rgb '#1b7837'
set label 2 errs at graph 0.3, graph 0.15 font ',8'
plot dir.'/mean.dat' u 1:($2-$3):($2+$3) w filledcurves lc rgb '#c7e9c0' notitle, \
     '' u 1:2 w l lw 1.5 lc rgb '#006d2c' title 'ε_v (ensemble mean)', \
     dir.'/stages.dat' u ($4 == 0 ? $1 : NaN):2 w p pt 7 ps 1.1 lc rgb '#1b7837' title 'divergence stages (figs 4, 5)'
unset multiplot
