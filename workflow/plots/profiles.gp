# Figures of one vibrated case and its NV control (study figures 4, 6, 7, 9, 11).
# gnuplot -e "dir='RUN/vibrate'; nv='RUN/flow'; nphase=8; title='...'" profiles.gp
# Reads DIR/profiles.csv, DIR/balance.csv, DIR/bulk.csv and NV/profiles.csv; writes
# DIR/plots/*.png. Units: SPEC.md 1 (lengths d, velocities sqrt(g d), stresses m g/d^2).
set datafile separator ','
set terminal pngcairo size 1500,560 font ',11'
set key outside right top
set grid
prof = dir.'/profiles.csv'
bal = dir.'/balance.csv'
bulk = dir.'/bulk.csv'
nvprof = nv.'/profiles.csv'
out = dir.'/plots/'
system('mkdir -p '.out)
# phase k of nphase as a fraction of T, and its colour
phase_label(k) = sprintf('%g T', k * 1.0 / nphase)
sel(k, v) = (column('phase_bin') == k && column('phi') > 0.05) ? v : NaN

set output out.'velocity_phi.png'
set multiplot layout 1,2 title title
set xlabel 'u_x / (g d)^{1/2}'
set ylabel 'z / d (above the base top)'
plot for [k=0:nphase-1] prof using (sel(k, column('ux'))):'z_mid':'ux_se' with xerrorlines title phase_label(k), \
     nvprof using (column('phi') > 0.05 ? column('ux') : NaN):'z_mid' with lines lw 2 lc 'black' dt 2 title 'NV'
set xlabel 'volume fraction {/Symbol f}'
plot for [k=0:nphase-1] prof using (sel(k, column('phi'))):'z_mid':'phi_se' with xerrorlines title phase_label(k), \
     nvprof using (column('phi') > 0.05 ? column('phi') : NaN):'z_mid' with lines lw 2 lc 'black' dt 2 title 'NV'
unset multiplot

set terminal pngcairo size 1800,560 font ',11'
set output out.'stress.png'
set multiplot layout 1,3 title title
set xlabel '{/Symbol s}_{zz} / (m g d^{-2})'
plot for [k=0:nphase-1] prof using (sel(k, column('s_zz'))):'z_mid':'s_zz_se' with xerrorlines title phase_label(k), \
     nvprof using (column('phi') > 0.05 ? column('s_zz') : NaN):'z_mid' with lines lw 2 lc 'black' dt 2 title 'NV'
set xlabel '{/Symbol t} = -{/Symbol s}_{zx} / (m g d^{-2})'
plot for [k=0:nphase-1] prof using (sel(k, column('tau'))):'z_mid':'tau_se' with xerrorlines title phase_label(k), \
     nvprof using (column('phi') > 0.05 ? column('tau') : NaN):'z_mid' with lines lw 2 lc 'black' dt 2 title 'NV'
set xlabel '|{/Symbol t} / {/Symbol s}_{zz}|'
set xrange [0:1]
plot for [k=0:nphase-1] prof using (sel(k, abs(column('mu_zz')))):'z_mid':'mu_zz_se' with xerrorlines title phase_label(k), \
     nvprof using (column('phi') > 0.05 ? abs(column('mu_zz')) : NaN):'z_mid' with lines lw 2 lc 'black' dt 2 title 'NV'
unset xrange
unset multiplot

set terminal pngcairo size 2100,560 font ',11'
set output out.'balance.png'
set multiplot layout 1,3 title title
# the balance is read against the profiles' volume fraction (a bin inside the bed)
set xrange [0:2.5]
set xlabel 'A / B = -d{/Symbol s}_{zz}/dz / ({/Symbol r}_p {/Symbol f} (g cos{/Symbol q} + a_z)), a_z = du_z/dt'
plot for [k=0:nphase-1] bal using (column('phase_bin') == k ? column('A_over_B') : NaN):'z_mid':'A_over_B_se' with xerrorlines title phase_label(k)
# beside it, a_z straight from the particles' forces (no phase derivative of u_z)
set xlabel 'A / B with a_z = <F_z / m> from the forces'
plot for [k=0:nphase-1] bal using (column('phase_bin') == k ? column('A_over_B_force') : NaN):'z_mid':'A_over_B_force_se' with xerrorlines title phase_label(k)
set xlabel 'C / D = d{/Symbol s}_{zx}/dz / ({/Symbol r}_p {/Symbol f} g sin{/Symbol q})'
plot for [k=0:nphase-1] bal using (column('phase_bin') == k ? column('C_over_D') : NaN):'z_mid':'C_over_D_se' with xerrorlines title phase_label(k)
unset xrange
unset multiplot

set output out.'bulk.png'
set multiplot layout 1,2 title title
set xlabel 'phase / T'
set ylabel 'BNS / (m g d^{-2})'
plot bulk using 'phase':'BNS':'BNS_se' with yerrorlines lw 2 title 'bulk normal stress at the base'
set ylabel 'BVF'
plot bulk using 'phase':'BVF':'BVF_se' with yerrorlines lw 2 title 'bulk volume fraction'
unset multiplot
