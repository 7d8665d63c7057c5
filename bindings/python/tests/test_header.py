# SPDX-License-Identifier: MIT
"""pytest that the bindings mirror include/tvg.h: what the header defines is read from the header
itself here, so that the Python side cannot drift from it unnoticed."""
import pathlib
import re

import tvg
from tvg import _lib

HEADER = pathlib.Path(__file__).resolve().parent.parent.parent.parent / "include" / "tvg.h"


def header_text():
    """tvg.h without its comments, which contain commas, '=' and names of their own."""
    return re.sub(r"/\*.*?\*/", " ", HEADER.read_text(), flags=re.S)


def define(name):
    m = re.search(r"^#define %s (.+?)\s*$" % name, header_text(), re.M)
    assert m, "no #define %s in %s" % (name, HEADER)
    return m.group(1)


def test_version_is_the_headers():
    v = "%s.%s.%s" % tuple(define("TVG_VERSION_" + p) for p in ("MAJOR", "MINOR", "PATCH"))
    assert define("TVG_VERSION_STRING") == '"%s"' % v
    assert tvg.__version__ == v
    assert _lib.lib.tvg_version_string().decode() == v
    assert int(define("TVG_VERSION_MAJOR")) == _lib.MAJOR
