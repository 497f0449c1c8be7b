# The figure of models/sns_leg/README.md: run "nsprc cycle models/sns_leg/sns_leg.toml" first
# (it writes nsprc-out/sns-leg/cycle.csv), then "gnuplot models/sns_leg/gait.gp".
set terminal pngcairo size 900,420 font ",10"
set output "sns-leg-gait.png"
set datafile separator ","
set key outside right
set grid
set xlabel "t since the hip's phase zero [ms]"
set ylabel "joint angle [deg]"
set title "sns-leg: the three joint angles over two periods of the locked gait (T = 540.956 ms)"
T = 540.956031
d = 180/pi
plot for [k=0:1] "nsprc-out/sns-leg/cycle.csv" using ($1 + k*T):($3*d) with lines lw 2 lc 1 title (k == 0 ? "hip" : ""), \
     for [k=0:1] "" using ($1 + k*T):($10*d) with lines lw 2 lc 2 title (k == 0 ? "knee" : ""), \
     for [k=0:1] "" using ($1 + k*T):($17*d) with lines lw 2 lc 3 title (k == 0 ? "ankle" : "")
