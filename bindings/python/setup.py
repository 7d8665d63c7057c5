# SPDX-License-Identifier: MIT
"""Build script: the metadata is in pyproject.toml. Two things are done here:

- the version is read from include/tvg.h, so that the library and the bindings have one version
  defined in one place;
- libtvg is compiled from the C sources (a C99 compiler and liblapacke-dev are all it needs) and
  put inside the package, next to _lib.py, which loads it from there. The wheel is therefore
  platform-specific but not tied to a Python version (ctypes, no Python C API): tagged py3-none-
  <platform>.

The C sources are those of the source tree this directory sits in (bindings/python of the tvg
tree), or, in an sdist, the copy under csrc/ that the sdist command puts there. The Makefile at
the top of the tree stays the build of record for C users; the flags below are its library flags.
"""
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.command.sdist import sdist
from setuptools.dist import Distribution

HERE = pathlib.Path(__file__).resolve().parent
SDIST_TREE = HERE / "csrc"  # the C sources inside an sdist
SOURCE_TREE = HERE.parent.parent  # bindings/python -> the tvg tree


def c_tree():
    """The directory holding include/tvg.h and src/*.c."""
    for root in (SDIST_TREE, SOURCE_TREE):
        if (root / "include" / "tvg.h").is_file() and (root / "src").is_dir():
            return root
    raise SystemExit("tvg: no C sources (include/tvg.h, src/*.c) in %s or %s; build from the tvg "
                     "source tree or from its sdist" % (SDIST_TREE, SOURCE_TREE))


def header_version():
    """"major.minor.patch" from the TVG_VERSION_* defines of tvg.h."""
    path = c_tree() / "include" / "tvg.h"
    text = path.read_text()
    parts = []
    for part in ("MAJOR", "MINOR", "PATCH"):
        m = re.search(r"^#define TVG_VERSION_%s (\d+)\s*$" % part, text, re.M)
        if not m:
            raise SystemExit("tvg: no TVG_VERSION_%s in %s" % (part, path))
        parts.append(m.group(1))
    return ".".join(parts)


def lapack_libs():
    """The link flags of LAPACKE and LAPACK/BLAS, as the Makefile's LAPACK_LIBS."""
    try:
        out = subprocess.run(["pkg-config", "--libs", "lapacke"], capture_output=True, text=True,
                             check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        out = ["-llapacke"]
    return out + ["-llapack", "-lblas", "-lm"]


def library_name(major):
    return "libtvg.%d.dylib" % major if sys.platform == "darwin" else "libtvg.so.%d" % major


def build_library(tree, build_temp, out_dir):
    """Compiles tree/src/*.c into out_dir/libtvg.so.MAJOR (the name _lib.py loads)."""
    cc = shlex.split(os.environ.get("CC", "cc"))
    cflags = shlex.split(os.environ.get("CFLAGS", "-O2 -g"))
    ldflags = shlex.split(os.environ.get("LDFLAGS", ""))
    proj = ["-std=c99", "-fPIC", "-fvisibility=hidden", "-DTVG_BUILDING",
            "-I%s" % (tree / "include"), "-I%s" % (tree / "src")]
    major = int(header_version().split(".")[0])
    objdir = pathlib.Path(build_temp) / "libtvg"
    objdir.mkdir(parents=True, exist_ok=True)
    sources = sorted((tree / "src").glob("*.c"))

    def compile_one(src):
        obj = objdir / (src.stem + ".o")
        subprocess.run(cc + proj + cflags + ["-c", str(src), "-o", str(obj)], check=True)
        return str(obj)

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        objects = list(pool.map(compile_one, sources))
    name = library_name(major)
    if sys.platform == "darwin":
        shared = ["-dynamiclib", "-install_name", "@rpath/" + name]
    else:
        shared = ["-shared", "-Wl,-soname,%s" % name, "-Wl,--no-undefined"]
    out = pathlib.Path(out_dir) / name
    out.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run(cc + shared + ldflags + ["-o", str(out)] + objects + lapack_libs(), check=True)
    return out


class BuildPyWithLibrary(build_py):
    """build_py, then libtvg compiled into the package directory of the build."""

    def run(self):
        super().run()
        temp = self.get_finalized_command("build").build_temp
        build_library(c_tree(), temp, pathlib.Path(self.build_lib) / "tvg")


class SdistWithSources(sdist):
    """The sdist carries the C sources (and tvg.h, which also gives the version) under csrc/."""

    def make_release_tree(self, base_dir, files):
        super().make_release_tree(base_dir, files)
        tree, dest = c_tree(), pathlib.Path(base_dir) / "csrc"
        for sub, pattern in (("include", "tvg.h"), ("src", "*.[ch]")):
            (dest / sub).mkdir(parents=True, exist_ok=True)
            for f in (tree / sub).glob(pattern):
                shutil.copy2(f, dest / sub / f.name)


class BinaryDistribution(Distribution):
    """The package holds a compiled library: platlib, a platform wheel."""

    def has_ext_modules(self):
        return True


cmdclass = {"build_py": BuildPyWithLibrary, "sdist": SdistWithSources}
try:  # setuptools >= 70.1 has its own bdist_wheel; older ones use the wheel package's
    from setuptools.command.bdist_wheel import bdist_wheel
except ImportError:
    try:
        from wheel.bdist_wheel import bdist_wheel
    except ImportError:
        bdist_wheel = None
if bdist_wheel is not None:
    class BdistWheelAnyPython(bdist_wheel):
        """py3-none-<platform>: the library is loaded by ctypes, not linked to Python."""

        def get_tag(self):
            return ("py3", "none") + tuple(super().get_tag()[2:])

    cmdclass["bdist_wheel"] = BdistWheelAnyPython

setup(version=header_version(), cmdclass=cmdclass, distclass=BinaryDistribution)
