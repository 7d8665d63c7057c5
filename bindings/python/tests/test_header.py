# SPDX-License-Identifier: MIT
"""pytest that the bindings mirror include/tvg.h: what the header defines is read from the header
itself here, so that the Python side cannot drift from it unnoticed."""
import pathlib
import re

import pytest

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


def header_enums():
    """{enum name: {member name: value}} of every enum in tvg.h, by C's rules (a member without
    "= value" is the previous one plus 1)."""
    enums = {}
    for name, body in re.findall(r"enum\s+(\w+)\s*\{(.*?)\}", header_text(), re.S):
        members, value = {}, -1
        for item in filter(None, (i.strip() for i in body.split(","))):
            member, _, given = (x.strip() for x in item.partition("="))
            value = int(given, 0) if given else value + 1
            members[member] = value
        enums[name] = members
    return enums


# C enum -> (Python enum, the prefix of its C member names)
MIRRORS = {"tvg_status": (tvg.Status, "TVG_"),
           "tvg_homography_method": (tvg.HomographyMethod, "TVG_HOMOGRAPHY_"),
           "tvg_correct_method": (tvg.CorrectMethod, "TVG_CORRECT_"),
           "tvg_fundamental_method": (tvg.FundamentalMethod, "TVG_FUNDAMENTAL_")}
# Python names that cannot be the C suffix (an identifier cannot start with a digit).
RENAMED = {"EIGHTPOINT": "8POINT"}


def test_every_header_enum_is_mirrored():
    assert set(header_enums()) == set(MIRRORS)


@pytest.mark.parametrize("c_name", sorted(MIRRORS))
def test_enum_names_and_values_are_the_headers(c_name):
    kind, prefix = MIRRORS[c_name]
    assert {prefix + RENAMED.get(m.name, m.name): m.value for m in kind} == header_enums()[c_name]


def test_version_is_the_headers():
    v = "%s.%s.%s" % tuple(define("TVG_VERSION_" + p) for p in ("MAJOR", "MINOR", "PATCH"))
    assert define("TVG_VERSION_STRING") == '"%s"' % v
    assert tvg.__version__ == v
    assert _lib.lib.tvg_version_string().decode() == v
    assert int(define("TVG_VERSION_MAJOR")) == _lib.MAJOR
