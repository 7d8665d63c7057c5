/* SPDX-License-Identifier: MIT */
/* Turning fuzzer bytes into the doubles, counts and options of tvg calls: every value is one tag
   byte, which either picks an edge value (NaN, infinities, zeros, denormals, 1e300, image-sized
   numbers), repeats an earlier value (duplicate and collinear sets), or takes the next 8 bytes as a
   raw double. */
#ifndef TVG_FUZZ_INPUT_H
#define TVG_FUZZ_INPUT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef struct fuzz_input {
    const uint8_t *p;
    size_t n;
    double last[4];
} fuzz_input;

static inline unsigned fuzz_byte(fuzz_input *in)
{
    if (in->n == 0)
        return 0;
    in->n--;
    return *in->p++;
}

static inline double fuzz_double(fuzz_input *in)
{
    static const double edge[16] = {0.0,   -0.0,   1.0,    -1.0,   600.0, 400.0,   1e6,  -1e6,
                                    1e300, -1e300, 5e-324, 1e-300, 0.5,   123.456, 1e-8, 2.0};
    const unsigned tag = fuzz_byte(in);
    double v;
    if (tag < 16)
        v = edge[tag];
    else if (tag < 20)
        v = tag == 16 ? NAN : tag == 17 ? INFINITY : tag == 18 ? -INFINITY : -NAN;
    else if (tag < 40)
        v = in->last[tag % 4];
    else if (tag < 140)
        v = (double)(tag - 40) * 8.0; /* small integers: grids, collinear sets */
    else {
        uint8_t b[8] = {0};
        size_t k;
        for (k = 0; k < 8; k++)
            b[k] = (uint8_t)fuzz_byte(in);
        memcpy(&v, b, sizeof v);
    }
    in->last[tag % 4] = v;
    return v;
}

static inline void fuzz_fill(fuzz_input *in, double *a, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++)
        a[i] = fuzz_double(in);
}

#endif
