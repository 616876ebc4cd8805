set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,10'
set output 'phase_point-mass.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set title 'point-mass: phase plane, method ipopt-time' noenhanced
set xlabel 's [m]'
set ylabel 'ds/dt [m/s]'
set yrange [0:3.55988]
set key top right
plot 'data/phase_point-mass_0.dat' w l lw 3 lc rgb 'black' t 'time-optimal (ε²=0)', \
  'data/phase_point-mass_1e-06.dat' w l lw 1.5 lc rgb '#1f77b4' t 'ε²=1e-06', \
  'data/phase_point-mass_1e-05.dat' w l lw 1.5 lc rgb '#ff7f0e' t 'ε²=1e-05', \
  'data/phase_point-mass_5.8e-05.dat' w l lw 1.5 lc rgb '#2ca02c' t 'ε²=5.8e-05', \
  'data/phase_point-mass_0.0001.dat' w l lw 1.5 lc rgb '#d62728' t 'ε²=0.0001', \
  'data/phase_point-mass_0.001.dat' w l lw 1.5 lc rgb '#9467bd' t 'ε²=0.001', \
  'data/phase_point-mass_0.005.dat' w l lw 1.5 lc rgb '#8c564b' t 'ε²=0.005', \
  'data/phase_point-mass_0.01.dat' w l lw 1.5 lc rgb '#e377c2' t 'ε²=0.01', \
  'data/phase_point-mass_0.1.dat' w l lw 1.5 lc rgb '#7f7f7f' t 'ε²=0.1', \
  'data/phase_point-mass_1.dat' w l lw 1.5 lc rgb '#bcbd22' t 'ε²=1'
unset output
