set terminal pngcairo size 1200,600 font 'sans,10'
set output 'member-005-pipelines.png'
set title 'Member 005: cost per frame of each pipeline, reference against variant'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set ylabel 'cost per frame (million weighted line executions)'
set yrange [0:*]
set grid ytics
set key top right
set xtics rotate by -45 nomirror
set bmargin 7
plot 'member-005-pipelines.dat' using 2:xtic(1) title 'reference (median)' lc rgb '#999999', \
     '' using 3 title 'variant' lc rgb '#d62728'
