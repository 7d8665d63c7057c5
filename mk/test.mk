# ---- tests: the Check suites, Ceres, the staged install, the Python bindings, sanitizers -------
.PHONY: simd-check ceres-check fundamental-check robust-f-real-check python-test dask-check install-check sanitize asan ubsan tsan valgrind backends-check

# The Check suites link the static library, so that they can test internal formulas directly.
TEST_SRC := $(wildcard tests/check_*.c) tests/ref_homography.c tests/ref_correct.c tests/ref_fundamental.c \
            tests/threads.c
TEST_BIN := $(B)/tests/check_tvg
TEST_CFLAGS = -std=c99 -Iinclude -Isrc -Itests $(WARN) -Wno-conversion $(CPPFLAGS) $(CFLAGS)
TEST_OBJ := $(patsubst tests/%.c,$(B)/tests/obj/%.o,$(TEST_SRC))
$(eval $(call objects,$(B)/tests/obj,tests,CC,TEST_CFLAGS))
ALL_OBJ += $(TEST_OBJ)

$(TEST_BIN): $(TEST_OBJ) $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(TEST_OBJ) -o $@ $(STATIC) $(LAPACK_LIBS) $(CHECK_LIBS) $(LDFLAGS)

# A LAPACK failure before any point is processed: the program defines LAPACKE_dgesvd_work itself
# (failing for 3x3), which a static link lets it do.
LAPACK_FAIL_BIN := $(B)/tests/lapack_fail
$(eval $(call program,$(LAPACK_FAIL_BIN),tests/lapack_fail.c))

# The root finder's iteration limit: the program compiles src/poly_roots.c with a budget of one
# sweep per root, replacing the library's copy in the static link.
ROOTS_FAIL_BIN := $(B)/tests/roots_fail
$(eval $(call program,$(ROOTS_FAIL_BIN),tests/roots_fail.c,-Isrc))

CERES_BIN := $(B)/tests/ceres_check
$(eval $(call program,$(CERES_BIN),tests/ceres_check.cpp,-I/usr/include/eigen3,-lceres -lglog -lgflags))

ceres-check: $(CERES_BIN) ## the triangulation checked against Ceres (needs libceres-dev)
	$(RUN) $(CERES_BIN)

FCHECK_BIN := $(B)/tests/fundamental_check
$(eval $(call program,$(FCHECK_BIN),tests/fundamental_check.cpp,-I/usr/include/eigen3 $$(OPENCV_CFLAGS),-lceres -lglog -lgflags $$(OPENCV_LIBS)))

fundamental-check: $(FCHECK_BIN) ## F: 8POINT against OpenCV's FM_8POINT, ML a minimum of J by Ceres
	$(RUN) $(FCHECK_BIN)

# The goal "never TVG_OK with a wrong F" on real matches: the demo's pipeline (SIFT matches of the
# 14 opencv-doc pairs with a true F) with seeds 0-199 of tvg_fundamental_robust on every pair
# (2800 runs); fails if any run returns an F more than 10 px (line error) off the true one, or if
# fewer than 14 x 200 runs were made (missing images or chessboards). The seeds are fixed, so it
# fails or passes alike on every machine with the same OpenCV matches and LAPACK/BLAS results
# (the default backend only).
ROBUSTF_SEEDS := 200
robust-f-real-check: $(B)/demo/fundamental ## robust F on the demo's real pairs, seeds 0-199: never a wrong F
	@mkdir -p $(B)/robust_f_real
	$(RUN) $(B)/demo/fundamental $(OPENCV_DATA) $(B)/robust_f_real $(ROBUSTF_SEEDS) \
	  > $(B)/robust_f_real/out.txt
	@line=$$(grep 'tvg_fundamental_robust, seeds 0-' $(B)/robust_f_real/out.txt); \
	  test -n "$$line" || { echo "robust-f-real-check: FAILED, no summary line"; exit 1; }; \
	  echo "robust-f-real-check: right / WRONG / refused:$${line#*:}"; \
	  set -- $$(echo "$${line#*:}" | tr -d '/'); \
	  test "$$#" -eq 3 && test "$$(($$1 + $$2 + $$3))" -eq "$$((14 * $(ROBUSTF_SEEDS)))" || \
	  { echo "robust-f-real-check: FAILED, not 14 x $(ROBUSTF_SEEDS) runs"; exit 1; }; \
	  test "$$2" -eq 0 || \
	  { echo "robust-f-real-check: FAILED, wrong runs (see $(B)/robust_f_real/out.txt)"; exit 1; }

