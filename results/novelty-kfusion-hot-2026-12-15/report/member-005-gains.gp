set terminal pngcairo size 960,600 font 'sans,11'
set output 'member-005-gains.png'
set title 'Member 005: gain per case (dashed: mean EXT gain, training; dotted: held out)'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set ylabel 'gain (%)'
set grid ytics
set key top right
set xtics nomirror
set xzeroaxis lt -1
set bmargin 4
set arrow from graph 0, first 9.1813 to graph 1, first 9.1813 nohead dt 2 lw 2 lc rgb '#1f77b4'
set arrow from graph 0, first 9.2746 to graph 1, first 9.2746 nohead dt 3 lw 2 lc rgb '#2ca02c'
plot 'member-005-gains.dat' using 2:xtic(1) title 'EXT gain' lc rgb '#1f77b4', \
     '' using 3 title 'ATE gain' lc rgb '#ff7f0e'
