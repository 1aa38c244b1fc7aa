# Figure 2: incremental shear maps over large windows at three successive stages
# around the peak (one sample, one colour scale).
set multiplot layout 1,3 margins 0.04,0.9,0.1,0.88 spacing 0.03,0
set size ratio -1
unset key
unset grid
set palette @magma
set cbrange [0:cbmax]
unset colorbox
set xlabel 'x'
set ylabel 'y'
ws = sprintf('%g %g %g', w0, w1, w2)
do for [i=0:2] {
    e = real(word(ws, i + 1))
    set title sprintf("ε_1 = %.4g → %.4g", e, e + win)
    if (i == 2) { set colorbox user origin 0.92,0.2 size 0.015,0.6; set cblabel sprintf('δγ (δε_w = %g)', win) }
    mapfile = sprintf('%s/map%d.dat', dir, i)
    @map_range
    plot mapfile @map_using @map_style
    unset ylabel
    set format y ''
}
unset multiplot