# The Python bindings, pip-installed into a venv over Debian's numpy and pytest (/usr/bin/python3,
# packages from make deps), offline (--no-build-isolation --no-index: Debian's setuptools and
# wheel build it). pip compiles libtvg into the package (setup.py), and the tests run against that
# library, not build/'s: the package must stand alone. Then the wheel (pip wheel) is installed
# into a second venv and the README's Python example run from outside the source tree.
VENV := $(B)/venv
WHEEL_DIR := $(B)/wheel
python-test: ## the Python bindings' pytest suite, in a venv over Debian's numpy and pytest; the wheel and the README's example
	test -x $(VENV)/bin/python || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(VENV)/bin/python -m pip install --quiet --no-build-isolation --no-deps --no-index \
	  --force-reinstall ./bindings/python
	cd $(B) && env -u TVG_LIBRARY $(RUN) $(abspath $(VENV))/bin/python -m \
	  pytest -q -p no:cacheprovider $(abspath bindings/python/tests)
	rm -rf $(WHEEL_DIR) $(B)/wheel-venv && mkdir -p $(WHEEL_DIR)/run
	$(VENV)/bin/python -m pip wheel --quiet --no-build-isolation --no-deps --no-index \
	  -w $(WHEEL_DIR) ./bindings/python
	/usr/bin/python3 -m venv --system-site-packages $(B)/wheel-venv
	$(B)/wheel-venv/bin/python -m pip install --quiet --no-deps --no-index $(WHEEL_DIR)/tvg-*.whl
	awk '/^```python$$/{f=1;next} /^```$$/{if(f){exit}} f' README.md > $(WHEEL_DIR)/run/readme.py
	cd $(WHEEL_DIR)/run && env -u TVG_LIBRARY $(RUN) $(abspath $(B))/wheel-venv/bin/python readme.py
	@echo "python-test: package, wheel ($$(cd $(WHEEL_DIR) && ls tvg-*.whl)) and README example ok"

# examples/dask_triangulate.py on a small input: one call, blocks in one thread, blocks in two
# threads and blocks on two Dask workers (a LocalCluster, Debian's python3-distributed) must give
# bit-identical points; and with the automatic f0 the blockwise results must differ from the
# single call's, so that the comparison is seen to fail when it should.
dask-check: ## examples/dask_triangulate.py: threads and Dask workers bit-identical to one process
	test -x $(VENV)/bin/python || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(VENV)/bin/python -c 'import tvg' 2>/dev/null || $(VENV)/bin/python -m pip install --quiet \
	  --no-build-isolation --no-deps --no-index ./bindings/python
	cd $(B) && env -u TVG_LIBRARY $(RUN) $(abspath $(VENV))/bin/python \
	  $(abspath examples/dask_triangulate.py) -n 20000 --block 2000 --workers 2 --threads 2 --check
	cd $(B) && ! env -u TVG_LIBRARY $(RUN) $(abspath $(VENV))/bin/python \
	  $(abspath examples/dask_triangulate.py) -n 20000 --block 2000 --f0 0 --no-dask --check \
	  > /dev/null 2>&1
	@echo "dask-check: threads and Dask workers bit-identical to one process (and the check can fail)"

