set terminal pngcairo size 960,600 font 'sans,11'
set output 'convergence.png'
set style fill transparent solid 0.2 noborder
set title 'Best EXT gain at no accuracy loss (training cases): median and interquartile band'
set xlabel 'evaluations'
set xrange [0:167]
set ylabel 'best EXT gain (%)'
set grid
set key outside right
plot 'convergence.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
     'convergence.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'local (median of 5)', \
     'convergence.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
     'convergence.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'map-elites (median of 5)', \
     'convergence.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
     'convergence.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'novelty (median of 5)', \
     'convergence.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
     'convergence.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'objective (median of 5)', \
     'convergence.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, \
     'convergence.dat' index 4 using 1:2 with lines lw 2 lc 5 title 'random (median of 5)', \
     'convergence.dat' index 5 using 1:3:4 with filledcurves lc 6 notitle, \
     'convergence.dat' index 5 using 1:2 with lines lw 2 lc 6 title 'sweep (median of 5)'
