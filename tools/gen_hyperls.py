#!/usr/bin/env python3
"""Generate src/hyperls_table.c and src/hyperls_table.h: HyperLS from moments of the data.

Every per-point term of M (eq. 11), N_T (eq. 37) and the second-order correction of eq. 41 of
Niitsuma, Rangarajan and Kanatani, "High Accuracy Homography Computation without Iterations", is
a polynomial in the f0-normalised coordinates (x, y, x', y') with coefficients that are constant
(M, N_T) or linear in the entries of M^- (the correction). Summing over the points therefore
reduces to 144 monomial moments  sum_a x^i y^j x'^k y'^l  (degree <= 2 in one image and <= 4 in
the other; stored in 150 slots, see the layout constants below), accumulated in one pass by
src/hyperls.c, and a fixed contraction of those moments with M^-. This script expands the literal
9x9 formulas of docs/SPEC.md section 1 symbolically (exact integer arithmetic, no external
packages) and writes the contraction as tables:

  M, N_T       A[o] += c mom[m]                  (tvg__hyperls_m, tvg__hyperls_nt)
  correction   P[k]  = sum c mom[m]               (tvg__hyperls_poly: the distinct polynomials)
               C[o] += G[g] P[k],  G = M^-        (tvg__hyperls_correction)

The 1941 (o, g) pairs of the correction share 554 distinct polynomials in the moments, so each is
evaluated once. hyperls_table.h carries the moment layout, the table sizes and types; src/hyperls.c
uses its constants, so that the layout is defined here only.

Run:  python3 tools/gen_hyperls.py OUTDIR    (writes OUTDIR/hyperls_table.c, OUTDIR/hyperls_table.h;
                                              OUTDIR is src/ for the committed files)
The test suite checks the generated tables against a literal per-point 9x9 evaluation.
"""
import os
import sys
from fractions import Fraction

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


GPAIR = {v: k for k, v in GIDX.items()}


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

# ---- the moment layout, in the order src/hyperls.c accumulates it -------------------------------
# Monomials of degree <= 4 in two variables (s, t): 1, s, t, s2, st, t2, s3, s2t, st2, t3, s4, ...
MONO2 = [(i - j, j) for i in range(5) for j in range(i + 1)]
NMONO = len(MONO2)                       # 15
MOM_A_ROWS = 6                           # block A: image-1 monomials of degree <= 2 ...
MOM_A_COLS = 16                          # ... times all 15 image-2 monomials, one zero pad per row
MOM_B_OFFSET = MOM_A_ROWS * MOM_A_COLS   # block B: image-1 monomials of degree 3-4 ...
MOM_B_COLS = 6                           # ... times the image-2 monomials of degree <= 2
NMOMENTS = MOM_B_OFFSET + (NMONO - MOM_A_ROWS) * MOM_B_COLS
assert MOM_A_COLS >= NMONO and MONO2[MOM_A_ROWS - 1] == (0, 2) and MONO2[MOM_B_COLS - 1] == (0, 2)
assert NMOMENTS <= 256  # m is an unsigned char in the tables


def moment_index(mono):
    """Block A: (x, y)-monomial i of degree <= 2 times (x', y')-monomial j of degree <= 4, rows
    padded to MOM_A_COLS so that the accumulation loop vectorises; block B: degree 3-4 times
    degree <= 2."""
    a, b, c, d = mono
    i = MONO2.index((a, b))
    j = MONO2.index((c, d))
    if i < MOM_A_ROWS:
        return MOM_A_COLS * i + j
    assert j < MOM_B_COLS, mono
    return MOM_B_OFFSET + MOM_B_COLS * (i - MOM_A_ROWS) + j


def entry(a, b):
    """Row-major index of the upper-triangle entry (a, b), a <= b, of a 9x9 matrix."""
    assert a <= b
    return 9 * a + b


def coef(c):
    assert Fraction(c).denominator == 1 and -128 <= c <= 127
    return int(c)


# ---- output -------------------------------------------------------------------------------------
WIDTH = 100
GENERATED = "/* Generated by tools/gen_hyperls.py; do not edit. */"