# Stage an install, then build and run the examples against it through pkg-config only.
STAGE := $(abspath $(B)/stage)
install-check: all ## stage an install, build and run examples/ against it through pkg-config
	@awk '/^```c$$/{f=1;next} /^```$$/{if(f){exit}} f' README.md | diff - <(tail -n +3 examples/readme.c) \
	  || { echo "install-check: examples/readme.c differs from the README's C example"; exit 1; }
	rm -rf $(STAGE)
	$(MAKE) install DESTDIR=$(STAGE) PREFIX=/usr/local
	@mkdir -p $(B)/examples
	for ex in readme homography; do \
	  PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	    sh -c "$(CC) -std=c99 -Wall -Wextra -Werror examples/$$ex.c -o $(B)/examples/$$ex \
	    \$$(pkg-config --cflags --libs tvg)" && \
	  $(call run_with,$(LAPACK_BACKEND),$(STAGE)/usr/local/lib) $(B)/examples/$$ex || exit 1; \
	done
	PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	  sh -c "$(CXX) -std=c++17 -Wall -Wextra -Werror examples/opencv.cpp -o $(B)/examples/opencv \
	  \$$(pkg-config --cflags --libs tvg) $(OPENCV_CFLAGS) $(OPENCV_LIBS)"
	$(call run_with,$(LAPACK_BACKEND),$(STAGE)/usr/local/lib) $(B)/examples/opencv
	PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	  sh -c "$(CXX) -std=c++17 -Wall -Wextra -Werror examples/panorama.cpp -o $(B)/examples/panorama \
	  \$$(pkg-config --cflags --libs tvg) $(OPENCV_CFLAGS) $(OPENCV_LIBS)"
	$(call run_with,$(LAPACK_BACKEND),$(STAGE)/usr/local/lib) $(B)/examples/panorama $(OPENCV_DATA) $(B)/examples --check --seeds 5
	@readelf -d $(STAGE)/usr/local/lib/libtvg.so | grep -q 'SONAME.*libtvg.so.$(MAJOR)' && \
	  echo "install-check: staged install, pkg-config build and SONAME libtvg.so.$(MAJOR) ok"

# ---- sanitizers and valgrind --------------------------------------------------------------------
# The whole Check suite under AddressSanitizer + UndefinedBehaviorSanitizer (a report fails the run),
# the concurrency check under ThreadSanitizer, and the suite once under valgrind memcheck. The
# library and the tests are compiled once per variant, in build/san/ and build/tsan/.
# TVG_TEST_MEMCHECK=1: suites of many statistical trials run a few there (make check runs them all).
SAN_FLAGS := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
TSAN_FLAGS := -O1 -g -fsanitize=thread
SAN_LIB_CFLAGS = $(PROJ_CFLAGS) $(CPPFLAGS) $(SAN_FLAGS)
TSAN_LIB_CFLAGS = $(PROJ_CFLAGS) $(CPPFLAGS) $(TSAN_FLAGS)
SAN_TEST_CFLAGS = -std=c99 -Iinclude -Isrc -Itests $(CPPFLAGS) $(SAN_FLAGS)
TSAN_TEST_CFLAGS = -std=c99 -Iinclude -Isrc -Itests $(CPPFLAGS) $(TSAN_FLAGS)
SAN_OBJ := $(patsubst src/%.c,$(B)/san/obj/%.o,$(SRC))
TSAN_OBJ := $(patsubst src/%.c,$(B)/tsan/obj/%.o,$(SRC))
SAN_TEST_OBJ := $(patsubst tests/%.c,$(B)/san/tests/%.o,$(TEST_SRC))
TSAN_TEST_OBJ := $(patsubst tests/%.c,$(B)/tsan/tests/%.o,tests/tsan_main.c tests/threads.c)
$(eval $(call objects,$(B)/san/obj,src,CC,SAN_LIB_CFLAGS))
$(eval $(call objects,$(B)/tsan/obj,src,CC,TSAN_LIB_CFLAGS))
$(eval $(call objects,$(B)/san/tests,tests,CC,SAN_TEST_CFLAGS))
$(eval $(call objects,$(B)/tsan/tests,tests,CC,TSAN_TEST_CFLAGS))
ALL_OBJ += $(SAN_OBJ) $(TSAN_OBJ) $(SAN_TEST_OBJ) $(TSAN_TEST_OBJ)

