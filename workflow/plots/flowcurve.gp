# Flow curves of one case (study figure 8): P* against gammadot* per phase, with the
# master curves below and above phi_c; flagged bins (base, surface, no shear) left out.
# gnuplot -e "dir='RUN/vibrate'; nv='RUN/flow'; nphase=8; title='...'" flowcurve.gp
set datafile separator ','
fc = dir.'/flowcurve.csv'
master = dir.'/flowcurve_master.csv'
nvfc = nv.'/flowcurve.csv'
out = dir.'/plots/'
system('mkdir -p '.out)
set terminal pngcairo size 1000,700 font ',11'
set output out.'flowcurve.png'
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xrange [1e-8:1e2]
set yrange [1e-8:1e2]
set key outside right top
set grid
set title title.': Phat = P d/kn, gdot-hat = gdot (rho_p d^3/kn)^(1/2)' noenhanced
set xlabel 'gdot* = gdot-hat / |phi - phi_c|^(4/3)' noenhanced
set ylabel 'P* = Phat / |phi - phi_c|^(2/3)' noenhanced
usable(k) = (column('phase_bin') == k && strlen(strcol('flag')) == 0) ? column('P_star') : NaN
plot master using 'g_star':'P_star_below' with lines lw 2 lc 'black' title 'master, {/Symbol f} < {/Symbol f}_c', \
     master using 'g_star':'P_star_above' with lines lw 2 lc 'gray' dt 2 title 'master, {/Symbol f} > {/Symbol f}_c', \
     for [k=0:nphase-1] fc using 'g_star':(usable(k)) with points pt 7 ps 0.8 title sprintf('%g T', k * 1.0 / nphase), \
     nvfc using 'g_star':((strlen(strcol('flag')) == 0) ? column('P_star') : NaN) with points pt 6 ps 1.2 lc 'black' title 'NV'
