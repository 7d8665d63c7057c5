# ---- generated sources --------------------------------------------------------------------------
.PHONY: regen regen-check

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
