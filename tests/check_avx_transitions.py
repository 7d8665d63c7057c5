#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Lint of the compiled library (make check): no path leaves 256-bit (or 512-bit) vector code
for code compiled without AVX while the upper halves of the vector registers are dirty.

SSE instructions in the legacy encoding that run after 256-bit code without a vzeroupper pay a
transition each (src/avx2.h), and GCC 12 inserts no vzeroupper before calls within a file. For
each function of each object (objdump -dr) the state "upper halves dirty" is followed along the
control flow (jumps within the function, fall-through): set by an instruction on %ymm/%zmm,
cleared by vzeroupper. Reported where it is set at a call or a jump out of the function whose
target is outside the objects or one of their functions with legacy-encoded SSE instructions,
and at a return (its caller may be such a function); nothing when no object has legacy SSE code
(all of it VEX-encoded, -march=native). Indirect jumps end a path.
Usage: check_avx_transitions.py OBJECT...  (skipped without objdump)."""
import re
import shutil
import subprocess
import sys

FUNC = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSN = re.compile(r"^\s+([0-9a-f]+):\t(\S+)\s*(.*)$")
RELOC = re.compile(r"^\s+[0-9a-f]+: R_X86_64_\S+\s+([^-+\s]+)")
TARGET = re.compile(r"^([0-9a-f]+) <([^>+]+)(?:\+0x[0-9a-f]+)?>$")


def functions(path):
    """{name: [(addr, mnemonic, operands, relocation symbol or None)]} of one object."""
    out, cur = {}, None
    text = subprocess.run(["objdump", "-dr", "--no-show-raw-insn", path], check=True,
                          capture_output=True, text=True).stdout
    for line in text.splitlines():
        m = FUNC.match(line)
        if m:
            cur = out.setdefault(m.group(2), [])
            continue
        m = RELOC.match(line)
        if m and cur:
            a, mn, ops, _ = cur[-1]
            cur[-1] = (a, mn, ops, m.group(1))
            continue
        m = INSN.match(line)
        if m and cur is not None:
            cur.append((int(m.group(1), 16), m.group(2), m.group(3), None))
    return out


def legacy_sse(body):
    return any("%xmm" in ops and not mn.startswith("v") for _, mn, ops, _ in body)


def wide(ops):
    """Whether an instruction's operands name a 256-bit or 512-bit register."""
    return "%ymm" in ops or "%zmm" in ops


def leaves(body, name, obj, known):
    """The calls, jumps out and returns of one function reached with dirty upper halves."""
    index = {a: i for i, (a, _, _, _) in enumerate(body)}
    dirty_in = [None] * len(body)
    work = [(0, False)]
    found = []
    while work:
        i, dirty = work.pop()
        while i < len(body):
            if dirty_in[i] is not None and (dirty_in[i] or not dirty):
                break
            dirty_in[i] = dirty
            a, mn, ops, reloc = body[i]
            if mn in ("vzeroupper", "vzeroall"):
                dirty = False
            elif wide(ops):
                dirty = True
            t = TARGET.match(ops)
            inside = t and t.group(2) == name and reloc is None and int(t.group(1), 16) in index
            callee = reloc or (t.group(2) if t else ops)
            if mn.startswith("ret"):
                if dirty_in[i]:
                    found.append(f"{obj}: {name} returns at {a:x}")
                break
            if mn.startswith("call") or (mn.startswith("jmp") and not inside):
                if dirty_in[i] and (callee not in known or known[callee]):
                    found.append(f"{obj}: {name} {mn} {callee} at {a:x}")
                if mn.startswith("jmp"):
                    break
            elif mn.startswith("j") and inside:
                work.append((index[int(t.group(1), 16)], dirty))
                if mn.startswith("jmp"):
                    break
            elif mn.startswith("j"):  # an indirect jump
                break
            i += 1
    return found


def main(paths):
    if not shutil.which("objdump"):
        print("check_avx_transitions: skipped (no objdump)")
        return 0
    objs = {p: functions(p) for p in paths}
    # whether each function of the objects has legacy-encoded SSE (a file's own functions
    # first: static functions of different files may share a name)
    legacy = {p: {n: legacy_sse(b) for n, b in fs.items()} for p, fs in objs.items()}
    every = {n: v for ls in legacy.values() for n, v in ls.items()}
    any_legacy = any(every.values())
    found = []
    for p, fs in objs.items() if any_legacy else ():
        obj = p.rsplit("/", 1)[-1]
        known = dict(every, **legacy[p])
        for name, body in fs.items():
            if any(wide(ops) for _, _, ops, _ in body):
                found += leaves(body, name, obj, known)
    for f in found:
        print(f)
    if found:
        print("check_avx_transitions: vector code leaves for code without AVX with dirty upper "
              "halves (src/avx2.h)")
        return 1
    print(f"check_avx_transitions: {len(paths)} objects, no path from 256-bit code to a call, "
          "jump or return without vzeroupper")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
