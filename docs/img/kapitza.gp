# The Kapitza top's stability map: largest tilt over the run from `chetayev sweep` (CSV given as
# csv=...), with the averaged (Kapitza) criterion of the spinning inverted top,
#     a^2 / Omega^2 > 2 A g / (M l) - C^2 r^2 / (2 M^2 l^2) = 24.525 - 0.5,
# for A = 1.25, C = 0.5, M = l = 1, g = 9.81, r = 2 (scenes/vibrating_support.ini).
# gnuplot -e "csv='sweep.csv'; out='kapitza.svg'" kapitza.gp
set terminal svg size 720,560 dynamic font 'Helvetica,13'
set output out
set datafile separator ','
set xlabel 'support frequency {/Symbol W} (rad/s)'
set ylabel 'acceleration amplitude a (1/s^2)'
set cblabel 'largest tilt from upright (rad)'
set cbrange [0:3.1416]
set palette rgb 33,13,10
set key bottom right box opaque
set xrange [45:255]
set yrange [-35:1635]
crit(x) = sqrt(2 * 1.25 * 9.81 - 0.5**2 * 2**2 / 2) * x
plot csv skip 1 using 2:1:9 with image notitle, \
     crit(x) with lines lw 3 lc rgb 'white' title 'Kapitza: a / {/Symbol W} = 4.90'
