# The heavy top's MEGNO map over initial rates at fixed energy, from `chetayev sweep ... --measure
# megno` (CSV given as csv=...): <Y> near 2 is regular (quasi-periodic), larger is chaotic.
# gnuplot -e "csv='sweep.csv'; out='heavy-top-megno.svg'" megno.gp
set terminal svg size 720,600 dynamic font 'Helvetica,13'
set output out
set datafile separator ','
set xlabel 'initial p / q'
set ylabel 'initial r / q'
set cblabel 'MEGNO <Y> at T = 200'
set cbrange [0:16]
set palette defined (0 '#1a3d8f', 2 '#3f8fd9', 3 '#f2f2f2', 6 '#f0a030', 16 '#b01010')
set size ratio -1
set title 'generic heavy top, H* = 3: regular islands (<Y> near 2) in a chaotic sea' noenhanced
set xrange [-2.07:2.07]
set yrange [-2.07:2.07]
plot csv skip 1 using 1:2:10 with image notitle