$(B)/san/check_tvg: $(SAN_TEST_OBJ) $(SAN_OBJ)
	@mkdir -p $(@D)
	$(CC) $(SAN_FLAGS) $(SAN_TEST_OBJ) $(SAN_OBJ) -o $@ $(LAPACK_LIBS) $(CHECK_LIBS) $(LDFLAGS)

$(B)/tsan/threads: $(TSAN_TEST_OBJ) $(TSAN_OBJ)
	@mkdir -p $(@D)
	$(CC) $(TSAN_FLAGS) $(TSAN_TEST_OBJ) $(TSAN_OBJ) -o $@ $(LAPACK_LIBS) -pthread $(LDFLAGS)

sanitize asan ubsan: $(B)/san/check_tvg ## the Check suites under ASan + UBSan
	$(RUN) CK_FORK=no TVG_TEST_MEMCHECK=1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  $(B)/san/check_tvg

tsan: $(B)/tsan/threads ## the concurrency check under ThreadSanitizer
	$(RUN) TSAN_OPTIONS=halt_on_error=1 $(B)/tsan/threads

valgrind: $(TEST_BIN) ## the Check suites once under valgrind memcheck
	$(RUN) CK_FORK=no TVG_TEST_MEMCHECK=1 valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
	  $(TEST_BIN) > $(B)/valgrind.log 2>&1 || { cat $(B)/valgrind.log; exit 1; }
	@tail -1 $(B)/valgrind.log
	@echo "valgrind: memcheck clean"

# ---- every LAPACK/BLAS backend ------------------------------------------------------------------
# The Check suite and the concurrency check (4 threads x 60 rounds of every public function, then
# 4 x 20000 homography estimates at once) in one process per backend, LD_LIBRARY_PATH set to its
# folders (make deps installs all four). The check program says which liblapack.so.3 it loaded,
# which must be the backend's, and whether the library serialises its LAPACK calls, which it must
# do exactly with the serial OpenBLAS (src/linalg.c).
THREADS_BIN := $(B)/tests/threads
$(eval $(call program,$(THREADS_BIN),tests/tsan_main.c,-Isrc $$(B)/tests/obj/threads.o,-pthread))
$(THREADS_BIN): $(B)/tests/obj/threads.o
SERIALISED.openblas-serial := 1
# One word per backend, NAME=DIR1:DIR2=SERIALISED, for the shell loops here and in mk/demo.mk.
BACKEND_SPECS = $(foreach b,$(BACKENDS),$(b)=$(subst $(space),:,$(BACKEND_DIRS.$(b)))=$(or $(SERIALISED.$(b)),0))

backends-check: $(TEST_BIN) $(THREADS_BIN) ## the Check suite and the concurrency check under each of the four LAPACK/BLAS backends
	@for spec in $(BACKEND_SPECS); do \
	  be=$${spec%%=*}; dirs=$${spec#*=}; dirs=$${dirs%=*}; ser=$${spec##*=}; \
	  for d in $${dirs//:/ }; do test -d $$d || { echo "backends-check: no $$d (make deps)"; exit 1; }; done; \
	  echo "backends-check: $$be (LD_LIBRARY_PATH=$$dirs)"; \
	  LD_LIBRARY_PATH=$$dirs$${LD_LIBRARY_PATH:+:$$LD_LIBRARY_PATH} $(TEST_BIN) > $(B)/check-$$be.log 2>&1 \
	    || { cat $(B)/check-$$be.log; echo "backends-check: the Check suite failed on $$be"; exit 1; }; \
	  tail -1 $(B)/check-$$be.log; \
	  out=$$(LD_LIBRARY_PATH=$$dirs$${LD_LIBRARY_PATH:+:$$LD_LIBRARY_PATH} $(THREADS_BIN) 4 60 20000 $$ser); \
	  rc=$$?; printf '%s\n' "$$out"; \
	  test $$rc = 0 || { echo "backends-check: the concurrency check failed on $$be"; exit 1; }; \
	  case "$$out" in *"lapack $${dirs%%:*}/liblapack.so.3,"*) ;; \
	    *) echo "backends-check: $$be's liblapack.so.3 is not the one that was loaded"; exit 1;; esac; \
	done

