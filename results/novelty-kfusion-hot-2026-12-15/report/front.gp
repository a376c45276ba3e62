set terminal pngcairo size 960,600 font 'sans,11'
set output 'front.png'
set datafile missing '?'
set title 'Run 4 (novelty): valid individuals on the training cases (95 beyond -100 % not shown)'
set xrange [-106.541:37.370]
set yrange [-105.589:17.359]
set xlabel 'mean EXT gain (%)'
set ylabel 'mean ATE gain (%)'
set grid
set key outside right
plot 'front-all.dat' using 1:2 with points pt 7 ps 0.6 lc rgb '#999999' title 'valid individuals', \
     'front.dat' using 1:2 with linespoints pt 7 ps 1.2 lw 2 lc rgb '#d62728' title 'Pareto front', \
     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'reference', \
     'front-chosen.dat' using 1:2 with points pt 6 ps 2.5 lw 2 lc rgb '#1f77b4' title 'chosen', \
     'front-chosen.dat' using 1:2:3 with labels offset 2,1 notitle
0 0
e
