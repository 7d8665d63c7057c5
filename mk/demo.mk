# ---- demo and bench -----------------------------------------------------------------------------
# Each program is one source file, built by the program template of the Makefile.
.PHONY: demo bench

$(eval $(call program,$(B)/demo/fig3,demo/fig3.c))
$(eval $(call program,$(B)/demo/triangulation,demo/triangulation.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
$(eval $(call program,$(B)/demo/fig_fundamental,demo/fig_fundamental.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
$(eval $(call program,$(B)/demo/panorama,examples/panorama.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
$(eval $(call program,$(B)/demo/fundamental,demo/fundamental.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
BENCH := bench_homography bench_triangulation bench_robust bench_fundamental \
  bench_fundamental_robust
$(foreach b,$(BENCH),$(eval $(call program,$(B)/bench/$(b),bench/$(b).cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS))))

demo: deps ## reproduce the papers' figures (tables on stdout, PNG plots in build/demo/)
	$(MAKE) $(B)/demo/fig3 $(B)/demo/triangulation $(B)/demo/panorama $(B)/demo/fig_fundamental
	$(RUN) $(B)/demo/fig3 $(B)/demo
	cd $(B)/demo && gnuplot ../../demo/fig3.gp
	cd $(B)/demo && $(RUN) ./triangulation
	cd $(B)/demo && gnuplot ../../demo/triangulation.gp
	$(RUN) $(B)/demo/panorama $(OPENCV_DATA) $(B)/demo --seeds 10
	$(MAKE) $(B)/demo/fundamental
	$(RUN) $(B)/demo/fundamental $(OPENCV_DATA) $(B)/demo 10
	$(RUN) $(B)/demo/fig_fundamental $(B)/demo
	cd $(B)/demo && gnuplot ../../demo/fig_fundamental.gp
	@echo "plots: $(B)/demo/fig3_A.png $(B)/demo/fig3_C.png $(B)/demo/tri_fig3.png" \
	  "$(B)/demo/tri_fig4.png $(B)/demo/tri_fig5.png $(B)/demo/panorama_graf.png" \
	  "$(B)/demo/box_in_scene.png $(B)/demo/ffig_converging.png $(B)/demo/ffig_forward.png" \
	  "$(B)/demo/fundamental_aloe.png $(B)/demo/fundamental_leuven.png" \
	  "$(B)/demo/fundamental_stereo01.png"

bench: deps ## time tvg against OpenCV on the same data
	$(MAKE) $(addprefix $(B)/bench/,$(BENCH))
	$(RUN) $(B)/bench/bench_homography
	@echo
	$(RUN) $(B)/bench/bench_triangulation
	@echo
	$(RUN) $(B)/bench/bench_robust $(OPENCV_DATA)
	@echo
	$(RUN) $(B)/bench/bench_fundamental
	@echo
	$(RUN) $(B)/bench/bench_fundamental_robust $(OPENCV_DATA)
