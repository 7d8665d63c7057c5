# tvg: two-view geometry at the accuracy limit. `make help` lists every target with one line each;
# the quick loop is `make check`, everything (what .ci/run and the README call) is `make test`.
#
# This file holds the configuration, the library and the aggregate targets; mk/*.mk hold the rest,
# one concern each: mk/test.mk (test programs and runs), mk/fuzz.mk, mk/abi.mk, mk/install.mk,
# mk/demo.mk (demo and bench) and mk/maint.mk (regen, format). Every object is compiled with -MMD
# -MP and its .d file included at the end, so header dependencies are never listed by hand.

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
DEFAULT_CFLAGS := -O2 -g
CFLAGS ?= $(DEFAULT_CFLAGS)
CXXFLAGS ?= -O2 -g

WARN := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual \
        -Wvla -Wundef -Wdouble-promotion -Wconversion
PROJ_CFLAGS := -std=c99 -fPIC -fvisibility=hidden -DTVG_BUILDING -Iinclude -Isrc $(WARN)
# -lpthread -ldl: the backend guard of src/linalg.c (pthread_once, dlsym; in libc since glibc 2.34)
LAPACK_LIBS := $(shell pkg-config --libs lapacke 2>/dev/null || echo -llapacke) -llapack -lblas -lm -lpthread -ldl
CHECK_LIBS = $(shell pkg-config --libs check 2>/dev/null || echo -lcheck -lsubunit -lrt -lm -pthread)
OPENCV_CFLAGS = $(shell pkg-config --cflags opencv4 2>/dev/null)
OPENCV_LIBS = $(shell pkg-config --libs opencv4 2>/dev/null)
# Header dependencies: each object's .d file, with a phony target per header (-MP) so that a
# deleted or renamed header does not stop the build.
DEPFLAGS := -MMD -MP

# LAPACK/BLAS backends. The programs make runs (tests, demo, bench) run on the system's default
# liblapack.so.3/libblas.so.3, the one a user's program gets (update-alternatives --display
# liblapack.so.3-$(MULTIARCH)); LAPACK_BACKEND=NAME runs them on one of Debian's four instead, by
# putting its folders first in LD_LIBRARY_PATH. make test also runs the Check suite and the
# concurrency test under each of them (backends-check) and make bench prints its tables for each.
MULTIARCH := $(shell $(CC) -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)
LIBARCH := /usr/lib/$(MULTIARCH)
BACKENDS := reference atlas openblas-pthread openblas-serial
BACKEND_DIRS.reference := $(LIBARCH)/lapack $(LIBARCH)/blas
BACKEND_DIRS.atlas := $(LIBARCH)/atlas
BACKEND_DIRS.openblas-pthread := $(LIBARCH)/openblas-pthread
BACKEND_DIRS.openblas-serial := $(LIBARCH)/openblas-serial
LAPACK_BACKEND ?=
ifneq ($(LAPACK_BACKEND),)
ifeq ($(filter $(LAPACK_BACKEND),$(BACKENDS)),)
$(error LAPACK_BACKEND=$(LAPACK_BACKEND): not one of $(BACKENDS) (empty: the system default))
endif
endif
# $(call run_with,BACKEND[,DIRS]): the command prefix that runs a program on BACKEND (empty: the
# system default), with the library folders DIRS searched first.
empty :=
space := $(empty) $(empty)
rparen := )
run_dirs = $(strip $(2) $(BACKEND_DIRS.$(1)))
run_with = env$(if $(run_dirs), LD_LIBRARY_PATH=$(subst $(space),:,$(run_dirs))$${LD_LIBRARY_PATH:+:$$LD_LIBRARY_PATH})
RUN = $(call run_with,$(LAPACK_BACKEND))

