# Fig. 5 of "Planning with Critical Decision Points", from fig5.dat (written by cdp-sim).
# Restyle freely and redraw with:  gnuplot fig5.gp   (in this folder)
set encoding utf8
set terminal pngcairo size 2460,600 font ",11"
set output 'fig5.png'
set termoption noenhanced  # map and method names are shown as written
set title "Mean steps to catch the hider (lower is better)\nover all hider strategies and episodes of each map"
set ylabel "mean steps to catch ± standard error\n(an escape counts as the step limit)"
set style data histograms
set style histogram errorbars gap 2 lw 1.5
set style fill solid 0.85 border -1
set boxwidth 0.9
set grid ytics
set key outside bottom center horizontal
set xtics nomirror
set ytics nomirror
set yrange [0:*]
plot 'fig5.dat' using 2:3:xtic(1) title "cdp", \
     '' using 4:5 title "distance", \
     '' using 6:7 title "random"
