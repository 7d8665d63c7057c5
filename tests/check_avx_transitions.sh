#!/bin/bash
# SPDX-License-Identifier: MIT
# Lint of the compiled library (make check): no function leaves 256-bit (or 512-bit) vector code
# for a call, a jump to another function or a return without vzeroupper in between. GCC 12 does
# not clear the upper halves before calls within a file, and SSE code run after 256-bit code
# with dirty upper halves pays a transition on every instruction (src/avx2.h). Usage:
# check_avx_transitions.sh OBJECT...  (skipped without objdump)
command -v objdump > /dev/null || { echo "check_avx_transitions: skipped (no objdump)"; exit 0; }
found=$(for o in "$@"; do
  objdump -d --no-show-raw-insn "$o" | awk -v obj="$(basename "$o")" '
    /^[0-9a-f]+ <.*>:$/ { fn = $2; dirty = 0; next }
    /%[yz]mm/ { dirty = 1 }
    /vzeroupper|vzeroall/ { dirty = 0 }
    dirty && /\tcall/ { print obj ": " fn " calls " $NF }
    dirty && /\tjmp/ && $NF ~ /^<[^+]*>$/ { print obj ": " fn " jumps to " $NF }
    dirty && /\tret/ { print obj ": " fn " returns" }'
done)
if [ -n "$found" ]; then
  echo "$found"
  echo "check_avx_transitions: vector code leaves for code without AVX with dirty upper halves"
  exit 1
fi
echo "check_avx_transitions: $# objects, no call, jump or return from 256-bit code without vzeroupper"
