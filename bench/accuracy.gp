# Error of the macroscopic curve against run time, from bench/results/accuracy.txt.
#   gnuplot -c bench/accuracy.gp TABLE OUT.png
table = ARG1
out = ARG2
spread = real(system(sprintf("awk '/sample-to-sample spread/{for(i=1;i<=NF;i++) if ($i==\"tau\") print $(i+1)}' %s", table)))
set terminal pngcairo size 1000,700 font ",11"
set output out
set logscale xy
set xlabel "CPU time to reach eps1 = 1 % (s, summed over the samples)"
set ylabel "RMS error of tau against the reference"
set key outside right
set grid
set title "Run time against error (labels: dt factor / inertial number)"
set arrow from graph 0, first spread to graph 1, first spread nohead dt 2 lc rgb "red"
set label "sample-to-sample spread" at graph 0.02, first spread*1.15 tc rgb "red"
plot table u ((strcol(1) eq "gear" && $3 == 5e-5 && strcol(4) eq "default" && strcol(5) eq "default" && $9 > 0) ? $7 : 1/0):9:2 w lp pt 7 t "Gear, dt sweep", \
     '' u ((strcol(1) eq "verlet") && $9 > 0 ? $7 : 1/0):9:2 w lp pt 5 t "Verlet, dt sweep", \
     '' u ((strcol(1) eq "gear" && $3 > 5e-5) ? $7 : 1/0):9:3 w lp pt 9 t "Gear dt 0.1, inertial sweep", \
     '' u ((strcol(1) eq "gear" && $3 == 5e-5 && strcol(4) eq "default" && strcol(5) eq "default" && $9 > 0) ? $7 : 1/0):9:2 w labels offset 1,0.7 font ",8" notitle, \
     '' u ((strcol(1) eq "gear" && $3 > 5e-5) ? $7 : 1/0):9:3 w labels offset 1,-0.7 font ",8" notitle
