set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,10'
set output 'perf_profile.png'
set datafile missing 'NaN'
set grid lc rgb '#dddddd'
set key box opaque
set title 'performance profile of solve time (Dolan–Moré), 8 cases'
set logscale x 2
set xrange [1:11849.7]
set yrange [0:1.05]
set xlabel 'τ: solve time / fastest solve time of the case'
set ylabel 'fraction of cases solved within τ'
set key bottom right
plot 'data/perf_profile_bangbang_rtol_0.0001.dat' w steps lw 2 lc 1 t 'bangbang rtol=0.0001' noenhanced, 'data/perf_profile_bangbang_rtol_1e-06.dat' w steps lw 2 lc 2 t 'bangbang rtol=1e-06' noenhanced, 'data/perf_profile_bangbang_rtol_1e-08.dat' w steps lw 2 lc 3 t 'bangbang rtol=1e-08' noenhanced, 'data/perf_profile_bangbang_rtol_1e-10.dat' w steps lw 2 lc 4 t 'bangbang rtol=1e-10' noenhanced, 'data/perf_profile_bangbang_rtol_1e-12.dat' w steps lw 2 lc 5 t 'bangbang rtol=1e-12' noenhanced, 'data/perf_profile_pmp_rtol_0.0001.dat' w steps lw 2 lc 6 t 'pmp rtol=0.0001' noenhanced, 'data/perf_profile_pmp_rtol_1e-06.dat' w steps lw 2 lc 7 t 'pmp rtol=1e-06' noenhanced, 'data/perf_profile_pmp_rtol_1e-08.dat' w steps lw 2 lc 8 t 'pmp rtol=1e-08' noenhanced, 'data/perf_profile_pmp_rtol_1e-10.dat' w steps lw 2 lc 9 t 'pmp rtol=1e-10' noenhanced, 'data/perf_profile_pmp_rtol_1e-12.dat' w steps lw 2 lc 10 t 'pmp rtol=1e-12' noenhanced, 'data/perf_profile_ipopt_N_50.dat' w steps lw 2 lc 11 t 'ipopt N=50' noenhanced, 'data/perf_profile_ipopt_N_100.dat' w steps lw 2 lc 12 t 'ipopt N=100' noenhanced, 'data/perf_profile_ipopt_N_200.dat' w steps lw 2 lc 13 t 'ipopt N=200' noenhanced, 'data/perf_profile_ipopt_N_400.dat' w steps lw 2 lc 14 t 'ipopt N=400' noenhanced, 'data/perf_profile_ipopt_N_800.dat' w steps lw 2 lc 15 t 'ipopt N=800' noenhanced, 'data/perf_profile_ipopt_N_1600.dat' w steps lw 2 lc 16 t 'ipopt N=1600' noenhanced, 'data/perf_profile_ipopt-time_N_25.dat' w steps lw 2 lc 17 t 'ipopt-time N=25' noenhanced, 'data/perf_profile_ipopt-time_N_50.dat' w steps lw 2 lc 18 t 'ipopt-time N=50' noenhanced, 'data/perf_profile_ipopt-time_N_100.dat' w steps lw 2 lc 19 t 'ipopt-time N=100' noenhanced, 'data/perf_profile_ipopt-time_N_200.dat' w steps lw 2 lc 20 t 'ipopt-time N=200' noenhanced, 'data/perf_profile_ipopt-time_N_400.dat' w steps lw 2 lc 21 t 'ipopt-time N=400' noenhanced, 'data/perf_profile_dp_stages_50.dat' w steps lw 2 lc 22 t 'dp stages=50' noenhanced, 'data/perf_profile_dp_stages_100.dat' w steps lw 2 lc 23 t 'dp stages=100' noenhanced, 'data/perf_profile_dp_stages_200.dat' w steps lw 2 lc 24 t 'dp stages=200' noenhanced, 'data/perf_profile_dp_stages_400.dat' w steps lw 2 lc 25 t 'dp stages=400' noenhanced

unset output
