set terminal pngcairo size 1100,420 font ',10'
set output 'tracking__puma560-tool-line-motors.png'
set multiplot layout 1,2
set grid
set xlabel 't [s]'
set ylabel 'tip speed [m/s]'
set title 'tip speed: reference (dashed) and tracked'
plot 'tracking__puma560-tool-line-motors__to.dat' u 1:4 w l dt 2 lc rgb 'black' t 'ε² = 0 reference', 'tracking__puma560-tool-line-motors__to.dat' u 1:3 w l lc rgb 'black' t 'ε² = 0 tracked', 'tracking__puma560-tool-line-motors__te.dat' u 1:4 w l dt 2 lc rgb '#d62728' t 'ε² = 0.001 reference', 'tracking__puma560-tool-line-motors__te.dat' u 1:3 w l lc rgb '#d62728' t 'ε² = 0.001 tracked'
set ylabel 'tip error [mm]'
set title 'tip tracking error'
plot 'tracking__puma560-tool-line-motors__to.dat' u 1:2 w l lc rgb 'black' t 'ε² = 0', 'tracking__puma560-tool-line-motors__te.dat' u 1:2 w l lc rgb '#d62728' t 'ε² = 0.001'
unset multiplot
set output 'tracking__puma560-tool-line-motors_torques.png'
set multiplot layout 1,2
set ylabel 'τ [N·m]'
set title 'ε² = 0: commanded (solid) and reference (dashed) torques'
plot 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:2 w l lc rgb '#1f77b4' t 'joint 1', 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:3 w l dt 2 lc rgb '#1f77b4' notitle, 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:4 w l lc rgb '#ff7f0e' t 'joint 2', 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:5 w l dt 2 lc rgb '#ff7f0e' notitle, 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:6 w l lc rgb '#2ca02c' t 'joint 3', 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:7 w l dt 2 lc rgb '#2ca02c' notitle, 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:8 w l lc rgb '#d62728' t 'joint 4', 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:9 w l dt 2 lc rgb '#d62728' notitle, 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:10 w l lc rgb '#9467bd' t 'joint 5', 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:11 w l dt 2 lc rgb '#9467bd' notitle, 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:12 w l lc rgb '#8c564b' t 'joint 6', 'tracking__puma560-tool-line-motors__to_tau.dat' u 1:13 w l dt 2 lc rgb '#8c564b' notitle
set title 'ε² = 0.001: commanded (solid) and reference (dashed) torques'
plot 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:2 w l lc rgb '#1f77b4' t 'joint 1', 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:3 w l dt 2 lc rgb '#1f77b4' notitle, 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:4 w l lc rgb '#ff7f0e' t 'joint 2', 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:5 w l dt 2 lc rgb '#ff7f0e' notitle, 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:6 w l lc rgb '#2ca02c' t 'joint 3', 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:7 w l dt 2 lc rgb '#2ca02c' notitle, 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:8 w l lc rgb '#d62728' t 'joint 4', 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:9 w l dt 2 lc rgb '#d62728' notitle, 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:10 w l lc rgb '#9467bd' t 'joint 5', 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:11 w l dt 2 lc rgb '#9467bd' notitle, 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:12 w l lc rgb '#8c564b' t 'joint 6', 'tracking__puma560-tool-line-motors__te_tau.dat' u 1:13 w l dt 2 lc rgb '#8c564b' notitle
unset multiplot
