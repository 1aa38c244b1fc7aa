# The spatial autocorrelation of the fluctuation field (issue 26). For each stage S of
# the word list `stages`, in `dir`:
#   corr-S.txt  gran-corr --length-unit D_MAX --tag eps1=S --summary xi-S.txt TRIANGLES...
#               (columns r C C_err lags n eps1; r in D_max)
#   xi.txt      cat of the xi-S.txt summaries, tagged --tag eps1=S --tag delta=D:
#               columns xi xi_err found bin cell level n n_xi eps1 delta
# Left: C(r) per stage, the 1/e level dotted. Right: xi against Delta, open triangles
# where C never fell to 1/e (found = 0: xi is a lower bound, half the cell), the bin
# width dashed (a xi below it is not resolved).
# Run: gnuplot -e "fmt='png'; out='fig-corr.png'; dir='DIR'; stages='...'; rmax=6" \
#              pipelines/common.gp pipelines/fig-corr.gp
n = words(stages)
if (!exists("rmax")) rmax = 6   # the r range of the left panel, in D_max
set multiplot layout 1,2 margins 0.08,0.98,0.1,0.9 spacing 0.09
set palette @magma
set cbrange [0:1.25]
unset colorbox
frac(i) = n > 1 ? 0.85 * (i - 1) / (n - 1.0) : 0
set xlabel 'r / D_{max}'
set ylabel 'C(r)'
set key top right font ',8'
set title 'autocorrelation of the divergence fluctuation' font ',10'
stats dir.'/xi.txt' u 4 nooutput
bin = STATS_max
set xrange [0:rmax]
plot exp(-1) w l dt 3 lc rgb '#555555' title '1/e', 0 w l lc rgb '#aaaaaa' notitle, \
     for [i=1:n] dir.'/corr-'.word(stages, i).'.txt' u 1:2:3 w yerrorlines pt 7 ps 0.4 lc palette frac frac(i) \
         title 'ε_1 = '.word(stages, i)
# Linear in Δ, so that the critical stage Δ = 0 itself is shown (and the largest Δ
# clear of the frame).
stats dir.'/xi.txt' u 10 nooutput
set xrange [-0.05:STATS_max * 1.08 + 0.02]
set yrange [0:*]
set xlabel 'Δ = (ε_{cv} − ε_1) / ε_{cv}'
set ylabel 'ξ / D_{max}'
set key bottom right font ',8'   # below the bin line: the points lie above it
set title 'correlation length (C = 1/e) against Δ' font ',10'
plot dir.'/xi.txt' u ($3 == 1 ? $10 : NaN):1:2 w yerrorbars pt 7 ps 0.8 lc rgb '#8c2981' title 'ξ (error over samples)', \
     dir.'/xi.txt' u ($3 == 0 ? $10 : NaN):1 w p pt 8 ps 1.2 lc rgb '#8c2981' title 'lower bound (C > 1/e to L/2)', \
     bin w l dt 2 lc rgb '#555555' title 'bin width (map resolution)'
unset multiplot
