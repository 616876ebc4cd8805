set terminal pngcairo size 1200,500 enhanced font 'DejaVu Sans,10'
set output 'tradeoff_two-link-velocity.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set multiplot layout 1,2 title 'two-link-velocity: the time-energy trade-off' noenhanced
set xtics ('0' 0, '0.001' 1) rotate by -45
set xlabel 'ε²'
set xrange [-0.5:2-0.5]
set ylabel 'motion time [s]'
set key top left
set title 'motion time vs ε²'
plot 'data/tradeoff_two-link-velocity_motion_time_bangbang.dat' w lp lw 2 pt 1 lc 1 t 'bangbang' noenhanced, 'data/tradeoff_two-link-velocity_motion_time_ipopt.dat' w lp lw 2 pt 2 lc 2 t 'ipopt' noenhanced, 'data/tradeoff_two-link-velocity_motion_time_dp.dat' w lp lw 2 pt 5 lc 5 t 'dp' noenhanced, 'data/tradeoff_two-link-velocity_motion_time_nlopt.dat' w lp lw 2 pt 6 lc 6 t 'nlopt' noenhanced, 'data/tradeoff_two-link-velocity_motion_time_toppra.dat' w lp lw 2 pt 7 lc 7 t 'toppra' noenhanced
set xtics auto norotate
set xrange [*:*]
set xlabel 'motion time [s]'
set ylabel 'energy ∫τ^Tτ dt [(N·m)²·s]'
set logscale xy
set title 'energy vs motion time (one point per ε², log-log)'
set key top right
plot 'data/tradeoff_two-link-velocity_energy_bangbang.dat' w lp lw 2 pt 1 lc 1 t 'bangbang' noenhanced, 'data/tradeoff_two-link-velocity_energy_ipopt.dat' w lp lw 2 pt 2 lc 2 t 'ipopt' noenhanced, 'data/tradeoff_two-link-velocity_energy_dp.dat' w lp lw 2 pt 5 lc 5 t 'dp' noenhanced, 'data/tradeoff_two-link-velocity_energy_nlopt.dat' w lp lw 2 pt 6 lc 6 t 'nlopt' noenhanced, 'data/tradeoff_two-link-velocity_energy_toppra.dat' w lp lw 2 pt 7 lc 7 t 'toppra' noenhanced
unset multiplot

unset output
