set terminal pngcairo size 1200,500 enhanced font 'DejaVu Sans,10'
set output 'solver_two-link-velocity.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set multiplot layout 1,2 title 'two-link-velocity: solvers' noenhanced
set xtics ('0' 0, '0.001' 1) rotate by -45
set xlabel 'ε²'
set xrange [-0.5:2-0.5]
set logscale y
set format y '10^{%L}'
set key top left
set ylabel 'solve time [s]'
set title 'solve time vs ε² (solved cases)'
plot 'data/solver_two-link-velocity_solve_time_s_bangbang.dat' w lp lw 2 pt 1 lc 1 t 'bangbang' noenhanced, 'data/solver_two-link-velocity_solve_time_s_ipopt.dat' w lp lw 2 pt 2 lc 2 t 'ipopt' noenhanced, 'data/solver_two-link-velocity_solve_time_s_dp.dat' w lp lw 2 pt 5 lc 5 t 'dp' noenhanced, 'data/solver_two-link-velocity_solve_time_s_nlopt.dat' w lp lw 2 pt 6 lc 6 t 'nlopt' noenhanced, 'data/solver_two-link-velocity_solve_time_s_toppra.dat' w lp lw 2 pt 7 lc 7 t 'toppra' noenhanced
set key below
set ylabel 'cost / best feasible cost - 1'
set title 'cost gap vs ε², feasible cases (gaps below 1e-09 drawn at it)'
plot 'data/solver_two-link-velocity_gap_bangbang.dat' w lp lw 2 pt 1 lc 1 t 'bangbang' noenhanced, 'data/solver_two-link-velocity_gap_ipopt.dat' w lp lw 2 pt 2 lc 2 t 'ipopt' noenhanced, 'data/solver_two-link-velocity_gap_dp.dat' w lp lw 2 pt 5 lc 5 t 'dp' noenhanced, 'data/solver_two-link-velocity_gap_nlopt.dat' w lp lw 2 pt 6 lc 6 t 'nlopt' noenhanced, 'data/solver_two-link-velocity_gap_toppra.dat' w lp lw 2 pt 7 lc 7 t 'toppra' noenhanced
unset multiplot

unset output
