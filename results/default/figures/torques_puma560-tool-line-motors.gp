set terminal pngcairo size 900,900 enhanced font 'DejaVu Sans,10'
set output 'torques_puma560-tool-line-motors.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set multiplot layout 3,1 title 'puma560-tool-line-motors: torques' noenhanced
set xlabel 't [s]'
set ylabel 'τ [N·m]'
set key outside right
set yrange [-223.68:223.68]
set title 'ε² = 0 (time-optimal), bangbang' noenhanced
plot 'data/torques_puma560-tool-line-motors_0.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 'data/torques_puma560-tool-line-motors_0.dat' u 1:3 w l lw 2 lc 2 t 'τ_2', 'data/torques_puma560-tool-line-motors_0.dat' u 1:4 w l lw 2 lc 3 t 'τ_3', 'data/torques_puma560-tool-line-motors_0.dat' u 1:5 w l lw 2 lc 4 t 'τ_4', 'data/torques_puma560-tool-line-motors_0.dat' u 1:6 w l lw 2 lc 5 t 'τ_5', 'data/torques_puma560-tool-line-motors_0.dat' u 1:7 w l lw 2 lc 6 t 'τ_6', 97.6 w l dt 2 lc 1 notitle, -97.6 w l dt 2 lc 1 notitle, 186.4 w l dt 2 lc 2 notitle, -186.4 w l dt 2 lc 2 notitle, 89.4 w l dt 2 lc 3 notitle, -89.4 w l dt 2 lc 3 notitle, 24.2 w l dt 2 lc 4 notitle, -24.2 w l dt 2 lc 4 notitle, 20.1 w l dt 2 lc 5 notitle, -20.1 w l dt 2 lc 5 notitle, 21.3 w l dt 2 lc 6 notitle, -21.3 w l dt 2 lc 6 notitle
set title 'ε² = 0.001, pmp' noenhanced
plot 'data/torques_puma560-tool-line-motors_0.001.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 'data/torques_puma560-tool-line-motors_0.001.dat' u 1:3 w l lw 2 lc 2 t 'τ_2', 'data/torques_puma560-tool-line-motors_0.001.dat' u 1:4 w l lw 2 lc 3 t 'τ_3', 'data/torques_puma560-tool-line-motors_0.001.dat' u 1:5 w l lw 2 lc 4 t 'τ_4', 'data/torques_puma560-tool-line-motors_0.001.dat' u 1:6 w l lw 2 lc 5 t 'τ_5', 'data/torques_puma560-tool-line-motors_0.001.dat' u 1:7 w l lw 2 lc 6 t 'τ_6', 97.6 w l dt 2 lc 1 notitle, -97.6 w l dt 2 lc 1 notitle, 186.4 w l dt 2 lc 2 notitle, -186.4 w l dt 2 lc 2 notitle, 89.4 w l dt 2 lc 3 notitle, -89.4 w l dt 2 lc 3 notitle, 24.2 w l dt 2 lc 4 notitle, -24.2 w l dt 2 lc 4 notitle, 20.1 w l dt 2 lc 5 notitle, -20.1 w l dt 2 lc 5 notitle, 21.3 w l dt 2 lc 6 notitle, -21.3 w l dt 2 lc 6 notitle
set title 'bound multiplier μ, ε² = 0.001, pmp' noenhanced
set ylabel 'μ'
set yrange [-1:1]
plot 'data/torques_puma560-tool-line-motors_mu.dat' w l lw 2 t 'mu' noenhanced
unset multiplot

unset output
