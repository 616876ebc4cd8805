set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,10'
set output 'phase_puma560-urdf-joint-spline.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set title 'puma560-urdf-joint-spline: phase plane, method ipopt-time' noenhanced
set xlabel 's [rad]'
set ylabel 'ds/dt [rad/s]'
set yrange [0:15.2589]
set key top right
plot 'data/phase_puma560-urdf-joint-spline_mvc.dat' w l lw 2 dt 2 lc rgb '#cc0000' t 'MVC', \
  'data/phase_puma560-urdf-joint-spline_0.dat' w l lw 3 lc rgb 'black' t 'time-optimal (ε²=0)', \
  'data/phase_puma560-urdf-joint-spline_0.001.dat' w l lw 1.5 lc rgb '#1f77b4' t 'ε²=0.001'
unset output
