# SPDX-License-Identifier: MIT
"""Loading libtvg, and the C declarations the bindings mirror (enums, structs, the ctypes
prototype of every exported function), in one place. tests/test_header.py checks the enums
against tvg.h."""
import ctypes
import ctypes.util
import enum
import os
import pathlib

import numpy as np

# The major version (ABI) whose declarations these bindings mirror, checked against the library
# at load. Not the package version: it is written here on purpose, so that a major bump in tvg.h
# fails (tests/test_header.py) until the declarations below have been reviewed.
MAJOR = 0


class Status(enum.IntEnum):
    """Status codes (enum tvg_status): TvgError.status holds one. OK = 0; EINVAL bad input (NULL,
    n too small, NaN/Inf, unknown method, bad option); ESIZE struct_size too small; EDEGENERATE
    the data do not determine the answer; ENOCONVERGE iteration limit; ELAPACK; ENOMEM."""
    OK = 0
    EINVAL = 1
    ESIZE = 2
    EDEGENERATE = 3
    ENOCONVERGE = 4
    ELAPACK = 5
    ENOMEM = 6


class HomographyMethod(enum.IntEnum):
    """Homography estimators (enum tvg_homography_method); functions also take the lower-case
    names: "ls", "dlt", "taubin", "hyperls" (the default), "fns", "onestep"."""
    LS = 0
    DLT = 1
    TAUBIN = 2
    HYPERLS = 3
    FNS = 4
    ONESTEP = 5


class CorrectMethod(enum.IntEnum):
    """Correction methods (enum tvg_correct_method); functions also take the lower-case names:
    "optimal" (the default), "first_order", "hartley_sturm"."""
    OPTIMAL = 0
    FIRST_ORDER = 1
    HARTLEY_STURM = 2


class FundamentalMethod(enum.IntEnum):
    """enum tvg_fundamental_method: TVG_FUNDAMENTAL_8POINT (EIGHTPOINT here: a Python name cannot
    start with a digit), TVG_FUNDAMENTAL_LS, ..."""
    EIGHTPOINT = 0
    LS = 1
    TAUBIN = 2
    HYPERLS = 3
    ML = 4


class HomographyOptions(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("max_iter", ctypes.c_int32),
                ("f0", ctypes.c_double), ("tol", ctypes.c_double),
                ("fns_init", ctypes.c_int32), ("reserved", ctypes.c_int32)]


class HomographyResult(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("iterations", ctypes.c_int32),
                ("residual_rms", ctypes.c_double)]


class CorrectOptions(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("max_iter", ctypes.c_int32),
                ("f0", ctypes.c_double), ("tol", ctypes.c_double)]


class CorrectResult(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("max_iterations", ctypes.c_int32),
                ("n_failed", ctypes.c_uint64), ("n_exact", ctypes.c_uint64)]


class RobustOptions(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("max_trials", ctypes.c_int32),
                ("threshold", ctypes.c_double), ("confidence", ctypes.c_double),
                ("seed", ctypes.c_uint64), ("refine_method", ctypes.c_int32),
                ("reserved", ctypes.c_int32),
                ("quality", ctypes.POINTER(ctypes.c_double))]  # since 0.2


class RobustResult(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("trials", ctypes.c_int32),
                ("n_inliers", ctypes.c_uint64), ("inlier_rms", ctypes.c_double)]


class FundamentalOptions(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("max_iter", ctypes.c_int32),
                ("f0", ctypes.c_double), ("tol", ctypes.c_double)]


class FundamentalResult(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("iterations", ctypes.c_int32),
                ("residual_rms", ctypes.c_double), ("cost", ctypes.c_double)]


def _candidates():
    """TVG_LIBRARY alone when set; else the library built into this package, then the system's."""
    env = os.environ.get("TVG_LIBRARY")
    if env:
        yield env
        return
    here = pathlib.Path(__file__).resolve().parent
    for name in ("libtvg.so.%d" % MAJOR, "libtvg.so", "libtvg.dylib", "tvg.dll"):
        if (here / name).exists():
            yield str(here / name)
    found = ctypes.util.find_library("tvg")
    if found:
        yield found
    yield "libtvg.so.%d" % MAJOR


def _load():
    errors = []
    for path in _candidates():
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            errors.append("%s: %s" % (path, e))
            continue
        lib.tvg_version_number.restype = ctypes.c_uint
        lib.tvg_version_number.argtypes = []
        major = lib.tvg_version_number() // 10000
        if major != MAJOR:
            raise OSError("tvg: %s has major version %d, these bindings need %d"
                          % (path, major, MAJOR))
        return lib, path
    raise OSError("tvg: cannot load libtvg, which pip builds into the package (reinstall it: pip "
                  "install ./bindings/python), or set TVG_LIBRARY to its path: "
                  + "; ".join(errors))


lib, path = _load()

_d = ctypes.POINTER(ctypes.c_double)
_i = ctypes.POINTER(ctypes.c_int)
_sz = ctypes.c_size_t


def _arr(ndim):
    return np.ctypeslib.ndpointer(np.float64, ndim=ndim, flags="C_CONTIGUOUS")


