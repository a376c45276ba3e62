set terminal pngcairo size 960,600 font 'sans,11'
set output 'convergence.png'
set datafile missing '?'
set title 'Best gains in the population per generation (training cases)'
set xlabel 'generation'
set ylabel 'gain (%)'
set grid
set key top left
plot 'convergence.dat' using 1:2 with linespoints pt 7 lw 2 title 'best EXT gain', \
     'convergence.dat' using 1:3 with linespoints pt 5 lw 2 title 'best ATE gain'
