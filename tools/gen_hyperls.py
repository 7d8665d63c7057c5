#!/usr/bin/env python3
"""Generate src/hyperls_table.c: the HyperLS weight matrix as moments of the data.

Every per-point term of M (eq. 11), N_T (eq. 37) and the second-order correction of eq. 41 is a
polynomial in the f0-normalised coordinates (x, y, x', y') with coefficients that are constant (M,
N_T) or linear in the entries of M^- (the correction). Summing over the points therefore reduces to
144 monomial moments (stored in 150 slots, see moment_index)  sum_a x^i y^j x'^k y'^l  (degree <= 2 in one image and <= 4 in the other),
accumulated in one pass, and a fixed contraction of those moments with M^-. This script expands
the literal 9x9 formulas of SPEC.md section 1 symbolically (exact integer arithmetic, no external
packages) and writes the contraction as tables.

Run:  python3 tools/gen_hyperls.py > src/hyperls_table.c
The test suite checks the generated tables against a literal per-point 9x9 evaluation.
"""
from fractions import Fraction
from itertools import product

# ---- polynomials in (x, y, u, v): dict {(a, b, c, d): coefficient}; u = x', v = y' -------------

def padd(p, q, s=1):
    r = dict(p)
    for k, c in q.items():
        r[k] = r.get(k, 0) + s * c
        if r[k] == 0:
            del r[k]
    return r


def pmul(p, q):
    r = {}
    for k1, c1 in p.items():
        for k2, c2 in q.items():
            k = tuple(a + b for a, b in zip(k1, k2))
            r[k] = r.get(k, 0) + c1 * c2
    return {k: c for k, c in r.items() if c != 0}


ONE = {(0, 0, 0, 0): 1}
X = {(1, 0, 0, 0): 1}
Y = {(0, 1, 0, 0): 1}
U = {(0, 0, 1, 0): 1}
V = {(0, 0, 0, 1): 1}
ZERO = {}


def neg(p):
    return {k: -c for k, c in p.items()}


# ---- xi_k and T_k of eq. 8 and 15 in f0-normalised units (f0 -> 1) -------------------------------
xi = [
    [ZERO, ZERO, ZERO, neg(X), neg(Y), neg(ONE), pmul(X, V), pmul(Y, V), V],
    [X, Y, ONE, ZERO, ZERO, ZERO, neg(pmul(X, U)), neg(pmul(Y, U)), neg(U)],
    [neg(pmul(X, V)), neg(pmul(Y, V)), neg(V), pmul(X, U), pmul(Y, U), U, ZERO, ZERO, ZERO],
]
VARS = [X, Y, U, V]


def deriv(p, var):
    r = {}
    for k, c in p.items():
        if k[var] > 0:
            kk = list(k)
            kk[var] -= 1
            kk = tuple(kk)
            r[kk] = r.get(kk, 0) + c * k[var]
    return r


T = [[[deriv(xi[k][i], c) for c in range(4)] for i in range(9)] for k in range(3)]


def v0(k, l):
    """V0^(kl) = T_k T_l^T (eq. 18), 9x9 polynomials."""
    m = [[ZERO] * 9 for _ in range(9)]
    for i in range(9):
        for j in range(9):
            acc = {}
            for c in range(4):
                acc = padd(acc, pmul(T[k][i][c], T[l][j][c]))
            m[i][j] = acc
    return m


V0 = [[v0(k, l) for l in range(3)] for k in range(3)]

# ---- expressions linear in G = M^- (symmetric): dict {(monomial, g): coefficient} ---------------
GIDX = {}
for i in range(9):
    for j in range(i, 9):
        GIDX[(i, j)] = len(GIDX)


def gi(i, j):
    return GIDX[(min(i, j), max(i, j))]


def lin_add(a, b, s=1):
    for k, c in b.items():
        a[k] = a.get(k, 0) + s * c
        if a[k] == 0:
            del a[k]


def lin_scale_poly(lin, p):
    r = {}
    for (mono, g), c in lin.items():
        for k2, c2 in p.items():
            kk = (tuple(a + b for a, b in zip(mono, k2)), g)
            r[kk] = r.get(kk, 0) + c * c2
    return {k: c for k, c in r.items() if c != 0}


def lin_of(p, g):
    return {(k, g): c for k, c in p.items()}