def _out(ndim):
    return np.ctypeslib.ndpointer(np.float64, ndim=ndim, flags="C_CONTIGUOUS,WRITEABLE")


# name: (restype, argtypes). Outputs that may be NULL are plain pointers (None passes NULL).
PROTOTYPES = {
    "tvg_version_number": (ctypes.c_uint, []),
    "tvg_version_string": (ctypes.c_char_p, []),
    "tvg_strerror": (ctypes.c_char_p, [ctypes.c_int]),
    "tvg_homography_options_init": (None, [ctypes.POINTER(HomographyOptions)]),
    "tvg_homography_result_init": (None, [ctypes.POINTER(HomographyResult)]),
    "tvg_homography_estimate": (ctypes.c_int, [_arr(2), _arr(2), _sz, ctypes.c_int,
                                               ctypes.POINTER(HomographyOptions), _out(2),
                                               ctypes.POINTER(HomographyResult)]),
    "tvg_homography_kcr": (ctypes.c_int, [_arr(2), _arr(2), _sz, _arr(2), ctypes.c_double, _d,
                                          _d]),
    "tvg_homography_error": (ctypes.c_int, [_arr(2), _arr(2), ctypes.c_double, _d]),
    "tvg_robust_options_init": (None, [ctypes.POINTER(RobustOptions)]),
    "tvg_robust_result_init": (None, [ctypes.POINTER(RobustResult)]),
    "tvg_homography_robust": (ctypes.c_int, [_arr(2), _arr(2), _sz, ctypes.POINTER(RobustOptions),
                                             ctypes.POINTER(HomographyOptions), _out(2),
                                             ctypes.c_void_p, ctypes.POINTER(RobustResult)]),
    "tvg_correct_options_init": (None, [ctypes.POINTER(CorrectOptions)]),
    "tvg_correct_result_init": (None, [ctypes.POINTER(CorrectResult)]),
    "tvg_correct_matches": (ctypes.c_int, [_arr(2), _arr(2), _arr(2), _sz, ctypes.c_int,
                                           ctypes.POINTER(CorrectOptions), _out(2), _out(2), _d,
                                           _i, ctypes.POINTER(CorrectResult)]),
    "tvg_triangulate_dlt": (ctypes.c_int, [_arr(2), _arr(2), _arr(2), _arr(2), _sz, _out(2)]),
    "tvg_triangulate_optimal": (ctypes.c_int, [_arr(2), _arr(2), _arr(2), _arr(2), _sz,
                                               ctypes.c_int, ctypes.POINTER(CorrectOptions),
                                               _out(2), _d, _i]),
    "tvg_fundamental_from_cameras": (ctypes.c_int, [_arr(2), _arr(2), _out(2)]),
    "tvg_fundamental_options_init": (None, [ctypes.POINTER(FundamentalOptions)]),
    "tvg_fundamental_result_init": (None, [ctypes.POINTER(FundamentalResult)]),
    "tvg_fundamental_estimate": (ctypes.c_int, [_arr(2), _arr(2), _sz, ctypes.c_int,
                                                ctypes.POINTER(FundamentalOptions), _out(2),
                                                ctypes.POINTER(FundamentalResult)]),
    "tvg_fundamental_kcr": (ctypes.c_int, [_arr(2), _arr(2), _sz, _arr(2), ctypes.c_double,
                                           _d, _d]),
    "tvg_fundamental_error": (ctypes.c_int, [_arr(2), _arr(2), ctypes.c_double, _d]),
}

# ---- robust fundamental matrix and relative pose (tvg 0.2) ----
PROTOTYPES.update({
    "tvg_fundamental_robust": (ctypes.c_int, [_arr(2), _arr(2), _sz, ctypes.POINTER(RobustOptions),
                                              ctypes.POINTER(FundamentalOptions), _out(2),
                                              ctypes.c_void_p, ctypes.POINTER(RobustResult)]),
    "tvg_relative_pose": (ctypes.c_int, [_arr(2), _arr(2), _arr(2), _arr(2), _arr(2), _sz,
                                         _out(2), _out(2), _out(1), ctypes.POINTER(_sz)]),
})

for _name, (_res, _args) in PROTOTYPES.items():
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args


def _checked(struct, init):
    s = struct()
    init(ctypes.byref(s))
    if s.struct_size != ctypes.sizeof(struct):
        raise OSError("tvg: %s layout differs from the library's (struct_size %d, binding %d)"
                      % (struct.__name__, s.struct_size, ctypes.sizeof(struct)))
    return s


def homography_options():
    return _checked(HomographyOptions, lib.tvg_homography_options_init)


def homography_result():
    return _checked(HomographyResult, lib.tvg_homography_result_init)


def correct_options():
    return _checked(CorrectOptions, lib.tvg_correct_options_init)


def correct_result():
    return _checked(CorrectResult, lib.tvg_correct_result_init)


def robust_options():
    return _checked(RobustOptions, lib.tvg_robust_options_init)


def robust_result():
    return _checked(RobustResult, lib.tvg_robust_result_init)


def fundamental_options():
    return _checked(FundamentalOptions, lib.tvg_fundamental_options_init)


def fundamental_result():
    return _checked(FundamentalResult, lib.tvg_fundamental_result_init)
