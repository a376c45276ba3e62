set terminal pngcairo size 1300,560 font 'sans,11'
set output 'member-005-render.png'
set multiplot layout 1,2 title 'Member 005: rendered reconstruction, case lr-kt0'
unset border
unset tics
unset key
set size ratio -1
set autoscale fix
set title 'reference'
plot 'render-lr-kt0-reference.png' binary filetype=png with rgbimage
set title 'variant'
plot 'member-005-render-variant.png' binary filetype=png with rgbimage
unset multiplot