def correction():
    """sum_{k,l} tr[G V0^(kl)] xi_k xi_l^T + (xi_k, G xi_l) V0^(kl) + 2 S[V0^(kl) G xi_k xi_l^T]."""
    out = [[{} for _ in range(9)] for _ in range(9)]
    for k in range(3):
        for l in range(3):
            v = V0[k][l]
            tr = {}
            for i in range(9):
                for j in range(9):
                    lin_add(tr, lin_of(v[j][i], gi(i, j)))
            quad = {}
            for i in range(9):
                for j in range(9):
                    lin_add(quad, lin_of(pmul(xi[k][i], xi[l][j]), gi(i, j)))
            # G xi_k as a vector of linear expressions
            gx = []
            for b in range(9):
                e = {}
                for c in range(9):
                    lin_add(e, lin_of(xi[k][c], gi(b, c)))
                gx.append(e)
            vgx = []
            for a in range(9):
                e = {}
                for b in range(9):
                    if v[a][b]:
                        lin_add(e, lin_scale_poly(gx[b], v[a][b]))
                vgx.append(e)
            for a in range(9):
                for b in range(9):
                    lin_add(out[a][b], lin_scale_poly(tr, pmul(xi[k][a], xi[l][b])))
                    lin_add(out[a][b], lin_scale_poly(quad, v[a][b]))
                    # 2 S[A] = A + A^T with A = V0 G xi_k xi_l^T
                    lin_add(out[a][b], lin_scale_poly(vgx[a], xi[l][b]))
                    lin_add(out[b][a], lin_scale_poly(vgx[a], xi[l][b]))
    return out


def plain_sum(f):
    """sum_k f(k) for the constant-coefficient matrices M and N_T."""
    out = [[{} for _ in range(9)] for _ in range(9)]
    for k in range(3):
        for a in range(9):
            for b in range(9):
                out[a][b] = padd(out[a][b], f(k, a, b))
    return out


M = plain_sum(lambda k, a, b: pmul(xi[k][a], xi[k][b]))
NT = plain_sum(lambda k, a, b: V0[k][k][a][b])

# ---- monomial moments, in the order src/hyperls.c accumulates them ------------------------------
MONO2 = [(i - j, j) for i in range(5) for j in range(i + 1)]  # 1, x, y, x2, xy, y2, x3, ...


def moment_index(mono):
    """Block A: (x, y)-monomial i of degree <= 2 times (x', y')-monomial j of degree <= 4, rows
    padded to 16 so that the accumulation loop vectorises; block B: degree 3-4 times <= 2."""
    a, b, c, d = mono
    i = MONO2.index((a, b))
    j = MONO2.index((c, d))
    if i < 6:
        return i * 16 + j
    assert j < 6, mono
    return 96 + (i - 6) * 6 + j


def emit_const(name, mat):
    rows = []
    for a in range(9):
        for b in range(a, 9):
            for mono, c in sorted(mat[a][b].items()):
                assert Fraction(c).denominator == 1
                rows.append((GIDX[(a, b)], moment_index(mono), int(c)))
    print("const struct tvg__moment_term %s[%d] = {" % (name, len(rows)))
    for o, m, c in rows:
        print("    {%d, %d, %d}," % (o, m, c))
    print("};")
    return len(rows)


def emit_correction(mat):
    """Terms grouped by (output entry o, entry g of M^-): u[o] += G[g] * sum_k c_k mom[m_k]."""
    groups = {}
    for a in range(9):
        for b in range(a, 9):
            for (mono, g), c in mat[a][b].items():
                assert Fraction(c).denominator == 1
                groups.setdefault((GIDX[(a, b)], g), []).append((moment_index(mono), int(c)))
    keys = sorted(groups)
    print("const struct tvg__correction_group tvg__hyperls_correction_groups[%d] = {" % len(keys))
    start = 0
    for o, g in keys:
        print("    {%d, %d, %d}," % (o, g, len(groups[(o, g)])))
        start += len(groups[(o, g)])
    print("};")
    print()
    print("const struct tvg__correction_term tvg__hyperls_correction[%d] = {" % start)
    for key in keys:
        for m, c in sorted(groups[key]):
            print("    {%d, %d}," % (m, c))
    print("};")
    return len(keys), start


def main():
    # Symmetry is part of the contract of the tables: check it here, once.
    C = correction()
    for a in range(9):
        for b in range(9):
            assert C[a][b] == C[b][a] and M[a][b] == M[b][a] and NT[a][b] == NT[b][a]
    print("/* Generated by tools/gen_hyperls.py: do not edit. */")
    print("/* Upper-triangle entry index o of a symmetric 9x9 matrix, (i, j) with i <= j, row by row;")
    print("   moment index m as documented in tools/gen_hyperls.py (moment_index). */")
    print('#include "hyperls.h"')
    print()
    nm = emit_const("tvg__hyperls_m", M)
    print()
    nn = emit_const("tvg__hyperls_nt", NT)
    print()
    ng, nc = emit_correction(C)
    print()
    print("const size_t tvg__hyperls_m_len = %d;" % nm)
    print("const size_t tvg__hyperls_nt_len = %d;" % nn)
    print("const size_t tvg__hyperls_correction_groups_len = %d;" % ng)
    print("const size_t tvg__hyperls_correction_len = %d;" % nc)


if __name__ == "__main__":
    main()
