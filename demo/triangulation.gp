# Plots of build/demo/tri_fig*.dat (run from build/demo by make demo).
set terminal pngcairo size 1200,480 font "sans,10" noenhanced
set grid
set key left top

set output "tri_fig3.png"
set multiplot layout 1,2 title "Fig. 3: RMS reprojection error against sigma (1000 trials x 121 points)"
do for [c in "lateral forward"] {
    set title c
    set xlabel "sigma (px)"
    set ylabel "RMS reprojection error (px)"
    plot sprintf("tri_fig3_%s.dat", c) u 1:2 w lp pt 7 t "tvg OPTIMAL", \
         "" u 1:3 w lp pt 4 t "tvg FIRST_ORDER", \
         "" u 1:4 w lp pt 6 dt 2 t "tvg HARTLEY_STURM", \
         "" u 1:5 w lp pt 2 t "cv::correctMatches (finite points)"
}
unset multiplot

set output "tri_fig4.png"
set multiplot layout 1,2 title "Fig. 4: RMS inverse-depth error against sigma (500 trials x 121 points)"
do for [c in "lateral forward"] {
    set title c
    set xlabel "sigma (px)"
    set ylabel "RMS error of 1/Z"
    plot sprintf("tri_fig4_%s.dat", c) u 1:2 w lp pt 7 t "tvg OPTIMAL", \
         "" u 1:3 w lp pt 4 t "tvg FIRST_ORDER", \
         "" u 1:4 w lp pt 6 dt 2 t "tvg HARTLEY_STURM", \
         "" u 1:5 w lp pt 8 t "tvg DLT, uncorrected", \
         "" u 1:6 w lp pt 2 t "cv correctMatches + triangulatePoints", \
         "" u 1:7 w lp pt 3 t "cv triangulatePoints, uncorrected"
}
unset multiplot

set output "tri_fig5.png"
set multiplot layout 1,2 title "Fig. 5: OPTIMAL iterations, and the distance of one pass (FIRST_ORDER) from the minimum"
set title "iterations per point"
set xlabel "sigma (px)"
set ylabel "iterations"
plot "tri_fig5_lateral.dat" u 1:2 w lp pt 7 t "lateral, mean", "" u 1:3 w lp pt 6 t "lateral, max", \
     "tri_fig5_forward.dat" u 1:2 w lp pt 5 t "forward, mean", "" u 1:3 w lp pt 4 t "forward, max (20: finished by the sextic)"
set title "FIRST_ORDER minus OPTIMAL"
set ylabel "px"
set format y "%g"
set logscale y
plot "tri_fig5_lateral.dat" u 1:4 w lp pt 7 t "lateral, RMS", "" u 1:5 w lp pt 6 t "lateral, max", \
     "tri_fig5_forward.dat" u 1:4 w lp pt 5 t "forward, RMS", "" u 1:5 w lp pt 4 t "forward, max"
unset logscale y
unset multiplot
