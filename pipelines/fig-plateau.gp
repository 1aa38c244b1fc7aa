# The large-L plateau of the divergence curves against Delta (issue 26, the kinematic
# null). In `dir`:
#   crossover.txt  gran-crossover --y div --allow-none LONG (LONG: the raw divergence
#                  means at every stage, cat of gran-mean --tag eps1=E outputs); columns
#                  eps1 Lstar Lstar_err rho rho_err found saturated Lonset Lonset_err
#                  onset_found plateau plateau_err
#   long.txt       LONG itself (columns level W L div div_err shear shear_err n eps1): its
#                  level-0 rows are the whole cell, the cell's own |δε_v| over the window
# ec: eps_cv (Delta = (ec - eps1) / ec). If the divergence at eps_cv is kinematic, P ∝ Δ
# (the slope of eps_v(eps1) vanishes linearly at its maximum) and P/Δ is flat.
# Run: gnuplot -e "fmt='png'; out='fig-plateau.png'; dir='DIR'; ec=0.0031" \
#              pipelines/common.gp pipelines/fig-plateau.gp
set multiplot layout 1,2 margins 0.09,0.98,0.1,0.9 spacing 0.1
set logscale xy
set format y '10^{%T}'
set xlabel 'Δ = (ε_{cv} − ε_1) / ε_{cv}'
set key top left font ',8'
d(e) = (ec - e) / ec
stats dir.'/long.txt' u ($1 == 0 && d($9) > 0 ? d($9) : NaN) nooutput
set xrange [0.8 * STATS_min:1.25 * STATS_max]
set ylabel 'plateau P of ⟨|δε_v|⟩ (strain over the window)'
set title 'large-L plateau against Δ' font ',10'
plot dir.'/crossover.txt' u ($6 == 1 && d($1) > 0 ? d($1) : NaN):11:12 w yerrorbars pt 7 ps 0.8 lc rgb '#8c2981' title 'fitted plateau (gran-crossover)', \
     dir.'/long.txt' u ($1 == 0 && d($9) > 0 ? d($9) : NaN):4:5 w yerrorbars pt 6 ps 1.8 lc rgb '#de4968' title 'whole cell: |δε_v| of the cell'
unset logscale y
set format y '%.1t·10^{%T}'
stats dir.'/long.txt' u ($1 == 0 && d($9) > 0 ? ($4 + $5) / d($9) : NaN) nooutput
top = STATS_max
stats dir.'/crossover.txt' u ($6 == 1 && d($1) > 0 ? ($11 + $12) / d($1) : NaN) nooutput
top = STATS_max > top ? STATS_max : top
set yrange [0:1.3 * top]
set ylabel 'P / Δ'
set title 'P / Δ: flat if the plateau is kinematic' font ',10'
plot dir.'/crossover.txt' u ($6 == 1 && d($1) > 0 ? d($1) : NaN):($11 / d($1)):($12 / d($1)) w yerrorbars pt 7 ps 0.8 lc rgb '#8c2981' title 'fitted plateau / Δ', \
     dir.'/long.txt' u ($1 == 0 && d($9) > 0 ? d($9) : NaN):($4 / d($9)):($5 / d($9)) w yerrorbars pt 6 ps 1.8 lc rgb '#de4968' title 'whole cell / Δ'
unset multiplot
