# Figures of the speed-against-error study (workflow/bench_accuracy.py writes the CSVs).
# gnuplot -e "dir='docs/measured/accuracy'; names='reference soften3 ...'; navg=N" accuracy.gp
# (navg: rows of averaging.csv)
set datafile separator ','
set fit quiet
set fit logfile '/dev/null'
set terminal pngcairo size 1200,520 font ',11'
knobs = 'reference soften dt domain preset'

# 1. error of the NV surface velocity and of the vibration effect against the speed-up
set output dir.'/error_speed.png'
set multiplot layout 1,2
set grid
set logscale x
set xlabel 'speed-up over the reference in atom-steps (same simulated time)'
set key top left
set ylabel 'NV surface velocity - reference (%)'
set title 'NV u_x at the surface (error bars: combined SE)'
plot 0 with lines lc 'black' dt 2 notitle, \
     for [i=1:words(knobs)] dir.'/cases.csv' skip 1 using (strcol(2) eq word(knobs, i) ? $4 : NaN):(100*$5):(100*$6) with yerrorbars pt 7 lc i title word(knobs, i), \
     dir.'/cases.csv' skip 1 using 4:(100*$5):1 with labels offset 0,1 font ',8' notitle
set ylabel 'surface velocity vibrated / NV - 1 (%)'
set title 'vibration effect on the surface velocity'
plot for [i=1:words(knobs)] dir.'/cases.csv' skip 1 using (strcol(2) eq word(knobs, i) ? $4 : NaN):(100*$13):(100*$14) with yerrorbars pt 7 lc i title word(knobs, i), \
     dir.'/cases.csv' skip 1 using 4:(100*$13):1 with labels offset 0,1 font ',8' notitle
unset multiplot
unset logscale x

# 2. standard error obtained against the averaging length
set output dir.'/averaging.png'
set terminal pngcairo size 800,560 font ',11'
set logscale xy
set xlabel 'sampled time T (t_0)'
set ylabel 'relative error of the mean u_x at the surface'
set title 'averaging length (reference NV run)'
set key top right
a = 0.01
f(x) = a / sqrt(x)
if (navg >= 2) { fit f(x) dir.'/averaging.csv' skip 1 using 1:2 via a }
if (navg >= 1) {
  plot dir.'/averaging.csv' skip 1 using 1:2 with linespoints pt 7 title 'blocked SE of the first-T mean', \
       dir.'/averaging.csv' skip 1 using 1:($3 != 0 ? abs($3) : NaN) with points pt 5 ps 1.5 title '|first-T mean - full mean| / full mean', \
       f(x) with lines dt 2 title 'a T^{-1/2} (fit to the SE)'
}
unset logscale xy

# 3. NV profiles of every case: u_x and sigma_zz against depth
set output dir.'/profiles.png'
set terminal pngcairo size 1200,560 font ',11'
set multiplot layout 1,2
set key bottom right font ',9'
set ylabel 'z / d (above the base top)'
set xlabel 'u_x / (g d)^{1/2}'
set title 'NV velocity profiles'
plot for [i=1:words(names)] dir.'/profiles.csv' index (i-1) using ($6 > 0.05 ? $2 : NaN):1 with lines lw 1.5 dt 1+int((i-1)/8) title word(names, i)
set xlabel 'sigma_{zz} / (m g / d^2)'
set title 'NV normal stress profiles'
plot for [i=1:words(names)] dir.'/profiles.csv' index (i-1) using ($6 > 0.05 ? $4 : NaN):1 with lines lw 1.5 dt 1+int((i-1)/8) title word(names, i)
unset multiplot
