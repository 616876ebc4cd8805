set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,10'
set output 'perf_profile.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set title 'performance profile of solve time (Dolan–Moré), 54 cases, accuracy 0.001'
set logscale x 2
set xrange [1:387.84]
set yrange [0:1.05]
set xlabel 'τ: solve time / fastest solve time of the case'
set ylabel 'fraction of cases solved within τ'
set key bottom right
plot 'data/perf_profile_bangbang.dat' w steps lw 2 lc 1 t 'bangbang' noenhanced, 'data/perf_profile_ipopt.dat' w steps lw 2 lc 2 t 'ipopt' noenhanced, 'data/perf_profile_ipopt-time.dat' w steps lw 2 lc 3 t 'ipopt-time' noenhanced, 'data/perf_profile_pmp.dat' w steps lw 2 lc 4 t 'pmp' noenhanced, 'data/perf_profile_dp.dat' w steps lw 2 lc 5 t 'dp' noenhanced, 'data/perf_profile_nlopt.dat' w steps lw 2 lc 6 t 'nlopt' noenhanced, 'data/perf_profile_toppra.dat' w steps lw 2 lc 7 t 'toppra' noenhanced

unset output
