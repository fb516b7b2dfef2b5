# One angle, several frequencies (study figure 3): u_x at the phase nearest T/2 for
# every vibrated case, with the NV control.
# gnuplot -e "cases='DIR1 DIR2 ...'; labels='f=0.1 f=0.2 ...'; nv='FLOWDIR'; nphase=8; out='PNG'; title='...'" angle.gp
set datafile separator ','
set terminal pngcairo size 900,650 font ',11'
set output out
set grid
set key outside right top
set title title
set xlabel 'u_x / (g d)^{1/2} at T/2'
set ylabel 'z / d (above the base top)'
half = nphase / 2
plot for [i=1:words(cases)] word(cases, i).'/profiles.csv' \
       using ((column('phase_bin') == half && column('phi') > 0.05) ? column('ux') : NaN):'z_mid':'ux_se' \
       with xerrorlines title word(labels, i), \
     nv.'/profiles.csv' using (column('phi') > 0.05 ? column('ux') : NaN):'z_mid' with lines lw 2 lc 'black' dt 2 title 'NV'
