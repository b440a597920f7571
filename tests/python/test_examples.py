"""The scripts of examples/ run and write what they say (short runs)."""

import os
import subprocess
import sys

import numpy as np
import pytest

import flexsim

from conftest import SOURCE

EXAMPLES = SOURCE / "examples"


def run(script, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"), timeout=300)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_payload_study(tmp_path):
    out = run("payload_study.py", "--out", tmp_path, "--t-end", 10)
    peaks = [float(line.split("=")[1].split()[0]) for line in out.splitlines() if line.startswith("payload")]
    assert len(peaks) == 9 and all(p > 0 for p in peaks)
    assert (tmp_path / "payload_study.png").stat().st_size > 10000


def test_payload_studys_explanation_states_its_runs_numbers():
    """The docstring's numbers (300 s at 170 kg: the platform's amplitude down to 0.20 m, beta
    111 deg, tip 813 mm; 250 kg: the platform keeps 1 m) are the study's own, to the digits shown."""
    import importlib.util
    import re

    spec = importlib.util.spec_from_file_location("payload_study", EXAMPLES / "payload_study.py")
    study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study)
    doc = " ".join(study.__doc__.split())
    case1 = flexsim.Scene.load(SOURCE / "scenes" / "case1.yaml")
    band, outside = study.study(case1, 170, 300.0), study.study(case1, 250, 300.0)
    said = re.search(r"at 170 kg the platform's end amplitude falls from 1 m to (\S+) m and the joint "
                     r"deflection beta reaches (\d+) deg \(peak tip deflection (\d+) mm\)", doc)
    assert said, doc
    assert said.groups() == (f"{band['platform']:.2f}", f"{band['beta']:.0f}", f"{band['tip'] * 1e3:.0f}")
    assert outside["platform"] >= 0.99 and outside["beta"] < 31   # "at 250 kg and above ... 0.99-1 m ... below 31 deg"


def test_pd_controller(tmp_path):
    out = run("pd_controller.py", "--out", tmp_path, "--t-end", 20)
    err = float(out.split("alpha error after")[1].split(":")[1].split()[0])
    assert abs(err) < 0.1   # degrees of the 10 degree slew left after 20 s (1.7 settling times)
    assert (tmp_path / "pd_controller.png").stat().st_size > 10000


def test_linear_case1(tmp_path):
    out = run("linear_case1.py", "--out", tmp_path)
    assert "inputs:  alpha_1" in out
    z = np.load(tmp_path / "linear_case1.npz")
    assert z["A"].shape == (10, 10) and z["B"].shape == (10, 1) and "tip_defl_1" in list(z["outputs"])
    assert (tmp_path / "linear_case1.png").stat().st_size > 10000
