# tvg: two-view geometry at the accuracy limit.
#   make deps    install the Debian packages the project needs (apt-get; root)
#   make         build/libtvg.a and build/libtvg.so.$(VERSION) (SONAME libtvg.so.$(MAJOR))
#   make test    build and run every test (Check suites)
#   make demo    reproduce the paper's Fig. 3 (tables on stdout, PNG plots in build/demo/)
#   make bench   time tvg against OpenCV on the same data
#   make install PREFIX=/usr/local DESTDIR=   header, both libraries, tvg.pc

MAJOR := $(shell sed -n 's/^\#define TVG_VERSION_MAJOR \([0-9]*\).*/\1/p' include/tvg.h)
MINOR := $(shell sed -n 's/^\#define TVG_VERSION_MINOR \([0-9]*\).*/\1/p' include/tvg.h)
PATCH := $(shell sed -n 's/^\#define TVG_VERSION_PATCH \([0-9]*\).*/\1/p' include/tvg.h)
VERSION := $(MAJOR).$(MINOR).$(PATCH)

PREFIX ?= /usr/local
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
DESTDIR ?=

CC ?= cc
CXX ?= c++
CFLAGS ?= -O2 -g
CXXFLAGS ?= -O2 -g

WARN := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual \
        -Wvla -Wundef -Wdouble-promotion -Wconversion
PROJ_CFLAGS := -std=c99 -fPIC -fvisibility=hidden -DTVG_BUILDING -Iinclude -Isrc $(WARN)
LAPACK_LIBS := $(shell pkg-config --libs lapacke 2>/dev/null || echo -llapacke) -llapack -lblas -lm
CHECK_LIBS = $(shell pkg-config --libs check 2>/dev/null || echo -lcheck -lsubunit -lrt -lm -pthread)
OPENCV_CFLAGS = $(shell pkg-config --cflags opencv4 2>/dev/null)
OPENCV_LIBS = $(shell pkg-config --libs opencv4 2>/dev/null)

# The programs make runs (tests, demo, bench) use Debian's reference LAPACK/BLAS, whatever the
# system default: it is thread-safe (Debian's serial OpenBLAS races under concurrent calls, which
# the thread test caught), fast for 9x9 problems (ATLAS's dnrm2 made Hartley-Sturm 6x slower, the
# threaded OpenBLAS adds ~10 us of locking per call) and the same on every machine. OpenCV, in
# the same processes, uses it too. The library itself links -llapacke and runs on any LAPACK.
MULTIARCH := $(shell $(CC) -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)
RUN := LD_LIBRARY_PATH=/usr/lib/$(MULTIARCH)/lapack:/usr/lib/$(MULTIARCH)/blas$${LD_LIBRARY_PATH:+:$$LD_LIBRARY_PATH}

