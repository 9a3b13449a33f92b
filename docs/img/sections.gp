# Poincare sections gamma1 = 0 (upwards) of the Kovalevskaya top beside a generic top at the same
# energy H* = 2 and zero area integral, two families of starts for each top (docs/sweeps.md),
# from four `chetayev section` runs: kov1, kov2, gen1, gen2 name their section.csv files.
# gnuplot -e "kov1='..'; kov2='..'; gen1='..'; gen2='..'; out='sections.svg'" sections.gp
set terminal svg size 1100,540 dynamic font 'Helvetica,13'
set output out
set datafile separator ','
set datafile columnheaders
set multiplot layout 1,2
set xlabel 'q'
set ylabel 'r'
set size ratio -1
set xrange [-1.9:1.9]
set yrange [-1.9:1.9]
unset key
unset colorbox
set palette rgb 33,13,10
set cbrange [0:55]
set title 'Kovalevskaya top I = (2, 2, 1): every orbit on a curve (integrable)' font ',12'
plot kov1 using 'q':'r':'cell' with points pt 7 ps 0.12 palette, \
     kov2 using 'q':'r':(column('cell') + 30) with points pt 7 ps 0.12 palette
set title 'generic top I = (2, 1.6, 1): islands in a chaotic sea' font ',12'
plot gen1 using 'q':'r':'cell' with points pt 7 ps 0.12 palette, \
     gen2 using 'q':'r':(column('cell') + 30) with points pt 7 ps 0.12 palette
unset multiplot
