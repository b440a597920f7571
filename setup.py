"""The Python module for pip (pyproject.toml; docs/install.md):

    /usr/bin/python3 -m venv --system-site-packages VENV
    VENV/bin/python -m pip install --no-index --no-build-isolation .

The pure-Python files are python/flexsim/; the binding flexsim._core is the project's CMake target
flexsim_core (python/CMakeLists.txt), built in FLEXSIM_BUILD_DIR if set, else in build/ when `make`
has configured it (then nothing is compiled twice), else in build-pip/ (configured here, without
the tests and benchmarks).  setuptools' own files go to build-pip/ too, out of the source folders.
"""

import os
import pathlib
import re
import shutil
import subprocess
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
PIP_BUILD = ROOT / "build-pip"


def version():
    """The project's version, CMakeLists.txt's (the C++ module reports the same as __version__)."""
    return re.search(r"project\(flexsim VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)


def cmake_build_dir():
    if "FLEXSIM_BUILD_DIR" in os.environ:
        return pathlib.Path(os.environ["FLEXSIM_BUILD_DIR"]).resolve()
    return ROOT / "build" if (ROOT / "build" / "CMakeCache.txt").exists() else PIP_BUILD / "cmake"


class CMakeBuild(build_ext):
    """flexsim._core from CMake: configure (if new), build the one target, copy the module."""

    def build_extension(self, ext):
        build = cmake_build_dir()
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                                   "-DFLEXSIM_BUILD_TESTS=OFF", "-DFLEXSIM_BUILD_BENCH=OFF"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "flexsim_core", "-j", str(os.cpu_count())])
        built = build / "python" / "flexsim" / ("_core" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.exists():
            raise SystemExit(f"setup.py: {built} was not built: the module is built for Debian's /usr/bin/python3 "
                             "(python/CMakeLists.txt); install it with that Python or a venv made from it")
        dest = pathlib.Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, dest)


PIP_BUILD.mkdir(exist_ok=True)
setup(
    version=version(),
    packages=["flexsim"],
    package_dir={"": "python"},
    ext_modules=[Extension("flexsim._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(PIP_BUILD / "setuptools")}, "egg_info": {"egg_base": str(PIP_BUILD)}},
)
