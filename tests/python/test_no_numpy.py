"""A Python without numpy gets one line naming Debian's /usr/bin/python3, not a traceback
(python/flexsim/__init__.py; docs/install.md)."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

BUILD_PYTHON = os.path.abspath(os.environ["PYTHONPATH"].split(os.pathsep)[0])   # build/python (CMakeLists.txt's python_pytest)


def assert_one_line(python, cwd):
    p = subprocess.run([str(python), "-c", "import flexsim"], capture_output=True, text=True, cwd=cwd,
                       env={**os.environ, "PYTHONPATH": BUILD_PYTHON})
    assert p.returncode == 1 and p.stdout == "", (p.returncode, p.stdout, p.stderr)
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    assert "numpy" in lines[0] and "/usr/bin/python3" in lines[0] and str(python) in lines[0], lines[0]


def test_a_venv_without_the_system_packages(tmp_path):
    """Debian's Python in a venv without --system-site-packages: the same interpreter, no numpy."""
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(tmp_path / "venv")], check=True)
    assert_one_line(tmp_path / "venv" / "bin" / "python", tmp_path)


def test_the_first_python3_on_path(tmp_path):
    """The python3 a user types: on this machine pyenv's, which has no numpy."""
    python = shutil.which("python3")
    if python is None or pathlib.Path(python).resolve() == pathlib.Path("/usr/bin/python3").resolve():
        pytest.skip("the first python3 on PATH is Debian's")
    has_numpy = subprocess.run([python, "-c", "import numpy"], capture_output=True).returncode == 0
    if has_numpy:
        pytest.skip(f"{python} has numpy")
    p = subprocess.run([python, "-c", "import sys; print(sys.executable)"], capture_output=True, text=True)
    assert_one_line(pathlib.Path(p.stdout.strip()), tmp_path)
