# ---- ABI guard ----------------------------------------------------------------------------------
# abi/libtvg.abi (abidw) and abi/libtvg.symbols are the committed baseline: any difference of the
# built library fails, so an ABI change must update the baseline in the same commit (make
# abi-update) and say why. abidiff's exit status is a bit field; every non-zero bit fails here.
.PHONY: abi-check abi-update

abi-check: all ## compare the shared library's ABI and exported symbols with the baseline in abi/
	@abidiff --headers-dir1 include --headers-dir2 include abi/libtvg.abi $(SHARED) || \
	  { echo "abi-check: the ABI differs from abi/libtvg.abi (make abi-update if intended)"; exit 1; }
	@nm -D --defined-only $(SHARED) | awk '$$2 ~ /^[TDBRV]$$/ {print $$3}' | sort | \
	  diff -u abi/libtvg.symbols - || \
	  { echo "abi-check: exported symbols differ from abi/libtvg.symbols"; exit 1; }
	@echo "abi-check: ABI and exported symbols equal the baseline in abi/"

abi-update: all ## rewrite the baseline abi/libtvg.abi and abi/libtvg.symbols (intended ABI changes)
	abidw --headers-dir include --no-corpus-path --no-comp-dir-path $(SHARED) > abi/libtvg.abi
	nm -D --defined-only $(SHARED) | awk '$$2 ~ /^[TDBRV]$$/ {print $$3}' | sort > abi/libtvg.symbols
