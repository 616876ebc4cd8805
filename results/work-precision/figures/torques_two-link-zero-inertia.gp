set terminal pngcairo size 900,900 enhanced font 'DejaVu Sans,10'
set output 'torques_two-link-zero-inertia.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set multiplot layout 3,1 title 'two-link-zero-inertia: torques' noenhanced
set xlabel 't [s]'
set ylabel 'τ [N·m]'
set key outside right
set yrange [-48:48]
set title 'ε² = 0 (time-optimal), bangbang rtol=1e-10' noenhanced
plot 'data/torques_two-link-zero-inertia_0.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 'data/torques_two-link-zero-inertia_0.dat' u 1:3 w l lw 2 lc 2 t 'τ_2', 40 w l dt 2 lc 1 notitle, -40 w l dt 2 lc 1 notitle, 20 w l dt 2 lc 2 notitle, -20 w l dt 2 lc 2 notitle
set title 'ε² = 1e-05, ipopt-time N=400' noenhanced
plot 'data/torques_two-link-zero-inertia_1e-05.dat' u 1:2 w l lw 2 lc 1 t 'τ_1', 'data/torques_two-link-zero-inertia_1e-05.dat' u 1:3 w l lw 2 lc 2 t 'τ_2', 40 w l dt 2 lc 1 notitle, -40 w l dt 2 lc 1 notitle, 20 w l dt 2 lc 2 notitle, -20 w l dt 2 lc 2 notitle
set title 'bound multiplier μ, ε² = 1e-05, ipopt-time N=400' noenhanced
set ylabel 'μ'
set yrange [*:*]
plot 'data/torques_two-link-zero-inertia_mu1_upper.dat' w l lw 2 t 'μ1 (s̈ upper)' noenhanced, 'data/torques_two-link-zero-inertia_mu2_lower.dat' w l lw 2 t 'μ2 (s̈ lower)' noenhanced
unset multiplot

unset output
