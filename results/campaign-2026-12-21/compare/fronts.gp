set terminal pngcairo size 960,600 font 'sans,11'
set output 'fronts.png'
set datafile missing '?'
set xrange [-15.660:92.688]
set yrange [-107.474:56.950]
set title 'Pareto fronts of the runs (training cases) (75 beyond -100 % not shown)'
set xlabel 'mean EXT gain (%)'
set ylabel 'mean ATE gain (%)'
set grid
set key outside right
plot 'fronts.dat' index 0 using 1:2 with linespoints pt 7 lw 2 title 'novelty seed 1 (novelty-1)', \
     'fronts.dat' index 1 using 1:2 with linespoints pt 7 lw 2 title 'objective seed 1 (objective-1)', \
     'fronts.dat' index 2 using 1:2 with linespoints pt 7 lw 2 title 'local seed 1 (local-1)', \
     'fronts.dat' index 3 using 1:2 with linespoints pt 7 lw 2 title 'map-elites seed 1 (map-elites-1)', \
     'fronts.dat' index 4 using 1:2 with linespoints pt 7 lw 2 title 'random seed 1 (random-1)', \
     'fronts.dat' index 5 using 1:2 with linespoints pt 7 lw 2 title 'sweep seed 1 (sweep-1)', \
     'fronts.dat' index 6 using 1:2 with linespoints pt 7 lw 2 title 'novelty seed 2 (novelty-2)', \
     'fronts.dat' index 7 using 1:2 with linespoints pt 7 lw 2 title 'objective seed 2 (objective-2)', \
     'fronts.dat' index 8 using 1:2 with linespoints pt 7 lw 2 title 'local seed 2 (local-2)', \
     'fronts.dat' index 9 using 1:2 with linespoints pt 7 lw 2 title 'map-elites seed 2 (map-elites-2)', \
     'fronts.dat' index 10 using 1:2 with linespoints pt 7 lw 2 title 'random seed 2 (random-2)', \
     'fronts.dat' index 11 using 1:2 with linespoints pt 7 lw 2 title 'sweep seed 2 (sweep-2)', \
     'fronts.dat' index 12 using 1:2 with linespoints pt 7 lw 2 title 'novelty seed 3 (novelty-3)', \
     'fronts.dat' index 13 using 1:2 with linespoints pt 7 lw 2 title 'objective seed 3 (objective-3)', \
     'fronts.dat' index 14 using 1:2 with linespoints pt 7 lw 2 title 'local seed 3 (local-3)', \
     'fronts.dat' index 15 using 1:2 with linespoints pt 7 lw 2 title 'map-elites seed 3 (map-elites-3)', \
     'fronts.dat' index 16 using 1:2 with linespoints pt 7 lw 2 title 'random seed 3 (random-3)', \
     'fronts.dat' index 17 using 1:2 with linespoints pt 7 lw 2 title 'sweep seed 3 (sweep-3)', \
     'fronts.dat' index 18 using 1:2 with linespoints pt 7 lw 2 title 'novelty seed 4 (novelty-4)', \
     'fronts.dat' index 19 using 1:2 with linespoints pt 7 lw 2 title 'objective seed 4 (objective-4)', \
     'fronts.dat' index 20 using 1:2 with linespoints pt 7 lw 2 title 'local seed 4 (local-4)', \
     'fronts.dat' index 21 using 1:2 with linespoints pt 7 lw 2 title 'map-elites seed 4 (map-elites-4)', \
     'fronts.dat' index 22 using 1:2 with linespoints pt 7 lw 2 title 'random seed 4 (random-4)', \
     'fronts.dat' index 23 using 1:2 with linespoints pt 7 lw 2 title 'sweep seed 4 (sweep-4)', \
     'fronts.dat' index 24 using 1:2 with linespoints pt 7 lw 2 title 'novelty seed 5 (novelty-5)', \
     'fronts.dat' index 25 using 1:2 with linespoints pt 7 lw 2 title 'objective seed 5 (objective-5)', \
     'fronts.dat' index 26 using 1:2 with linespoints pt 7 lw 2 title 'local seed 5 (local-5)', \
     'fronts.dat' index 27 using 1:2 with linespoints pt 7 lw 2 title 'map-elites seed 5 (map-elites-5)', \
     'fronts.dat' index 28 using 1:2 with linespoints pt 7 lw 2 title 'random seed 5 (random-5)', \
     'fronts.dat' index 29 using 1:2 with linespoints pt 7 lw 2 title 'sweep seed 5 (sweep-5)', \
     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'hypervolume reference point'
0.0000 -10.0000
e
