/* SPDX-License-Identifier: MIT */
#include "keysort.h"

#include <string.h>

uint64_t tvg__ascending_key(double v)
{
    uint64_t u;
    v += 0.0;
    memcpy(&u, &v, sizeof u);
    return u >> 63 ? ~u : u | 0x8000000000000000ULL;
}

void tvg__radix_sort(tvg__keyed *a, tvg__keyed *tmp, size_t n)
{
    tvg__keyed *src = a, *dst = tmp, *t;
    int shift;
    for (shift = 0; shift < 64; shift += 8) {
        size_t count[256] = {0}, i, sum = 0;
        int b;
        for (i = 0; i < n; i++)
            count[(src[i].key >> shift) & 255]++;
        if (n == 0 || count[(src[0].key >> shift) & 255] == n)
            continue; /* every key has this byte: the pass would not move anything */
        for (b = 0; b < 256; b++) {
            const size_t c = count[b];
            count[b] = sum;
            sum += c;
        }
        for (i = 0; i < n; i++)
            dst[count[(src[i].key >> shift) & 255]++] = src[i];
        t = src, src = dst, dst = t;
    }
    if (src != a)
        memcpy(a, src, n * sizeof *a);
}