def initialisers(decl, items):
    """decl = { items, packed into lines of at most WIDTH columns };"""
    out = [decl + " = {"]
    line = "   "
    for it in items:
        s = " {%s}," % ", ".join(str(v) for v in it)
        if len(line) + len(s) > WIDTH:
            out.append(line)
            line = "   "
        line += s
    out.append(line)
    out.append("};")
    return out


def const_terms(mat):
    """(o, m, c) of A[o] += c mom[m], sorted by o, then m."""
    rows = []
    for a in range(9):
        for b in range(a, 9):
            for mono, c in sorted(mat[a][b].items()):
                rows.append((entry(a, b), moment_index(mono), coef(c)))
    return sorted(rows)


def correction_terms(mat):
    """The distinct polynomials of the correction and the contraction with M^-.

    Each (output entry o, entry g of M^-) pair carries a polynomial in the moments; P[k] numbers
    the distinct ones in the order they are first needed. Both lists are ordered so that
    consecutive terms update different accumulators (the additions pipeline) while each one still
    sums its terms in a fixed order: the polynomial terms (k, m, c) by their rank in the polynomial
    (ascending m), then k; the contraction terms (o, g, k) by g, then o."""
    groups = {}
    for a in range(9):
        for b in range(a, 9):
            for (mono, g), c in mat[a][b].items():
                key = (entry(a, b), entry(*GPAIR[g]))
                groups.setdefault(key, []).append((moment_index(mono), coef(c)))
    poly_id = {}
    contraction = []
    for key in sorted(groups):
        p = tuple(sorted(groups[key]))
        k = poly_id.setdefault(p, len(poly_id))
        contraction.append((key[0], key[1], k))
    polys = sorted((r, k, m, c) for p, k in poly_id.items() for r, (m, c) in enumerate(p))
    contraction.sort(key=lambda t: (t[1], t[0]))
    return [t[1:] for t in polys], contraction


HEADER = """\
   the first %(nmono2)d have degree <= 2. mom[] holds sum_a of monomial i of the image-1 point
   times monomial j of the image-2 point, both f0-normalised:
     i < TVG__MOM_A_ROWS (block A):  mom[TVG__MOM_A_COLS * i + j], j < TVG__NMONO, and a
       zero pad for TVG__NMONO <= j < TVG__MOM_A_COLS, so that the rows vectorise;
     i >= TVG__MOM_A_ROWS (block B): mom[TVG__MOM_B_OFFSET + TVG__MOM_B_COLS * (i -
       TVG__MOM_A_ROWS) + j], j < TVG__MOM_B_COLS.

   Entries o (output) and g (of G = M^-) of the tables are row-major indices 9 i + j, i <= j, of
   symmetric 9x9 matrices: the tables write the upper triangle only. */
#ifndef TVG_HYPERLS_TABLE_H
#define TVG_HYPERLS_TABLE_H

#define TVG__NMONO %(nmono)d
#define TVG__MOM_A_ROWS %(a_rows)d
#define TVG__MOM_A_COLS %(a_cols)d
#define TVG__MOM_B_OFFSET %(b_offset)d
#define TVG__MOM_B_COLS %(b_cols)d
#define TVG__NMOMENTS %(nmoments)d /* %(distinct)d distinct moments and the padding */

#define TVG__HYPERLS_M_LEN %(nm)d
#define TVG__HYPERLS_NT_LEN %(nn)d
#define TVG__HYPERLS_NPOLY %(npoly)d /* distinct polynomials of the correction */
#define TVG__HYPERLS_POLY_LEN %(npt)d /* their terms */
#define TVG__HYPERLS_CORRECTION_LEN %(ncorr)d

/* A[o] += c mom[m], from A = 0: sum_a of the per-point M (eq. 11) and N_T (eq. 37). */
struct tvg__moment_term {
    unsigned char o, m;
    signed char c;
};
/* P[k] += c mom[m], from P = 0: the distinct polynomials of the correction. Sorted by the rank of
   the term in its polynomial, then k (consecutive terms update different P[k]; each P[k] sums its
   terms in ascending m). */
struct tvg__poly_term {
    unsigned short k;
    unsigned char m;
    signed char c;
};
/* C[o] += G[g] P[k], from C = 0: sum_a of the per-point correction of eq. 41. Sorted by g, then o
   (consecutive terms update different C[o]; each C[o] sums its terms in ascending g). */
struct tvg__correction_term {
    unsigned char o, g;
    unsigned short k;
};

extern const struct tvg__moment_term tvg__hyperls_m[TVG__HYPERLS_M_LEN];
extern const struct tvg__moment_term tvg__hyperls_nt[TVG__HYPERLS_NT_LEN];
extern const struct tvg__poly_term tvg__hyperls_poly[TVG__HYPERLS_POLY_LEN];
extern const struct tvg__correction_term tvg__hyperls_correction[TVG__HYPERLS_CORRECTION_LEN];

#endif /* TVG_HYPERLS_TABLE_H */"""