SHELL := /bin/bash
B := build
SRC := $(wildcard src/*.c)
OBJ := $(patsubst src/%.c,$(B)/obj/%.o,$(SRC))
STATIC := $(B)/libtvg.a
SHARED := $(B)/libtvg.so.$(VERSION)
TEST_SRC := $(wildcard tests/check_*.c) tests/ref_homography.c tests/ref_correct.c tests/threads.c
TEST_BIN := $(B)/tests/check_tvg

# Debian packages: the compiler, LAPACK/BLAS, Check, OpenCV (bench, demo), Ceres (tests of the
# triangulation), gnuplot (the demo's PNG plots), Debian's Python with numpy, pytest and venv (the
# bindings' tests), abigail-tools (the ABI check), valgrind, clang with libFuzzer (fuzzing),
# opencv-doc (the real images of the panorama example).
OPENCV_DATA := /usr/share/doc/opencv-doc/examples/data
DEB_PACKAGES := build-essential pkg-config liblapacke-dev liblapack3 libblas3 check libopencv-dev \
                libceres-dev gnuplot-nox python3-numpy python3-pytest python3-venv \
                python3-setuptools abigail-tools valgrind clang libclang-rt-14-dev opencv-doc

.PHONY: all deps test check demo bench install uninstall clean regen install-check python-test \
        abi-check abi-update sanitize asan ubsan tsan valgrind fuzz fuzz-replay fuzz-run

all: $(STATIC) $(SHARED)

deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  SUDO=; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y $$missing; \
	fi

$(B)/obj/%.o: src/%.c include/tvg.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(PROJ_CFLAGS) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(STATIC): $(OBJ)
	rm -f $@
	$(AR) rcs $@ $(OBJ)

$(SHARED): $(OBJ)
	$(CC) -shared -fPIC -Wl,-soname,libtvg.so.$(MAJOR) -Wl,--no-undefined $(LDFLAGS) \
	  -o $@ $(OBJ) $(LAPACK_LIBS)
	ln -sf libtvg.so.$(VERSION) $(B)/libtvg.so.$(MAJOR)
	ln -sf libtvg.so.$(MAJOR) $(B)/libtvg.so

# src/hyperls_table.c is generated and committed; regenerate after changing the generator.
regen:
	python3 tools/gen_hyperls.py > src/hyperls_table.c

# ---- tests --------------------------------------------------------------------------------------
# The Check suites link the static library, so that they can test internal formulas directly.
$(TEST_BIN): $(TEST_SRC) tests/testutil.h tests/sim.h tests/threads.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -Iinclude -Isrc -Itests $(WARN) -Wno-conversion $(CPPFLAGS) $(CFLAGS) \
	  $(TEST_SRC) -o $@ $(STATIC) $(LAPACK_LIBS) $(CHECK_LIBS) $(LDFLAGS)

CERES_BIN := $(B)/tests/ceres_check
$(CERES_BIN): tests/ceres_check.cpp tests/sim.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Iinclude -Itests -I/usr/include/eigen3 $(CPPFLAGS) $(CXXFLAGS) \
	  tests/ceres_check.cpp -o $@ $(STATIC) -lceres -lglog -lgflags $(LAPACK_LIBS) $(LDFLAGS)

test check: deps
	$(MAKE) all $(TEST_BIN) $(CERES_BIN)
	$(RUN) $(TEST_BIN)
	$(RUN) $(CERES_BIN)
	$(CC) -std=c99 -Iinclude -Itests $(WARN) -Wno-conversion $(CFLAGS) tests/lapack_fail.c \
	  -o $(B)/tests/lapack_fail $(STATIC) $(LAPACK_LIBS)
	$(RUN) $(B)/tests/lapack_fail
	bash tests/check_exports.sh $(SHARED)
	$(MAKE) install-check python-test abi-check sanitize tsan valgrind fuzz-replay

# The Python bindings, pip-installed into a venv over Debian's numpy and pytest (/usr/bin/python3,
# packages from make deps), run against the freshly built library.
VENV := $(B)/venv
python-test: all
	test -x $(VENV)/bin/python || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(VENV)/bin/python -m pip install --quiet --no-build-isolation --no-deps --no-index \
	  --force-reinstall ./bindings/python
	cd $(B) && $(RUN) TVG_LIBRARY=$(abspath $(B))/libtvg.so.$(MAJOR) $(abspath $(VENV))/bin/python -m \
	  pytest -q -p no:cacheprovider $(abspath bindings/python/tests)

# Stage an install, then build and run the examples against it through pkg-config only.
STAGE := $(abspath $(B)/stage)
install-check: all
	@awk '/^```c$$/{f=1;next} /^```$$/{if(f){exit}} f' README.md | diff - <(tail -n +3 examples/readme.c) \
	  || { echo "install-check: examples/readme.c differs from the README's C example"; exit 1; }
	rm -rf $(STAGE)
	$(MAKE) install DESTDIR=$(STAGE) PREFIX=/usr/local
	@mkdir -p $(B)/examples
	for ex in readme homography; do \
	  PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	    sh -c "$(CC) -std=c99 -Wall -Wextra -Werror examples/$$ex.c -o $(B)/examples/$$ex \
	    \$$(pkg-config --cflags --libs tvg)" && \
	  $(RUN):$(STAGE)/usr/local/lib $(B)/examples/$$ex || exit 1; \
	done
	PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	  sh -c "$(CXX) -std=c++17 -Wall -Wextra -Werror examples/opencv.cpp -o $(B)/examples/opencv \
	  \$$(pkg-config --cflags --libs tvg) $(OPENCV_CFLAGS) $(OPENCV_LIBS)"
	$(RUN):$(STAGE)/usr/local/lib $(B)/examples/opencv
	PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	  sh -c "$(CXX) -std=c++17 -Wall -Wextra -Werror examples/panorama.cpp -o $(B)/examples/panorama \
	  \$$(pkg-config --cflags --libs tvg) $(OPENCV_CFLAGS) $(OPENCV_LIBS)"
	$(RUN):$(STAGE)/usr/local/lib $(B)/examples/panorama $(OPENCV_DATA) $(B)/examples --check --seeds 5
	@readelf -d $(STAGE)/usr/local/lib/libtvg.so | grep -q 'SONAME.*libtvg.so.$(MAJOR)' && \
	  echo "install-check: staged install, pkg-config build and SONAME libtvg.so.$(MAJOR) ok"

# ---- demo and bench -----------------------------------------------------------------------------
$(B)/demo/fig3: demo/fig3.c tests/sim.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -Iinclude -Itests $(WARN) -Wno-conversion $(CPPFLAGS) $(CFLAGS) demo/fig3.c \
	  -o $@ $(STATIC) $(LAPACK_LIBS) $(LDFLAGS)

$(B)/demo/triangulation: demo/triangulation.cpp tests/sim.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Iinclude -Itests $(OPENCV_CFLAGS) $(CPPFLAGS) $(CXXFLAGS) \
	  demo/triangulation.cpp -o $@ $(STATIC) $(OPENCV_LIBS) $(LAPACK_LIBS) $(LDFLAGS)

$(B)/demo/panorama: examples/panorama.cpp $(STATIC)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Iinclude $(OPENCV_CFLAGS) $(CPPFLAGS) $(CXXFLAGS) examples/panorama.cpp \
	  -o $@ $(STATIC) $(OPENCV_LIBS) $(LAPACK_LIBS) $(LDFLAGS)

demo: deps
	$(MAKE) $(B)/demo/fig3 $(B)/demo/triangulation $(B)/demo/panorama
	$(RUN) $(B)/demo/fig3 $(B)/demo
	cd $(B)/demo && gnuplot ../../demo/fig3.gp
	cd $(B)/demo && $(RUN) ./triangulation
	cd $(B)/demo && gnuplot ../../demo/triangulation.gp
	$(RUN) $(B)/demo/panorama $(OPENCV_DATA) $(B)/demo --seeds 10
	@echo "plots: $(B)/demo/fig3_A.png $(B)/demo/fig3_C.png $(B)/demo/tri_fig3.png" \
	  "$(B)/demo/tri_fig4.png $(B)/demo/tri_fig5.png $(B)/demo/panorama_graf.png" \
	  "$(B)/demo/box_in_scene.png"

$(B)/bench/bench_homography: bench/bench_homography.cpp tests/sim.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Iinclude -Itests $(OPENCV_CFLAGS) $(CPPFLAGS) $(CXXFLAGS) \
	  bench/bench_homography.cpp -o $@ $(STATIC) $(OPENCV_LIBS) $(LAPACK_LIBS) $(LDFLAGS)

$(B)/bench/bench_triangulation: bench/bench_triangulation.cpp tests/sim.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Iinclude -Itests $(OPENCV_CFLAGS) $(CPPFLAGS) $(CXXFLAGS) \
	  bench/bench_triangulation.cpp -o $@ $(STATIC) $(OPENCV_LIBS) $(LAPACK_LIBS) $(LDFLAGS)

$(B)/bench/bench_robust: bench/bench_robust.cpp $(STATIC)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Iinclude $(OPENCV_CFLAGS) $(CPPFLAGS) $(CXXFLAGS) bench/bench_robust.cpp \
	  -o $@ $(STATIC) $(OPENCV_LIBS) $(LAPACK_LIBS) $(LDFLAGS)

bench: deps
	$(MAKE) $(B)/bench/bench_homography $(B)/bench/bench_triangulation $(B)/bench/bench_robust
	$(RUN) $(B)/bench/bench_homography
	@echo
	$(RUN) $(B)/bench/bench_triangulation
	@echo
	$(RUN) $(B)/bench/bench_robust $(OPENCV_DATA)

# ---- sanitizers and valgrind --------------------------------------------------------------------
# The whole Check suite under AddressSanitizer + UndefinedBehaviorSanitizer (a report fails the run),
# the concurrency check under ThreadSanitizer, and the suite once under valgrind memcheck.
SAN_FLAGS := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
TSAN_FLAGS := -O1 -g -fsanitize=thread
SAN_OBJ := $(patsubst src/%.c,$(B)/san/obj/%.o,$(SRC))
TSAN_OBJ := $(patsubst src/%.c,$(B)/tsan/obj/%.o,$(SRC))

$(B)/san/obj/%.o: src/%.c include/tvg.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(PROJ_CFLAGS) $(CPPFLAGS) $(SAN_FLAGS) -c $< -o $@

$(B)/tsan/obj/%.o: src/%.c include/tvg.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(PROJ_CFLAGS) $(CPPFLAGS) $(TSAN_FLAGS) -c $< -o $@

$(B)/san/check_tvg: $(TEST_SRC) tests/testutil.h tests/sim.h tests/threads.h $(SAN_OBJ)
	$(CC) -std=c99 -Iinclude -Isrc -Itests $(CPPFLAGS) $(SAN_FLAGS) $(TEST_SRC) $(SAN_OBJ) -o $@ \
	  $(LAPACK_LIBS) $(CHECK_LIBS) $(LDFLAGS)

$(B)/tsan/threads: tests/tsan_main.c tests/threads.c tests/threads.h tests/sim.h $(TSAN_OBJ)
	$(CC) -std=c99 -Iinclude -Isrc -Itests $(CPPFLAGS) $(TSAN_FLAGS) tests/tsan_main.c \
	  tests/threads.c $(TSAN_OBJ) -o $@ $(LAPACK_LIBS) -pthread $(LDFLAGS)

sanitize asan ubsan: $(B)/san/check_tvg
	$(RUN) CK_FORK=no ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  $(B)/san/check_tvg

tsan: $(B)/tsan/threads
	$(RUN) TSAN_OPTIONS=halt_on_error=1 $(B)/tsan/threads

valgrind: $(TEST_BIN)
	$(RUN) CK_FORK=no valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
	  $(TEST_BIN) > $(B)/valgrind.log 2>&1 || { cat $(B)/valgrind.log; exit 1; }
	@tail -1 $(B)/valgrind.log
	@echo "valgrind: memcheck clean"

# ---- fuzzing -------------------------------------------------------------------------------------
# libFuzzer targets (clang) for every public entry point; the replay driver runs the committed
# corpus with the normal compiler under ASan+UBSan in make test; .ci/run also fuzzes each target
# for FUZZ_SECONDS. A crash leaves its input in build/fuzz/: fix it, then add it to the corpus.
FUZZ_TARGETS := homography correct
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
FUZZ_FLAGS := -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all

$(B)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_input.h $(SRC) include/tvg.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_FLAGS) -std=c99 -Iinclude -Isrc -Itests/fuzz $< $(SRC) -o $@ $(LAPACK_LIBS)

$(B)/fuzz/replay_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_main.c tests/fuzz/fuzz_input.h $(SAN_OBJ)
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -Iinclude -Isrc -Itests/fuzz $(CPPFLAGS) $(SAN_FLAGS) $< tests/fuzz/fuzz_main.c \
	  $(SAN_OBJ) -o $@ $(LAPACK_LIBS) $(LDFLAGS)

fuzz: $(patsubst %,$(B)/fuzz/fuzz_%,$(FUZZ_TARGETS))

fuzz-replay: $(patsubst %,$(B)/fuzz/replay_%,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  $(RUN) ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 $(B)/fuzz/replay_$$t tests/fuzz/corpus/$$t || exit 1; \
	done

fuzz-run: fuzz
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(B)/fuzz/new_$$t; \
	  $(RUN) $(B)/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -artifact_prefix=$(B)/fuzz/$$t- \
	    -print_final_stats=1 $(B)/fuzz/new_$$t tests/fuzz/corpus/$$t 2>&1 | tail -4 || exit 1; \
	  test -z "$$(ls $(B)/fuzz/$$t-* 2>/dev/null)" || { echo "fuzz-run: $$t crashed"; exit 1; }; \
	done

# ---- ABI guard ----------------------------------------------------------------------------------
# abi/libtvg.abi (abidw) and abi/libtvg.symbols are the committed baseline: any difference of the
# built library fails, so an ABI change must update the baseline in the same commit (make
# abi-update) and say why. abidiff's exit status is a bit field; every non-zero bit fails here.
abi-check: all
	@abidiff --headers-dir1 include --headers-dir2 include abi/libtvg.abi $(SHARED) || \
	  { echo "abi-check: the ABI differs from abi/libtvg.abi (make abi-update if intended)"; exit 1; }
	@nm -D --defined-only $(SHARED) | awk '$$2 ~ /^[TDBRV]$$/ {print $$3}' | sort | \
	  diff -u abi/libtvg.symbols - || \
	  { echo "abi-check: exported symbols differ from abi/libtvg.symbols"; exit 1; }
	@echo "abi-check: ABI and exported symbols equal the baseline in abi/"

abi-update: all
	abidw --headers-dir include --no-corpus-path $(SHARED) > abi/libtvg.abi
	nm -D --defined-only $(SHARED) | awk '$$2 ~ /^[TDBRV]$$/ {print $$3}' | sort > abi/libtvg.symbols

# ---- install ------------------------------------------------------------------------------------
# tvg.pc is written at every install: it depends on PREFIX, LIBDIR and INCLUDEDIR of this call.
install: all
	@mkdir -p $(B)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(patsubst $(PREFIX)%,$${prefix}%,$(LIBDIR))|' \
	  -e 's|@INCLUDEDIR@|$(patsubst $(PREFIX)%,$${prefix}%,$(INCLUDEDIR))|' \
	  -e 's|@VERSION@|$(VERSION)|' tvg.pc.in > $(B)/tvg.pc
	install -d $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -m 644 include/tvg.h $(DESTDIR)$(INCLUDEDIR)/tvg.h
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/libtvg.a
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/libtvg.so.$(VERSION)
	ln -sf libtvg.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libtvg.so.$(MAJOR)
	ln -sf libtvg.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libtvg.so
	install -m 644 $(B)/tvg.pc $(DESTDIR)$(PKGCONFIGDIR)/tvg.pc

uninstall:
	rm -f $(DESTDIR)$(INCLUDEDIR)/tvg.h $(DESTDIR)$(LIBDIR)/libtvg.a \
	  $(DESTDIR)$(LIBDIR)/libtvg.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libtvg.so.$(MAJOR) \
	  $(DESTDIR)$(LIBDIR)/libtvg.so $(DESTDIR)$(PKGCONFIGDIR)/tvg.pc

clean:
	rm -rf $(B)
