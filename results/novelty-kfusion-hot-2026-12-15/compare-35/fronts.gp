set terminal pngcairo size 960,600 font 'sans,11'
set output 'fronts.png'
set datafile missing '?'
set xrange [-1.000:18.384]
set yrange [-105.075:6.577]
set title 'Pareto fronts of the runs (training cases) (3 beyond -100 % not shown)'
set xlabel 'mean EXT gain (%)'
set ylabel 'mean ATE gain (%)'
set grid
set key outside right
plot 'fronts.dat' index 0 using 1:2 with linespoints pt 7 lw 2 title 'novelty seed 7 (run 5)', \
     'fronts.dat' index 1 using 1:2 with linespoints pt 7 lw 2 title 'objective seed 7 (run 5)', \
     'fronts.dat' index 2 using 1:2 with linespoints pt 7 lw 2 title 'random seed 7 (run 5)', \
     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'hypervolume reference point'
0.0000 -10.0000
e
