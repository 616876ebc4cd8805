set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,10'
set output 'phase_point-mass.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set title 'point-mass: phase plane, method ipopt-time N=200' noenhanced
set xlabel 's [m]'
set ylabel 'ds/dt [m/s]'
set yrange [0:3.56004]
set key top right
plot 'data/phase_point-mass_0.dat' w l lw 3 lc rgb 'black' t 'time-optimal (ε²=0)', \
  'data/phase_point-mass_0.0001.dat' w l lw 1.5 lc rgb '#1f77b4' t 'ε²=0.0001', \
  'data/phase_point-mass_0.01.dat' w l lw 1.5 lc rgb '#ff7f0e' t 'ε²=0.01', \
  'data/phase_point-mass_1.dat' w l lw 1.5 lc rgb '#2ca02c' t 'ε²=1'
unset output
