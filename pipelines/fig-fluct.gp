# Raw and fluctuation multi-scale curves per stage (issue 26). For each stage S of the
# word list `stages` (e.g. stages = '0.0025 0.0028 0.0031'), two gran-mean outputs in `dir`:
#   raw-S.txt    gran-mean --tag eps1=S  over the samples' gran-cg tables
#   fluct-S.txt  the same over gran-cg --subtract-mean tables
#   null-S.txt   (optional, when null = 1) over gran-cg --subtract-mean --shuffle SEED tables
# columns level W L div div_err shear shear_err n eps1 (gran-cg's default fields).
# dmax: D_max, the length unit. A grey dash-dotted line of slope -1 through the last
# stage's finest coarse-grained fluctuation point is the uncorrelated expectation (the
# mean of N ∝ L^2 independent values falls as L^-1). Panel (c): the fluctuation's power
# law over the middle scales against Δ (fluct-slopes.txt: delta rho rho_err chi2_dof Lmin
# Lmax, pipelines/fluct_slopes.sh), the uncorrelated value 1 dashed.
# Run: gnuplot -e "fmt='png'; out='fig-fluct.png'; dir='DIR'; stages='...'; dmax=3" \
#              pipelines/common.gp pipelines/fig-fluct.gp
if (!exists("null")) null = 0
n = words(stages)
set multiplot layout 1,3 margins 0.06,0.98,0.1,0.9 spacing 0.07
set logscale xy
set palette @magma
set cbrange [0:1.25]
unset colorbox
set format y '10^{%T}'
set xlabel 'L / D_{max}'
set key bottom left font ',8'
frac(i) = n > 1 ? 0.85 * (i - 1) / (n - 1.0) : 0
f(k) = dir.'/'.k.'-'.word(stages, i).'.txt'
# Reference L^-1 through the finest coarse-grained level of the last stage's fluctuation.
ref = dir.'/fluct-'.word(stages, n).'.txt'
stats ref u 1 nooutput
kmax = STATS_max
stats ref u ($1 == kmax ? $3 / dmax : NaN) nooutput
x1 = STATS_max
stats ref u ($1 == kmax ? $4 : NaN) nooutput
y1d = STATS_max
stats ref u ($1 == kmax ? $6 : NaN) nooutput
y1s = STATS_max
# The reshuffled fluctuation curves, drawn only with null = 1.
null_div = null ? "for [i=1:n] f('null') u ($3/dmax):4 w l dt 3 lc palette frac frac(i) notitle," : ""
null_shear = null ? "for [i=1:n] f('null') u ($3/dmax):6 w l dt 3 lc palette frac frac(i) notitle," : ""
null_key = null ? ", NaN w l dt 3 lc rgb 'black' title 'fluctuation, reshuffled'" : ""
set ylabel '⟨|δε_v|⟩(L)'
set title '(a) divergence: raw (filled) and fluctuation (open)' font ',10'
plot for [i=1:n] f('raw') u ($3/dmax):4:5 w yerrorlines pt 7 ps 0.5 lc palette frac frac(i) title 'ε_1 = '.word(stages, i), \
     for [i=1:n] f('fluct') u ($3/dmax):4:5 w yerrorlines pt 6 ps 0.6 dt 2 lc palette frac frac(i) notitle, \
     @null_div \
     (x > 0.9 * x1 ? y1d * x1 / x : NaN) w l lc rgb '#777777' dt 4 lw 2.5 title 'L^{-1} (uncorrelated)'
set ylabel '⟨δγ⟩(L)'
set title '(b) shear: raw (filled) and fluctuation (open)' font ',10'
plot for [i=1:n] f('raw') u ($3/dmax):6:7 w yerrorlines pt 7 ps 0.5 lc palette frac frac(i) notitle, \
     for [i=1:n] f('fluct') u ($3/dmax):6:7 w yerrorlines pt 6 ps 0.6 dt 2 lc palette frac frac(i) notitle, \
     @null_shear \
     (x > 0.9 * x1 ? y1s * x1 / x : NaN) w l lc rgb '#777777' dt 4 lw 2.5 title 'L^{-1}', \
     NaN w lp pt 7 lc rgb 'black' title 'raw', NaN w lp pt 6 dt 2 lc rgb 'black' title 'fluctuation' @null_key
# (c) linear in Δ, so that the critical stage Δ = 0 itself is shown.
unset logscale
set format y '% h'
stats dir.'/fluct-slopes.txt' u 5 nooutput
lmin = STATS_min
stats dir.'/fluct-slopes.txt' u 6 nooutput
lmax = STATS_max
stats dir.'/fluct-slopes.txt' u 1 nooutput
set xrange [-0.05:STATS_max * 1.08 + 0.02]
set yrange [0:1.2]
set xlabel 'Δ = (ε_{cv} − ε_1) / ε_{cv}'
set ylabel 'ρ of the divergence fluctuation'
set key bottom right font ',8'
set title sprintf('(c) its power law over L = %.2g–%.3g D_{max}', lmin, lmax) font ',10'
if (!exists("nrho")) nrho = 1
if (nrho == 0) set label 1 "not measured: fewer than three scales\nfrom 1.5 D_{max} to a quarter of the cell" at graph 0.5, graph 0.5 center font ',9'
plot dir.'/fluct-slopes.txt' u 1:2:3 w yerrorbars pt 7 ps 0.8 lc rgb '#8c2981' title 'ρ (fit of ⟨|δε_v|⟩ ∝ L^{-ρ})', \
     1 w l dt 2 lc rgb '#555555' title 'uncorrelated (ρ = 1)'
unset label 1
unset multiplot
