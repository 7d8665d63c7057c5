/* SPDX-License-Identifier: MIT */
#include "tvg.h"

unsigned tvg_version_number(void)
{
    return TVG_VERSION_NUMBER;
}

const char *tvg_version_string(void)
{
    return TVG_VERSION_STRING;
}

const char *tvg_strerror(int status)
{
    switch (status) {
    case TVG_OK: return "success";
    case TVG_EINVAL: return "invalid argument (NULL, n too small, NaN/Inf or unknown method)";
    case TVG_ESIZE: return "struct_size too small";
    case TVG_EDEGENERATE: return "degenerate data: the input does not determine the answer";
    case TVG_ENOCONVERGE: return "iteration limit reached without convergence";
    case TVG_ELAPACK: return "LAPACK reported a failure";
    case TVG_ENOMEM: return "out of memory";
    default: return "unknown error";
    }
}
