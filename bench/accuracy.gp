# Errors against run time, from bench/results/accuracy.txt: the RMS error of tau
# (left) and the shift of the contraction peak eps_cv (right), with the
# sample-to-sample spread of the same quantity as a dashed line.
#   gnuplot -c bench/accuracy.gp TABLE OUT.png
table = ARG1
spread(key) = real(system(sprintf("awk '/sample-to-sample spread/{for(i=1;i<=NF;i++) if ($i==\"%s\") print $(i+1)}' %s", key, table)))
set terminal pngcairo size 1400,600 font ",11" noenhanced
set output ARG2
set multiplot layout 1,2 title "Run time against error (N 1000, 3 samples, to eps1 = 1 %; labels: dt factor or inertial number)"
set logscale xy
set xlabel "CPU time, summed over the samples (s)"
set grid
set key bottom left
gear(col) = (strcol(1) eq "gear" && $3 == 5e-5 && strcol(4) eq "default" && strcol(5) eq "default" && column(col) > 0)
verlet(col) = (strcol(1) eq "verlet" && column(col) > 0)
inertial(col) = (strcol(1) eq "gear" && $3 > 5e-5 && column(col) > 0)
do for [panel = 1:2] {
    col = panel == 1 ? 9 : 11
    key = panel == 1 ? "tau" : "eps_cv"
    s = spread(key)
    set ylabel panel == 1 ? "RMS error of tau" : "shift of eps_cv"
    unset arrow; unset label
    set arrow from graph 0, first s to graph 1, first s nohead dt 2 lc rgb "red"
    set label "sample-to-sample spread" at graph 0.55, first s*1.2 tc rgb "red"
    plot table u (gear(col) ? $7 : 1/0):col w p pt 7 ps 1.3 t "Gear, dt factor", \
         '' u (gear(col) ? $7 : 1/0):col:2 w labels offset 0,0.9 font ",8" tc rgb "dark-violet" notitle, \
         '' u (verlet(col) ? $7 : 1/0):col w p pt 5 ps 1.3 t "Verlet, dt factor", \
         '' u (verlet(col) ? $7 : 1/0):col:2 w labels offset 0,-0.9 font ",8" tc rgb "dark-green" notitle, \
         '' u (inertial(col) ? $7 : 1/0):col w p pt 9 ps 1.3 t "Gear 0.1, inertial number", \
         '' u (inertial(col) ? $7 : 1/0):col:3 w labels offset 1.5,0 font ",8" tc rgb "blue" notitle
}
unset multiplot
