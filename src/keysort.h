/* SPDX-License-Identifier: MIT */
/* Sorting indices by a double (src/keysort.c): the double's order as an unsigned integer key,
   and a stable least-significant-byte radix sort of (key, index) entries. The engine ranks
   PROSAC's points with it and the plane analysis groups coincident points; glibc's qsort of
   the same took several times as long through its comparison callback. */
#ifndef TVG_KEYSORT_H
#define TVG_KEYSORT_H

#include <stddef.h>
#include <stdint.h>

typedef struct tvg__keyed {
    uint64_t key;
    size_t index;
} tvg__keyed;

/* An unsigned integer in the increasing order of v (not NaN; -0 and +0 alike). */
uint64_t tvg__ascending_key(double v);

/* a[0..n) sorted by key, stably (equal keys keep their order); tmp: n entries of scratch. */
void tvg__radix_sort(tvg__keyed *a, tvg__keyed *tmp, size_t n);

#endif /* TVG_KEYSORT_H */