# ---- the same results with and without AVX2 -----------------------------------------------------
# The library a second time, compiled with -DTVG_NO_AVX2 (SSE2 only) into build/noavx2/, and
# tests/simd_check.c linked statically with each of the two; both run on this machine, and their
# outputs (the bits of every SIMD-using public function's results, hashed) must be identical.
# The first line of each says whether the library's AVX2 code runs: yes for build/, no for the
# second build; on a processor without AVX2 the two run the same code and the check is skipped.
NOAVX2_B := $(B)/noavx2
NOAVX2_OBJ := $(patsubst src/%.c,$(NOAVX2_B)/obj/%.o,$(SRC))
NOAVX2_LIB_CFLAGS = $(LIB_CFLAGS) -DTVG_NO_AVX2
$(eval $(call objects,$(NOAVX2_B)/obj,src,CC,NOAVX2_LIB_CFLAGS))
SIMD_OBJ := $(B)/tests/obj/simd_check.o
ALL_OBJ += $(NOAVX2_OBJ) $(SIMD_OBJ)

# $(call library_variant,DIR,OBJECTS): DIR/libtvg.a, the archive of the objects in the variable
# OBJECTS (the library compiled again with other flags), and the prerequisites of DIR/simd_check,
# the same program as $(B)/tests/simd_check linked with it (its rule below); for this build and
# the one-lane one below. objects.list (the same list as $(STATIC)'s) rebuilds the archive when a
# source is removed.
define library_variant
$(1)/libtvg.a: $$($(2)) $$(B)/obj/objects.list
	rm -f $$@
	$$(AR) rcs $$@ $$($(2))

$(1)/simd_check: $$(SIMD_OBJ) $(1)/libtvg.a
endef
$(eval $(call library_variant,$(NOAVX2_B),NOAVX2_OBJ))

$(B)/tests/simd_check: $(SIMD_OBJ) $(STATIC)

simd-check: $(B)/tests/simd_check $(NOAVX2_B)/simd_check ## results bit-identical with and without AVX2 (the library again with -DTVG_NO_AVX2, one program run on both)
	@$(RUN) $(B)/tests/simd_check > $(B)/simd_check.out
	@$(RUN) $(NOAVX2_B)/simd_check > $(NOAVX2_B)/simd_check.out
	@head -1 $(NOAVX2_B)/simd_check.out | grep -qx 'AVX2 code runs: no' \
	  || { echo "simd-check: the -DTVG_NO_AVX2 build runs AVX2 code"; exit 1; }
	@if ! head -1 $(B)/simd_check.out | grep -qx 'AVX2 code runs: yes'; then \
	  echo "simd-check: skipped (this processor or compiler has no AVX2: one code path)"; \
	elif cmp -s <(tail -n +2 $(B)/simd_check.out) <(tail -n +2 $(NOAVX2_B)/simd_check.out); then \
	  echo "simd-check: $$(($$(wc -l < $(B)/simd_check.out) - 1)) calls, results bit-identical with and without AVX2"; \
	else \
	  diff <(tail -n +2 $(B)/simd_check.out) <(tail -n +2 $(NOAVX2_B)/simd_check.out) | grep '^[<>]' | head -40; \
	  echo "simd-check: results differ between the AVX2 (<) and the SSE2 (>) code"; exit 1; \
	fi

