# Plots of build/demo/ffig_{converging,forward}.dat (run from build/demo by make demo).
set terminal pngcairo size 900,640 font "sans,11" noenhanced
set key left top
set xlabel "sigma (pixels)"
set ylabel "E = RMS of ||(I - tb tb^T) t||"
set grid
do for [c in "converging forward"] {
    set output sprintf("ffig_%s.png", c)
    set title sprintf("F, %s scene: RMS error against the KCR lower bound (500 trials, n = 100)", c)
    plot sprintf("ffig_%s.dat", c) u 1:2 w l lw 3 lc "black" t "KCR bound (rank 2)", \
         "" u 1:3 w lp pt 4 t "OpenCV findFundamentalMat(FM_8POINT)", \
         "" u 1:4 w lp pt 1 dt 2 t "tvg 8POINT", \
         "" u 1:5 w lp pt 7 t "tvg HYPERLS (+ optimal rank-2 correction)", \
         "" u 1:6 w lp pt 13 t "tvg ML"
}
