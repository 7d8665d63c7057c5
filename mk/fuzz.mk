# ---- fuzzing -------------------------------------------------------------------------------------
# libFuzzer targets (clang) for every public entry point; the replay driver runs the committed
# corpus with the normal compiler under ASan+UBSan in make test; .ci/run also fuzzes each target
# for FUZZ_SECONDS. A crash leaves its input in build/fuzz/: fix it, then add it to the corpus.
.PHONY: fuzz fuzz-replay fuzz-run

FUZZ_TARGETS := homography correct robustf
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
FUZZ_FLAGS := -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_CFLAGS = $(FUZZ_FLAGS) -std=c99 -Iinclude -Isrc -Itests/fuzz

# The library and the targets instrumented by $(FUZZ_CC) in build/fuzz/obj/ and build/fuzz/tests/;
# the replay drivers link the targets and the ASan+UBSan library as mk/test.mk compiles them.
FUZZ_BIN := $(patsubst %,$(B)/fuzz/fuzz_%,$(FUZZ_TARGETS))
REPLAY_BIN := $(patsubst %,$(B)/fuzz/replay_%,$(FUZZ_TARGETS))
FUZZ_OBJ := $(patsubst src/%.c,$(B)/fuzz/obj/%.o,$(SRC))
FUZZ_TARGET_OBJ := $(patsubst %,$(B)/fuzz/tests/fuzz_%.o,$(FUZZ_TARGETS))
REPLAY_OBJ := $(patsubst %,$(B)/san/tests/fuzz/fuzz_%.o,$(FUZZ_TARGETS) main)
$(eval $(call objects,$(B)/fuzz/obj,src,FUZZ_CC,FUZZ_CFLAGS))
$(eval $(call objects,$(B)/fuzz/tests,tests/fuzz,FUZZ_CC,FUZZ_CFLAGS))
ALL_OBJ += $(FUZZ_OBJ) $(FUZZ_TARGET_OBJ) $(REPLAY_OBJ)

$(FUZZ_BIN): $(B)/fuzz/fuzz_%: $(B)/fuzz/tests/fuzz_%.o $(FUZZ_OBJ)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) $< $(FUZZ_OBJ) -o $@ $(LAPACK_LIBS)

$(REPLAY_BIN): $(B)/fuzz/replay_%: $(B)/san/tests/fuzz/fuzz_%.o $(B)/san/tests/fuzz/fuzz_main.o $(SAN_OBJ)
	@mkdir -p $(@D)
	$(CC) $(SAN_FLAGS) $< $(B)/san/tests/fuzz/fuzz_main.o $(SAN_OBJ) -o $@ $(LAPACK_LIBS) $(LDFLAGS)

fuzz: $(FUZZ_BIN) ## build the libFuzzer targets (clang) in build/fuzz/
fuzz-replay: $(REPLAY_BIN) ## run the committed corpus tests/fuzz/corpus/ under ASan + UBSan
	@for t in $(FUZZ_TARGETS); do \
	  $(RUN) ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 $(B)/fuzz/replay_$$t tests/fuzz/corpus/$$t || exit 1; \
	done

fuzz-run: fuzz ## fuzz each target for FUZZ_SECONDS (default 60); a crash fails and stays in build/fuzz/
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(B)/fuzz/new_$$t; \
	  $(RUN) $(B)/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -artifact_prefix=$(B)/fuzz/$$t- \
	    -print_final_stats=1 $(B)/fuzz/new_$$t tests/fuzz/corpus/$$t 2>&1 | tail -4 || exit 1; \
	  test -z "$$(ls $(B)/fuzz/$$t-* 2>/dev/null)" || { echo "fuzz-run: $$t crashed"; exit 1; }; \
	done
