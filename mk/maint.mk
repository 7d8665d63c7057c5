# ---- generated sources --------------------------------------------------------------------------
.PHONY: regen

# src/hyperls_table.c is generated and committed; regenerate after changing the generator.
regen: ## regenerate src/hyperls_table.c (after changing tools/gen_hyperls.py)
	python3 tools/gen_hyperls.py > src/hyperls_table.c
