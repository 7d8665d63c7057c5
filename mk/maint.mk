# ---- generated sources and formatting -----------------------------------------------------------
.PHONY: regen regen-check format format-check

# src/hyperls_table.c and src/hyperls_table.h are generated and committed: `python3
# tools/gen_hyperls.py OUTDIR` writes OUTDIR/hyperls_table.c and OUTDIR/hyperls_table.h.
# regen-check generates into build/regen/ and fails on any difference from the committed files.
GENERATED := src/hyperls_table.c src/hyperls_table.h
REGEN_DIR := $(B)/regen

regen: ## regenerate src/hyperls_table.c and .h (after changing tools/gen_hyperls.py)
	python3 tools/gen_hyperls.py src

regen-check: ## the committed src/hyperls_table.c and .h equal what tools/gen_hyperls.py generates
	rm -rf $(REGEN_DIR)
	mkdir -p $(REGEN_DIR)
	python3 tools/gen_hyperls.py $(REGEN_DIR)
	@bad=; for f in $(GENERATED); do \
	  diff -u $$f $(REGEN_DIR)/$$(basename $$f) || bad="$$bad $$f"; \
	done; \
	if [ -n "$$bad" ]; then \
	  echo "regen-check: not what tools/gen_hyperls.py generates:$$bad (make regen)"; exit 1; \
	fi; \
	echo "regen-check: $(GENERATED) are up to date"

# clang-format (Debian's, version 14) with .clang-format on every git-tracked C and C++ file but
# the generated ones and examples/readme.c, which is the README's C example character for character
# (install-check compares them): reformat both together by hand if ever needed.
CLANG_FORMAT ?= clang-format
FORMAT_EXCLUDE := $(GENERATED) examples/readme.c
FORMAT_FILES = $(filter-out $(FORMAT_EXCLUDE),$(shell git ls-files '*.c' '*.h' '*.cpp' '*.hpp' 2>/dev/null))
FORMAT_READY = command -v $(CLANG_FORMAT) >/dev/null || { echo "$@: no $(CLANG_FORMAT) (make deps)"; exit 1; }; \
  test -n "$(FORMAT_FILES)" || { echo "$@: no git-tracked C/C++ files (not a git checkout?)"; exit 1; }

format: ## rewrite the C and C++ sources in place with clang-format (.clang-format)
	@$(FORMAT_READY)
	$(CLANG_FORMAT) -i $(FORMAT_FILES)

format-check: ## fail, listing them, if sources are not clang-formatted (make format)
	@$(FORMAT_READY)
	@bad=; for f in $(FORMAT_FILES); do \
	  out=$$($(CLANG_FORMAT) --dry-run -Werror --ferror-limit=1 "$$f" 2>&1) || { \
	    bad="$$bad $$f"; \
	    case "$$out" in *clang-format-violations*) ;; *) printf '%s\n' "$$out" >&2 ;; esac; \
	  }; \
	done; \
	if [ -n "$$bad" ]; then \
	  echo "format-check: not formatted (make format):"; printf '  %s\n' $$bad; exit 1; \
	fi; \
	echo "format-check: $(words $(FORMAT_FILES)) files formatted"