# ---- the one-lane fallback ----------------------------------------------------------------------
# src/simd.h's plain-double path (compilers without GCC's vector extensions), which no other build
# compiles: the library again with -DTVG_NO_VECTOR (one lane, no AVX2) into build/onelane/, and the
# Check suite (compiled again with the flag, into build/onelane/tests/, for the tests of internals
# that differ by lane count) and tests/simd_check.c linked statically with it. The suite's tests
# are mathematical (exact recovery, independent references, statistical bounds), so they must all
# pass with one lane too; the results need not be bit-identical to the vector build's (sums taken
# in another order), but simd_check's calls must return the same statuses as with the vector
# build (its output of the vector build goes to build/onelane/ too: simd-check may run alongside).
# make check runs that quick part (onelane-simd: the one-lane build, 1.6 s of calls), make test
# the Check suite too (onelane-check, about 20 s more).
ONELANE_B := $(B)/onelane
ONELANE_OBJ := $(patsubst src/%.c,$(ONELANE_B)/obj/%.o,$(SRC))
# (warnings are errors here: no other build compiles this code, so none would be seen)
ONELANE_LIB_CFLAGS = $(LIB_CFLAGS) -DTVG_NO_VECTOR -Werror
$(eval $(call objects,$(ONELANE_B)/obj,src,CC,ONELANE_LIB_CFLAGS))
ONELANE_TEST_OBJ := $(patsubst tests/%.c,$(ONELANE_B)/tests/%.o,$(TEST_SRC))
ONELANE_TEST_CFLAGS = $(TEST_CFLAGS) -DTVG_NO_VECTOR
$(eval $(call objects,$(ONELANE_B)/tests,tests,CC,ONELANE_TEST_CFLAGS))
ALL_OBJ += $(ONELANE_OBJ) $(ONELANE_TEST_OBJ)
$(eval $(call library_variant,$(ONELANE_B),ONELANE_OBJ))

# simd_check linked with the library, the -DTVG_NO_AVX2 one or the one-lane one (above)
$(B)/tests/simd_check $(NOAVX2_B)/simd_check $(ONELANE_B)/simd_check:
	$(CC) $(CFLAGS) $^ -o $@ $(LAPACK_LIBS) $(LDFLAGS)

$(ONELANE_B)/check_tvg: $(ONELANE_TEST_OBJ) $(ONELANE_B)/libtvg.a
	$(CC) $(CFLAGS) $(ONELANE_TEST_OBJ) -o $@ $(ONELANE_B)/libtvg.a $(LAPACK_LIBS) $(CHECK_LIBS) $(LDFLAGS)

.PHONY: onelane-simd onelane-check
# the quick part (make check): the one-lane library compiles, and simd_check's calls on it
# return the vector build's statuses (the columns up to the status; the hash follows)
onelane-simd: $(ONELANE_B)/simd_check $(B)/tests/simd_check ## simd_check's calls on the one-lane fallback (-DTVG_NO_VECTOR): the vector build's statuses
	@$(RUN) $(B)/tests/simd_check > $(ONELANE_B)/simd_check.vector.out
	@$(RUN) $(ONELANE_B)/simd_check > $(ONELANE_B)/simd_check.out
	@head -1 $(ONELANE_B)/simd_check.out | grep -qx 'AVX2 code runs: no' \
	  || { echo "onelane-simd: the -DTVG_NO_VECTOR build runs AVX2 code"; exit 1; }
	@if cmp -s <(tail -n +2 $(ONELANE_B)/simd_check.vector.out | cut -c1-55) \
	  <(tail -n +2 $(ONELANE_B)/simd_check.out | cut -c1-55); then \
	  echo "onelane-simd: $$(($$(wc -l < $(ONELANE_B)/simd_check.out) - 1)) calls, the statuses of the vector build;" \
	    "$$(diff <(tail -n +2 $(ONELANE_B)/simd_check.vector.out) <(tail -n +2 $(ONELANE_B)/simd_check.out) | grep -c '^>')" \
	    "of their results differ in their bits"; \
	else \
	  diff <(tail -n +2 $(ONELANE_B)/simd_check.vector.out | cut -c1-55) \
	    <(tail -n +2 $(ONELANE_B)/simd_check.out | cut -c1-55) | grep '^[<>]' | head -40; \
	  echo "onelane-simd: statuses differ between the vector (<) and the one-lane (>) build"; exit 1; \
	fi

onelane-check: onelane-simd $(ONELANE_B)/check_tvg ## the Check suite on the one-lane fallback (the library again with -DTVG_NO_VECTOR), and onelane-simd
	@$(RUN) $(ONELANE_B)/check_tvg > $(ONELANE_B)/check.log 2>&1 \
	  || { cat $(ONELANE_B)/check.log; echo "onelane-check: the Check suite failed on one lane"; exit 1; }
	@echo "onelane-check: $$(tail -1 $(ONELANE_B)/check.log)"
