# ---- demo and bench -----------------------------------------------------------------------------
# Each program is one source file, built by the program template of the Makefile.
.PHONY: demo bench

$(eval $(call program,$(B)/demo/fig3,demo/fig3.c))
$(eval $(call program,$(B)/demo/triangulation,demo/triangulation.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
$(eval $(call program,$(B)/demo/fig_fundamental,demo/fig_fundamental.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
$(eval $(call program,$(B)/demo/panorama,examples/panorama.cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS)))
BENCH := bench_homography bench_triangulation bench_robust bench_fundamental
$(foreach b,$(BENCH),$(eval $(call program,$(B)/bench/$(b),bench/$(b).cpp,$$(OPENCV_CFLAGS),$$(OPENCV_LIBS))))

demo: deps ## reproduce the papers' figures (tables on stdout, PNG plots in build/demo/)
	$(MAKE) $(B)/demo/fig3 $(B)/demo/triangulation $(B)/demo/panorama $(B)/demo/fig_fundamental
	$(RUN) $(B)/demo/fig3 $(B)/demo
	cd $(B)/demo && gnuplot ../../demo/fig3.gp
	cd $(B)/demo && $(RUN) ./triangulation
	cd $(B)/demo && gnuplot ../../demo/triangulation.gp
	$(RUN) $(B)/demo/panorama $(OPENCV_DATA) $(B)/demo --seeds 10
	$(RUN) $(B)/demo/fig_fundamental $(B)/demo
	cd $(B)/demo && gnuplot ../../demo/fig_fundamental.gp
	@echo "plots: $(B)/demo/fig3_A.png $(B)/demo/fig3_C.png $(B)/demo/tri_fig3.png" \
	  "$(B)/demo/tri_fig4.png $(B)/demo/tri_fig5.png $(B)/demo/panorama_graf.png" \
	  "$(B)/demo/box_in_scene.png $(B)/demo/ffig_converging.png $(B)/demo/ffig_forward.png"

# make bench runs every program once per LAPACK/BLAS backend (BACKEND_SPECS of mk/test.mk), under
# a header that names the backend and says whether it is the system default; LAPACK_BACKEND=NAME
# runs only that one. BENCH_ARGS.NAME: the program's arguments.
BENCH_ARGS.bench_robust = $(OPENCV_DATA)
BENCH_SPECS = $(if $(LAPACK_BACKEND),$(filter $(LAPACK_BACKEND)=%,$(BACKEND_SPECS)),$(BACKEND_SPECS))
LAPACK_ALTERNATIVE := liblapack.so.3-$(MULTIARCH)

bench: deps ## time tvg against OpenCV on the same data, once under each LAPACK/BLAS backend
	$(MAKE) $(addprefix $(B)/bench/,$(BENCH))
	@default=$$(update-alternatives --query $(LAPACK_ALTERNATIVE) 2>/dev/null | sed -n 's/^Value: //p'); \
	echo "system default LAPACK ($(LAPACK_ALTERNATIVE)): $${default:-unknown}"; \
	echo "system default BLAS (libblas.so.3-$(MULTIARCH)): $$(update-alternatives --query libblas.so.3-$(MULTIARCH) 2>/dev/null | sed -n 's/^Value: //p')"; \
	for spec in $(BENCH_SPECS); do \
	  be=$${spec%%=*}; dirs=$${spec#*=}; dirs=$${dirs%=*}; \
	  mark=; [ "$${default%/liblapack.so.3}" = "$${dirs%%:*}" ] && mark=", the system default"; \
	  echo; echo "==== LAPACK/BLAS backend: $$be (LD_LIBRARY_PATH=$$dirs)$$mark ===="; \
	  for b in $(BENCH); do \
	    echo; args=; \
	    case $$b in $(foreach b,$(BENCH),$(b)$(rparen) args="$(BENCH_ARGS.$(b))";;) esac; \
	    LD_LIBRARY_PATH=$$dirs$${LD_LIBRARY_PATH:+:$$LD_LIBRARY_PATH} $(B)/bench/$$b $$args || exit 1; \
	  done; \
	done
