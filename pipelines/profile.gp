# The profiles of one collapse (gran-collapse --profile FILE): chi2 = N (S - S_min) / (2 B)
# against each fitted parameter, the others minimised, with the one- and two-sigma levels
# 1 and 4, so that a reader sees whether a minimum is a valley, a notch or an edge.
# After common.gp, with prof = the profile file (default dir.'/profile.txt') and
# optionally title; one panel per parameter (rho, nu, and ec when fitted).
# Standalone: gnuplot -e "fmt='png'; out='p.png'; prof='p.txt'" pipelines/common.gp pipelines/profile.gp
if (!exists("prof")) prof = dir.'/profile.txt'
if (!exists("title")) title = ''
stats prof u 1 nooutput
n = STATS_blocks
names = "ρ ν ε_c"
set multiplot layout 1, n title title
set ylabel "χ² − χ²_{min}   (units of 2 max(1, χ²/dof))"
set logscale y
set yrange [0.01:*]
set key top center
do for [i = 0:n-1] {
    set xlabel word(names, i + 1)
    plot prof index i u 1:($3 > 0.01 ? $3 : 0.01) w l lw 1.5 lc rgb '#3b0f70' t 'profile', \
         1 w l dt 2 lc rgb '#de4968' t '1σ', 4 w l dt 3 lc rgb '#de4968' t '2σ'
    set ylabel ''
}
unset multiplot
