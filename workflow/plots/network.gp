# Force networks of one case (study figures 5 and 10): contacts of one frame at the
# phases 0, T/4, T/2, 3T/4 (per phase the frame whose total f_n is nearest the phase's
# mean: chutepost network) projected on the x-z plane, line width proportional to f_n;
# and the distribution of f_n / <f_n> per phase.
# gnuplot -e "dir='RUN/vibrate'; nphase=8; lx=20; title='...'" network.gp
set datafile separator ','
seg = dir.'/network_segments.csv'
hist = dir.'/network_hist.csv'
out = dir.'/plots/'
system('mkdir -p '.out)
stats seg using 'fn' nooutput
fmax = STATS_max
stats seg using 'z1' nooutput
ztop = ceil(STATS_max)
# the step of the frame drawn at each of the four phases (before any range is set:
# stats honours the ranges)
array drawn[4]
do for [q=0:3] {
  stats seg using (column('phase_bin') == q * nphase / 4 ? column('step') : -1) nooutput  # -1: none
  drawn[q + 1] = STATS_max
}
set terminal pngcairo size 1600,760 font ',11'
set output out.'network.png'
set multiplot layout 1,4 title title.' (per phase the frame nearest its mean total f_n; line width proportional to f_n; largest f_n = '.sprintf('%.3g', fmax).' m g)'
set size ratio -1
set xrange [0:lx]
set yrange [0:ztop]  # the same depth axis in every panel
set xlabel 'x / d'
set ylabel 'z / d'
unset key
# line width classes: arrow style i has width ~ i (gnuplot 5.4 has no variable lw for vectors)
do for [i=1:12] { set style arrow i nohead lw 0.25 * i lc 'black' }
do for [q=0:3] {
  k = q * nphase / 4
  set title sprintf('phase %g T (step %.0f)', k * 1.0 / nphase, drawn[q + 1])
  plot seg using (column('phase_bin') == k ? column('x1') : NaN):'z1':(column('x2') - column('x1')):(column('z2') - column('z1')):(1 + int(11.99 * column('fn') / fmax)) \
       with vectors arrowstyle variable
}
unset multiplot

set terminal pngcairo size 900,600 font ',11'
set output out.'force_distribution.png'
set size noratio
set autoscale
set logscale xy
set key top right
set title title
set xlabel 'f_n / <f_n>'
set ylabel 'probability density'
plot for [k=0:nphase-1] hist using (column('phase_bin') == k && column('pdf') > 0 ? column('x_mid') : NaN):'pdf' with linespoints title sprintf('%g T', k * 1.0 / nphase)
