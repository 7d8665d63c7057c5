#!/usr/bin/env python3
"""Write the seed inputs of tests/fuzz/corpus/ (valid calls the fuzzers then mutate), in the byte
format of tests/fuzz/fuzz_input.h: a count, a method, a flags byte, then values as tag 140 + 8 raw
bytes."""
import math
import os
import struct
import sys


def raw(v):
    return bytes([140]) + struct.pack("<d", v)


def homography_seeds():
    hn = [[0.431, 0.260, -0.433], [0.260, 0.431, -0.433], [0.209, 0.209, -0.178]]
    f0 = 600.0
    pts1, pts2 = [], []
    for i in range(8):
        x, y = 400 + 47.0 * (i % 3), 400 + 51.0 * (i // 3) + 3 * i
        w = hn[2][0] * x / f0 + hn[2][1] * y / f0 + hn[2][2]
        u = f0 * (hn[0][0] * x / f0 + hn[0][1] * y / f0 + hn[0][2]) / w
        v = f0 * (hn[1][0] * x / f0 + hn[1][1] * y / f0 + hn[1][2]) / w
        pts1 += [x, y]
        pts2 += [u + 0.3 * math.sin(i), v - 0.2 * math.cos(i)]
    for method in range(7):
        yield "h_method%d" % method, bytes([8, method, 0]) + b"".join(map(raw, pts1 + pts2))
    yield "h_flags", bytes([8, 5, 0x3F, 140]) + struct.pack("<d", 600.0) + b"".join(
        map(raw, [1e-10])) + bytes([3, 4, 40]) + b"".join(map(raw, pts1 + pts2))


def correct_seeds():
    K = [[1200, 0, 200], [0, 1200, 200], [0, 0, 1]]
    P1 = [1200, 0, 200, 0, 0, 1200, 200, 0, 0, 0, 1, 0]
    for name, C in (("lateral", (2.0, 0.2, 0.3)), ("forward", (0.2, 0.1, 2.0))):
        P2 = []
        for r in range(3):
            row = K[r]
            P2 += [row[0], row[1], row[2], -(row[0] * C[0] + row[1] * C[1] + row[2] * C[2])]
        p1, p2 = [], []
        for i in range(6):
            X = (-1 + 0.4 * i, 0.5 - 0.3 * i, 10.0)
            for P, out in ((P1, p1), (P2, p2)):
                w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11]
                out += [(P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3]) / w + 0.4,
                        (P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7]) / w - 0.3]
        body = b"".join(map(raw, P1 + P2 + p1 + p2))
        for method in range(4):
            yield "c_%s_%d" % (name, method), bytes([6, method, 0]) + body
        yield "c_%s_inplace" % name, bytes([6, 1, 16]) + body


def main(root):
    for target, seeds in (("homography", homography_seeds()), ("correct", correct_seeds())):
        d = os.path.join(root, target)
        os.makedirs(d, exist_ok=True)
        for name, data in seeds:
            with open(os.path.join(d, "seed_" + name), "wb") as f:
                f.write(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "tests/fuzz/corpus")
