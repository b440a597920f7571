"""Forward dynamics from Python (Simulation.accel) against `flexsim accel` and the linear model's B."""

import numpy as np
import pytest

import flexsim
from conftest import SOURCE, cli, scene_path

SCENES = [scene_path("case1.yaml"), scene_path("fig8.yaml"), scene_path("cantilever.yaml"),
          SOURCE / "tests" / "scenes" / "good" / "ground_two_units.yaml"]


def cli_accel(path):
    out = {}
    for line in cli("accel", path).stdout.splitlines():
        name, value, unit = line.split()   # NAME VALUE UNIT (rad/s^2 for the angles, m/s^2 otherwise)
        assert unit in ("rad/s^2", "m/s^2"), line
        out[name] = float(value)
    return out


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_accel_equals_the_command_line(path):
    sim = flexsim.Simulation(flexsim.Scene.load(path))
    qdd, lam = sim.accel(0.0, sim.q, sim.qd)
    assert qdd.shape == (len(sim.coordinates),) and qdd.dtype == np.float64
    assert lam.shape == (len(sim.specified),)
    assert sim.specified == [c for c in sim.coordinates if sim.coordinate_modes[c] in ("locked", "ramps")]
    ref = cli_accel(path)
    index = {c: i for i, c in enumerate(sim.coordinates)}
    checked = 0
    for name, value in ref.items():
        if name.startswith("beta_"):
            continue   # the joint deflection's acceleration (psi'' - eta''): not a coordinate
        mine = qdd[index[name]] - (qdd[index["theta"]] if name == "pitch" else 0.0)   # pitch'' = psi_1'' - theta''
        # the command line prints 12 significant digits
        assert mine == pytest.approx(value, rel=1e-11, abs=1e-300), name
        checked += 1
    assert checked >= 1


def test_accel_state_and_inputs():
    sim = flexsim.Simulation(flexsim.Scene.load(scene_path("fig8.yaml")))
    assert sim.inputs == ["pitch", "alpha_1", "length_1"]
    q, qd = sim.q, sim.qd
    a0, l0 = sim.accel(0.0, q, qd, u=np.zeros(3))
    lm = flexsim.linearize(sim)
    rate_row = {name[:-5]: i for i, name in enumerate(lm.states) if name.endswith("_rate")}
    for j, name in enumerate(sim.inputs):
        u = np.zeros(3)
        u[j] = 1.0
        a1, _ = sim.accel(0.0, q, qd, u=u)
        col = np.array([a1[sim.coordinates.index(c)] - a0[sim.coordinates.index(c)] for c in rate_row])
        B = np.array([lm.B[i, j] for i in rate_row.values()])
        # q'' is affine in u: the difference is B's column up to rounding of a0 (|a0| ~ 1e2 here)
        assert np.allclose(col, B, rtol=1e-9, atol=1e-12 * np.abs(a0).max()), name
    # accel does not change the simulation's own inputs
    assert [sim.input(n) for n in sim.inputs] == [0.0, 0.0, 0.0]
    with pytest.raises(ValueError):
        sim.accel(0.0, q[:-1], qd)
    with pytest.raises(KeyError):
        sim.set_input("theta", 1.0)


def test_solver_is_the_scenes_and_both_give_the_same_accelerations():
    # simulation: {solver}: auto is the articulated recursion; the multipliers give the same q''
    # and Lambda to round-off (tests/forward_dynamics_test.cpp bounds it per chain from the
    # conditioning; here case 1: measured 4.6e-15 relative in q'', 1.3e-15 in Lambda; bound 1e-12)
    scene = flexsim.Scene.load(SCENES[0])
    sim = flexsim.Simulation(scene)
    assert sim.solver == "articulated"
    text = SCENES[0].read_text().replace("simulation: {", "simulation: {solver: multipliers, ", 1)
    assert text != SCENES[0].read_text()
    other = flexsim.Simulation(flexsim.Scene.from_yaml(text))
    assert other.solver == "multipliers"
    qa, la = sim.accel(0.0, sim.q, sim.qd)
    qm, lm = other.accel(0.0, other.q, other.qd)
    assert np.max(np.abs(qa - qm)) <= 1e-12 * np.max(np.abs(qm))
    assert np.max(np.abs(la - lm)) <= 1e-12 * np.max(np.abs(lm))
