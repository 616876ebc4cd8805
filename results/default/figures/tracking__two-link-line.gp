set terminal pngcairo size 1100,420 font ',10'
set output 'tracking__two-link-line.png'
set multiplot layout 1,2
set grid
set xlabel 't [s]'
set ylabel 'tip speed [m/s]'
set title 'tip speed: reference (dashed) and tracked'
plot 'tracking__two-link-line__to.dat' u 1:4 w l dt 2 lc rgb 'black' t 'ε² = 0 reference', 'tracking__two-link-line__to.dat' u 1:3 w l lc rgb 'black' t 'ε² = 0 tracked', 'tracking__two-link-line__te.dat' u 1:4 w l dt 2 lc rgb '#d62728' t 'ε² = 0.005 reference', 'tracking__two-link-line__te.dat' u 1:3 w l lc rgb '#d62728' t 'ε² = 0.005 tracked'
set ylabel 'tip error [mm]'
set title 'tip tracking error'
plot 'tracking__two-link-line__to.dat' u 1:2 w l lc rgb 'black' t 'ε² = 0', 'tracking__two-link-line__te.dat' u 1:2 w l lc rgb '#d62728' t 'ε² = 0.005'
unset multiplot
set output 'tracking__two-link-line_torques.png'
set multiplot layout 1,2
set ylabel 'τ [N·m]'
set title 'ε² = 0: commanded (solid) and reference (dashed) torques'
plot 'tracking__two-link-line__to_tau.dat' u 1:2 w l lc rgb '#1f77b4' t 'joint 1', 'tracking__two-link-line__to_tau.dat' u 1:3 w l dt 2 lc rgb '#1f77b4' notitle, 'tracking__two-link-line__to_tau.dat' u 1:4 w l lc rgb '#ff7f0e' t 'joint 2', 'tracking__two-link-line__to_tau.dat' u 1:5 w l dt 2 lc rgb '#ff7f0e' notitle
set title 'ε² = 0.005: commanded (solid) and reference (dashed) torques'
plot 'tracking__two-link-line__te_tau.dat' u 1:2 w l lc rgb '#1f77b4' t 'joint 1', 'tracking__two-link-line__te_tau.dat' u 1:3 w l dt 2 lc rgb '#1f77b4' notitle, 'tracking__two-link-line__te_tau.dat' u 1:4 w l lc rgb '#ff7f0e' t 'joint 2', 'tracking__two-link-line__te_tau.dat' u 1:5 w l dt 2 lc rgb '#ff7f0e' notitle
unset multiplot