SHELL := /bin/bash
B := build
SRC := $(wildcard src/*.c)
OBJ := $(patsubst src/%.c,$(B)/obj/%.o,$(SRC))
STATIC := $(B)/libtvg.a
SHARED := $(B)/libtvg.so.$(VERSION)

# Debian packages: the compiler, LAPACK/BLAS, Check, OpenCV (bench, demo), Ceres (tests of the
# triangulation), gnuplot (the demo's PNG plots), Debian's Python with numpy, pytest and venv (the
# bindings' tests), abigail-tools (the ABI check), valgrind, clang with libFuzzer (fuzzing),
# opencv-doc (the real images of the panorama example), clang-format (make format, format-check),
# python3-wheel (pip wheel of the bindings, offline), cmake (the CMake consumer of the staged
# install), python3-dask and python3-distributed (examples/dask_triangulate.py and its test).
OPENCV_DATA := /usr/share/doc/opencv-doc/examples/data
DEB_PACKAGES := build-essential pkg-config liblapacke-dev liblapack3 libblas3 check libopencv-dev \
                libceres-dev gnuplot-nox python3-numpy python3-pytest python3-venv \
                python3-setuptools abigail-tools valgrind clang libclang-rt-14-dev opencv-doc \
                clang-format libatlas3-base libopenblas0-pthread libopenblas0-serial \
                python3-wheel cmake python3-dask python3-distributed

.DEFAULT_GOAL := all
.DELETE_ON_ERROR:
.PHONY: all deps check test help clean FORCE

# ---- rule templates -----------------------------------------------------------------------------
# $(call objects,OBJDIR,SRCDIR,COMPILER,FLAGS): OBJDIR/x.o (and OBJDIR/x.d) from SRCDIR/x.c,
# compiled by $(COMPILER) $(FLAGS), the names of two variables. Every object list goes into
# ALL_OBJ, whose .d files are included at the end.
define objects
$(1)/%.o: $(2)/%.c
	@mkdir -p $$(@D)
	$$($(3)) $$($(4)) $$(DEPFLAGS) -c $$< -o $$@
endef

# $(call program,OUTPUT,SOURCE[,EXTRA CFLAGS[,EXTRA LIBS]]): the program OUTPUT from the one C
# (.c) or C++ (.cpp) SOURCE, linked with the static library and LAPACK; its header dependencies go
# to OUTPUT.d. Pass variable references with $$ so that they are expanded when the rule runs.
PROG_CC.c = $(CC) -std=c99 -Iinclude -Itests $(WARN) -Wno-conversion
PROG_CC.cpp = $(CXX) -std=c++17 -Iinclude -Itests
PROG_FLAGS.c = $(CPPFLAGS) $(CFLAGS)
PROG_FLAGS.cpp = $(CPPFLAGS) $(CXXFLAGS)
define program
$(1): $(2) $$(STATIC)
	@mkdir -p $$(@D)
	$$(PROG_CC$(suffix $(2))) $(3) $$(PROG_FLAGS$(suffix $(2))) $$(DEPFLAGS) -MF $$@.d -MT $$@ \
	  $$< -o $$@ $$(STATIC) $(4) $$(LAPACK_LIBS) $$(LDFLAGS)
PROGRAMS += $(1)
endef

# ---- library ------------------------------------------------------------------------------------
all: $(STATIC) $(SHARED) ## the libraries: build/libtvg.a, build/libtvg.so.MAJOR.MINOR.PATCH (SONAME libtvg.so.MAJOR)

LIB_CFLAGS = $(PROJ_CFLAGS) $(CPPFLAGS) $(CFLAGS)
$(eval $(call objects,$(B)/obj,src,CC,LIB_CFLAGS))
ALL_OBJ := $(OBJ)

# The list of objects is a prerequisite too, rewritten only when it changes: removing or renaming
# a src/*.c file relinks the libraries without it.
$(B)/obj/objects.list: FORCE
	@mkdir -p $(@D)
	@echo '$(OBJ)' | cmp -s - $@ || echo '$(OBJ)' > $@

$(STATIC): $(OBJ) $(B)/obj/objects.list
	rm -f $@
	$(AR) rcs $@ $(OBJ)

$(SHARED): $(OBJ) $(B)/obj/objects.list
	$(CC) -shared -fPIC -Wl,-soname,libtvg.so.$(MAJOR) -Wl,--no-undefined $(LDFLAGS) \
	  -o $@ $(OBJ) $(LAPACK_LIBS)
	ln -sf libtvg.so.$(VERSION) $(B)/libtvg.so.$(MAJOR)
	ln -sf libtvg.so.$(MAJOR) $(B)/libtvg.so

# Installing a LAPACK/BLAS package can move an alternative in "auto" mode (liblapack.so.3, the
# system default that every program gets) to the new package: deps records every alternative
# before installing and sets back, to the value it had, each one the install changed.
deps: ## install the Debian packages the project needs that are missing (apt-get; root or sudo)
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  SUDO=; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  before=$$(update-alternatives --get-selections 2>/dev/null); \
	  $$SUDO apt-get update && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y $$missing \
	    || exit 1; \
	  printf '%s\n' "$$before" | while read -r name mode value; do \
	    now=$$(update-alternatives --query "$$name" 2>/dev/null | sed -n 's/^Value: //p'); \
	    if [ -n "$$value" ] && [ -n "$$now" ] && [ "$$now" != "$$value" ]; then \
	      echo "make deps: $$name back to $$value (the install had made it $$now)"; \
	      $$SUDO update-alternatives --set "$$name" "$$value" >/dev/null || exit 1; \
	    fi; \
	  done; \
	fi

include mk/demo.mk mk/install.mk mk/test.mk mk/fuzz.mk mk/abi.mk mk/maint.mk

# The AVX-transition lint (tests/check_avx_transitions.py) holds for the default flags, GCC 12 or
# Clang 14 at -O2; other flags change what the compiler inlines and where it clears the upper
# register halves (at -O1 and -Os GCC leaves AVX functions without vzeroupper: a cost only).
ifeq ($(strip $(CFLAGS)),$(DEFAULT_CFLAGS))
AVX_LINT = @if command -v python3 > /dev/null; then python3 tests/check_avx_transitions.py $(OBJ); \
  else echo "check_avx_transitions: skipped (no python3)"; fi
else
AVX_LINT = @echo "check_avx_transitions: skipped (CFLAGS is not the default $(DEFAULT_CFLAGS))"
endif

# ---- aggregates ---------------------------------------------------------------------------------
check: $(TEST_BIN) $(LAPACK_FAIL_BIN) $(ROOTS_FAIL_BIN) $(SHARED) onelane-simd ## quick loop: the Check suites, the LAPACK-failure, root-finder-limit, export and AVX-transition checks, onelane-simd (installs nothing)
	$(RUN) $(TEST_BIN)
	$(RUN) $(LAPACK_FAIL_BIN)
	$(RUN) $(ROOTS_FAIL_BIN)
	bash tests/check_exports.sh $(SHARED)
	$(AVX_LINT)

# deps first, then a new make, so that the pkg-config calls above see the installed packages.
test: deps ## everything: deps, check, regen-check, format-check, ceres-check, fundamental-check, robust-f-real-check, simd-check, onelane-check, install-check, cmake-check, python-test, dask-check, abi-check, sanitizers, valgrind, fuzz replay, every LAPACK backend (CI)
	$(MAKE) check regen-check format-check ceres-check fundamental-check robust-f-real-check simd-check onelane-check
	$(MAKE) install-check cmake-check python-test dask-check abi-check sanitize tsan valgrind fuzz-replay backends-check

help: ## this list
	@echo "make TARGET (the default is all):"
	@awk -F ':[^#]*## ' '/^[a-z][-a-z ]*:.*## / { printf "  %-26s %s\n", $$1, $$2 }' $(MAKEFILE_LIST)
	@echo "Variables: PREFIX=$(PREFIX) DESTDIR= LIBDIR INCLUDEDIR PKGCONFIGDIR (install);"
	@echo "  CC CXX CFLAGS CXXFLAGS CPPFLAGS LDFLAGS; FUZZ_CC=$(FUZZ_CC) FUZZ_SECONDS=$(FUZZ_SECONDS) (fuzz);"
	@echo "  LAPACK_BACKEND=$(or $(LAPACK_BACKEND),) (empty: the system default; or one of $(BACKENDS))"
	@echo "  CPPFLAGS=-DTVG_NO_AVX2: no AVX2 code (SSE2 only); -DTVG_NO_VECTOR: one lane of plain double,"
	@echo "  no vector extensions and no AVX2 (src/simd.h; what compilers without GCC's extensions get)"

clean: ## remove build/ (and the Python package's setuptools build directory)
	rm -rf $(B) bindings/python/build bindings/python/tvg.egg-info

-include $(wildcard $(ALL_OBJ:.o=.d) $(addsuffix .d,$(PROGRAMS)))
