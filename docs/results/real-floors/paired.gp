# The cdp seeker minus each baseline, start by start, from paired.dat (written by cdp-sim).
# Restyle freely and redraw with:  gnuplot paired.gp   (in this folder)
set encoding utf8
set terminal pngcairo size 2820,520 font ",11"
set output 'paired.png'
set termoption noenhanced
set multiplot layout 1,2 title "Mean paired difference in steps to catch, 95% bootstrap interval (below 0: the cdp seeker catches sooner)"
set grid ytics
set xtics rotate by -30 nomirror
set xrange [-0.6:10.6]
unset key
set title "cdp - distance"
set ylabel 'steps'
plot 'paired.dat' index 0 using 1:3:4:5:xtic(2) with yerrorbars pt 7 ps 1.3 lw 2 lc rgb '#2166ac', \
     0 with lines lt -1 lw 1.5  # the zero line, inside the axis's range whatever the data
set title "cdp - random"
set ylabel 'steps'
plot 'paired.dat' index 1 using 1:3:4:5:xtic(2) with yerrorbars pt 7 ps 1.3 lw 2 lc rgb '#2166ac', \
     0 with lines lt -1 lw 1.5  # the zero line, inside the axis's range whatever the data
unset multiplot
