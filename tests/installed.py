"""What the tests of an installed flexsim share (install_tree.py, pip_venv.py, deb_package.py)."""
import os
import subprocess
import sys


def run(cmd, **kw):
    """Runs cmd, failing the test with its output if it fails."""
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"FAILED: {' '.join(map(str, cmd))} (exit {p.returncode})\n{p.stdout}\n{p.stderr}")
    return p.stdout


def clean_env(**extra):
    """The environment without the build's PYTHONPATH and FLEXSIM_BINARY (the installed flexsim
    has to stand alone), with `extra` added."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "FLEXSIM_BINARY")}
    env.update(extra)
    return env
