set terminal pngcairo size 900,900 enhanced font 'DejaVu Sans,10'
set output 'torques_point-mass.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set multiplot layout 3,1 title 'point-mass: torques' noenhanced
set xlabel 't [s]'
set ylabel 'τ'
set key outside right
set yrange [-12:12]
set title 'ε² = 0 (time-optimal), bangbang' noenhanced
plot 'data/torques_point-mass_0.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 10 w l dt 2 lc 1 notitle, -10 w l dt 2 lc 1 notitle
set title 'ε² = 5.8e-05, ipopt' noenhanced
plot 'data/torques_point-mass_5.8e-05.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 10 w l dt 2 lc 1 notitle, -10 w l dt 2 lc 1 notitle
set title 'bound multiplier μ, ε² = 5.8e-05, ipopt' noenhanced
set ylabel 'μ'
set yrange [*:*]
plot 'data/torques_point-mass_mu1_upper.dat' w l lw 2 t 'μ1 (s̈ upper)' noenhanced, 'data/torques_point-mass_mu2_lower.dat' w l lw 2 t 'μ2 (s̈ lower)' noenhanced
unset multiplot

unset output
