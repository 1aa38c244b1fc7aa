# Figure 3: the coarse-graining on a 2 500-grain sample. Left: grains, their
# non-affine displacements (arrows, scaled) and the nested cells of levels 1-4
# (the whole cell is level 0). Right: the coarse-grained means at each level
# against the cell scale L.
set multiplot layout 1,2 margins 0.06,0.97,0.1,0.9 spacing 0.1,0
set size ratio -1
unset key
unset grid
set xrange [x0:x0 + lx]
set yrange [y0:y0 + ly]
set xlabel 'x / D_{min}'
set ylabel 'y / D_{min}'
set title sprintf('non-affine displacement over δε_w at ε_1 = %g (×%.3g)', eps, scale) font ',10'
# Nested cells: level k splits the cell into 2^k x 2^k; thinner lines deeper.
do for [k=1:4] {
    n = 2**k
    do for [i=1:n-1] {
        set arrow from x0 + i*lx/n, y0 to x0 + i*lx/n, y0 + ly nohead front lw (5 - k) * 0.6 lc rgb '#b2182b'
        set arrow from x0, y0 + i*ly/n to x0 + lx, y0 + i*ly/n nohead front lw (5 - k) * 0.6 lc rgb '#b2182b'
    }
}
plot dir.'/grains.dat' u 1:2:3 w circles fc rgb '#e8e8e8' fs solid 1.0 border lc rgb '#bbbbbb', \
     '' u 1:2:($4*scale):($5*scale) w vectors head size 0.4,20 filled lw 1.2 lc rgb '#08306b'
unset arrow
set size noratio
set autoscale
set logscale xy
set format y '10^{%L}'
set format x '%g'
set grid
set key bottom left
set xlabel 'L / D_{min}'
set ylabel 'coarse-grained mean'
set title 'the same window at every level (mesh: W = 0)' font ',10'
plot dir.'/cg.dat' u 3:4 w lp pt 7 lc rgb '#1b7837' title '⟨|δε_v|⟩', \
     '' u 3:5 w lp pt 5 lc rgb '#b2182b' title '⟨δγ⟩', \
     '' u 3:5:($1 < 0 ? 'mesh' : sprintf('k = %d', $1)) w labels offset 0,1 font ',8' notitle
unset multiplot
