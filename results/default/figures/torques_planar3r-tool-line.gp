set terminal pngcairo size 900,900 enhanced font 'DejaVu Sans,10'
set output 'torques_planar3r-tool-line.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set multiplot layout 3,1 title 'planar3r-tool-line: torques' noenhanced
set xlabel 't [s]'
set ylabel 'τ [N·m]'
set key outside right
set yrange [-144:144]
set title 'ε² = 0 (time-optimal), bangbang' noenhanced
plot 'data/torques_planar3r-tool-line_0.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 'data/torques_planar3r-tool-line_0.dat' u 1:3 w l lw 2 lc 2 t 'τ_2', 'data/torques_planar3r-tool-line_0.dat' u 1:4 w l lw 2 lc 3 t 'τ_3', 120 w l dt 2 lc 1 notitle, -120 w l dt 2 lc 1 notitle, 50 w l dt 2 lc 2 notitle, -50 w l dt 2 lc 2 notitle, 15 w l dt 2 lc 3 notitle, -15 w l dt 2 lc 3 notitle
set title 'ε² = 0.001, pmp' noenhanced
plot 'data/torques_planar3r-tool-line_0.001.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 'data/torques_planar3r-tool-line_0.001.dat' u 1:3 w l lw 2 lc 2 t 'τ_2', 'data/torques_planar3r-tool-line_0.001.dat' u 1:4 w l lw 2 lc 3 t 'τ_3', 120 w l dt 2 lc 1 notitle, -120 w l dt 2 lc 1 notitle, 50 w l dt 2 lc 2 notitle, -50 w l dt 2 lc 2 notitle, 15 w l dt 2 lc 3 notitle, -15 w l dt 2 lc 3 notitle
set title 'bound multiplier μ, ε² = 0.001, pmp' noenhanced
set ylabel 'μ'
set yrange [-1:1]
plot 'data/torques_planar3r-tool-line_mu.dat' w l lw 2 t 'mu' noenhanced
unset multiplot

unset output
