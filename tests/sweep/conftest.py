"""Fixtures of the sweep suite (python/flexsim/sweeps.py): sweep files, Dask processes that stop
even when a test fails.

ctest sets PYTHONPATH=build/python, FLEXSIM_BINARY and FLEXSIM_SOURCE_DIR; by hand:
    PYTHONPATH=build/python FLEXSIM_BINARY=build/flexsim /usr/bin/python3 -m pytest tests/sweep
"""

import os
import pathlib
import signal
import subprocess

import pytest
import yaml

SOURCE = pathlib.Path(os.environ.get("FLEXSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("FLEXSIM_BINARY", SOURCE / "build" / "flexsim"))


def write_sweep(directory, spec):
    """Writes spec (a dict; `scene` a path relative to scenes/ or a mapping) as DIR/sweep.yaml."""
    spec = dict(spec)
    if isinstance(spec.get("scene"), str):
        spec["scene"] = str(SOURCE / "scenes" / spec["scene"])
    path = pathlib.Path(directory) / "sweep.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def start(args, **kw):
    """A process in its own process group (killed with the group at the end of the test)."""
    return subprocess.Popen([str(a) for a in args], start_new_session=True, **kw)


def stop(p):
    if p.poll() is None:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    p.wait(timeout=10)


@pytest.fixture
def processes():
    """A list to append Popen objects to; each one's process group is killed after the test."""
    started = []
    yield started
    for p in reversed(started):
        stop(p)


@pytest.fixture(scope="module")
def client():
    """The sweep's own LocalCluster (flexsim.sweeps.local_cluster) of two worker processes,
    shared by a module."""
    from distributed import Client
    from flexsim.sweeps import local_cluster

    cluster = local_cluster(2)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()
