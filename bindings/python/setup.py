# SPDX-License-Identifier: MIT
"""Build script: the metadata is in pyproject.toml; only the version is computed here, read from
the C header, so that the library and the bindings have one version defined in one place."""
import pathlib
import re

from setuptools import setup

# This directory is bindings/python of the source tree; the header is two levels up.
HEADER = pathlib.Path(__file__).resolve().parent.parent.parent / "include" / "tvg.h"


def header_version(path=HEADER):
    """"major.minor.patch" from the TVG_VERSION_* defines of tvg.h."""
    try:
        text = path.read_text()
    except OSError as e:
        raise SystemExit("tvg: the version is read from %s, which is missing (%s); build from "
                         "the source tree" % (path, e)) from None
    parts = []
    for part in ("MAJOR", "MINOR", "PATCH"):
        m = re.search(r"^#define TVG_VERSION_%s (\d+)\s*$" % part, text, re.M)
        if not m:
            raise SystemExit("tvg: no TVG_VERSION_%s in %s" % (part, path))
        parts.append(m.group(1))
    return ".".join(parts)


setup(version=header_version())
