# Plots of build/demo/fig3_{A,C}.dat (run from build/demo by make demo).
set terminal pngcairo size 900,640 font "sans,11" noenhanced
set key left top
set xlabel "sigma (pixels)"
set ylabel "E (eq. 46)"
set grid
do for [c in "A C"] {
    set output sprintf("fig3_%s.png", c)
    # C spans three decades (LS breaks down): a log scale keeps the bound readable.
    if (c eq "C") { set logscale y; set key right bottom } else { unset logscale y; set key left top }
    set title sprintf("Configuration %s: RMS error of h against the KCR lower bound (1000 trials)", c)
    plot sprintf("fig3_%s.dat", c) u 1:2 w l lw 3 lc "black" t "KCR bound", \
         "" u 1:3 w lp pt 4 t "LS", \
         "" u 1:4 w lp pt 6 t "DLT (normalised)", \
         "" u 1:5 w lp pt 8 t "Taubin", \
         "" u 1:6 w lp pt 7 t "HyperLS", \
         "" u 1:7 w lp pt 12 t "FNS from LS (where it converged in every trial)", \
         "" u 1:8 w lp pt 13 t "FNS from HyperLS", \
         "" u 1:9 w lp pt 2 dt 2 t "ONESTEP"
}
