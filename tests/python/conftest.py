"""Shared fixtures of the Python suite: the flexsim executable and the source tree.

ctest sets PYTHONPATH=build/python, FLEXSIM_BINARY and FLEXSIM_SOURCE_DIR (python/CMakeLists.txt);
by hand: PYTHONPATH=build/python FLEXSIM_BINARY=build/flexsim /usr/bin/python3 -m pytest tests/python
"""

import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("FLEXSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("FLEXSIM_BINARY", SOURCE / "build" / "flexsim"))


def cli(*args, check=True):
    """Runs the flexsim executable; returns the CompletedProcess (text)."""
    r = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"flexsim {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


@pytest.fixture
def source():
    return SOURCE


def scene_path(name):
    return SOURCE / "scenes" / name