def mono_name(e):
    """'s^2 t' for the exponents e = (2, 1) of (s, t)."""
    f = [v + ("^%d" % k if k > 1 else "") for v, k in zip("st", e) if k > 0]
    return " ".join(f) or "1"


def header(nm, nn, npoly, npt, ncorr):
    names = ", ".join(mono_name(e) for e in MONO2)
    distinct = MOM_A_ROWS * NMONO + (NMONO - MOM_A_ROWS) * MOM_B_COLS
    lines = ["/* SPDX-License-Identifier: MIT */", GENERATED,
             "/* The moment layout and the tables that contract the moments into M, N_T and the",
             "   correction of HyperLS (src/hyperls.c).",
             "",
             "   Monomials n = 0 .. TVG__NMONO - 1 of degree <= 4 in two variables (s, t):"]
    line = "    "
    for w in (names + ";").split(" "):
        if len(line) + 1 + len(w) > WIDTH:
            lines.append(line)
            line = "    "
        line += " " + w
    lines.append(line)
    lines += (HEADER % dict(nmono2=MOM_B_COLS, nmono=NMONO, a_rows=MOM_A_ROWS, a_cols=MOM_A_COLS,
                            b_offset=MOM_B_OFFSET, b_cols=MOM_B_COLS, nmoments=NMOMENTS,
                            distinct=distinct, nm=nm, nn=nn, npoly=npoly, npt=npt,
                            ncorr=ncorr)).split("\n")
    return lines


def source(m_terms, nt_terms, polys, contraction):
    out = ["/* SPDX-License-Identifier: MIT */", GENERATED,
           "/* The tables declared (and laid out) in hyperls_table.h. */",
           '#include "hyperls_table.h"', ""]
    out += initialisers("const struct tvg__moment_term tvg__hyperls_m[TVG__HYPERLS_M_LEN]",
                        m_terms)
    out.append("")
    out += initialisers("const struct tvg__moment_term tvg__hyperls_nt[TVG__HYPERLS_NT_LEN]",
                        nt_terms)
    out.append("")
    out += initialisers("const struct tvg__poly_term tvg__hyperls_poly[TVG__HYPERLS_POLY_LEN]",
                        polys)
    out.append("")
    out += initialisers("const struct tvg__correction_term "
                        "tvg__hyperls_correction[TVG__HYPERLS_CORRECTION_LEN]", contraction)
    return out


def write(path, lines):
    text = "\n".join(lines) + "\n"
    assert all(len(l) <= WIDTH for l in text.split("\n")), path
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(text)


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        sys.stderr.write("usage: python3 tools/gen_hyperls.py OUTDIR  (an existing directory)\n")
        return 2
    # Symmetry is part of the contract of the tables: check it here, once.
    C = correction()
    for a in range(9):
        for b in range(9):
            assert C[a][b] == C[b][a] and M[a][b] == M[b][a] and NT[a][b] == NT[b][a]
    m_terms, nt_terms = const_terms(M), const_terms(NT)
    polys, contraction = correction_terms(C)
    npoly = len(set(t[0] for t in polys))
    assert max(t[2] for t in contraction) < 65536
    write(os.path.join(argv[1], "hyperls_table.h"),
          header(len(m_terms), len(nt_terms), npoly, len(polys), len(contraction)))
    write(os.path.join(argv[1], "hyperls_table.c"), source(m_terms, nt_terms, polys, contraction))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
