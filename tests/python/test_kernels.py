"""Kernels built on demand from Python: a scene beyond the catalogue goes through the core's
Model::build, the same C++ as the command line (runtime/dynamics/kernel_provider.cpp), with its
progress lines on stderr.  Each case runs in a child process with a cache folder of its own."""

import os
import subprocess
import sys

import flexsim

# a fixed unit with 5 transverse modes: unit_s5_r0_fixed, not in the catalogue (0-4)
SCENE = """environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 0, mode: locked}
    modes: 5
    deflection: {initial: [0.05, 0, 0, 0, 0]}
simulation: {t_end: 0.2, output_dt: 0.1, integrator: bdf, rtol: 1e-8}
"""

RUN = f"""
import flexsim
r = flexsim.Simulation(flexsim.Scene.from_yaml({SCENE!r})).run()
print(len(r.t), r.t[-1])
"""


def child(cache, **env):
    return subprocess.run([sys.executable, "-c", RUN], capture_output=True, text=True,
                          env=dict(os.environ, FLEXSIM_KERNEL_CACHE=str(cache), **env))


def test_a_scene_beyond_the_catalogue_builds_its_kernels_once(tmp_path):
    first = child(tmp_path)
    assert first.returncode == 0, first.stderr
    assert first.stdout.split() == ["3", "0.2"]
    for stage in ("building it into", "derivation", "code", "compilation", "ready in"):
        assert f"flexsim kernels: unit_s5_r0_fixed: {stage}" in first.stderr, first.stderr
    again = child(tmp_path)
    assert again.returncode == 0, again.stderr
    assert "flexsim kernels" not in again.stderr and again.stdout == first.stdout


def test_building_switched_off_is_a_scene_error_with_the_remedy(tmp_path):
    r = child(tmp_path, FLEXSIM_KERNELS_ON_DEMAND="0")
    assert r.returncode != 0
    assert "units[0].modes: unit_s5_r0_fixed is not in the catalogue" in r.stderr, r.stderr
    assert "FLEXSIM_KERNELS_ON_DEMAND=0 keeps it from being built: unset it" in r.stderr
    assert flexsim.SceneError.__name__ in r.stderr
