"""The linear model: eigenvalues against `flexsim modes` and MODEL.md §8's closed forms, derivatives
against finite differences of the forward dynamics, the files of `flexsim linearize`."""

import json

import numpy as np
import pytest
import scipy.signal

import flexsim
from conftest import cli, scene_path

LAMBDA_1 = 1.87510406871196116645   # first root of cos x cosh x = -1 (clamped-free)
LAMBDA_FF = 4.73004074486270402602  # first root of cos x cosh x = 1 (free-free)


@pytest.mark.parametrize("name", ["case1.yaml", "case2.yaml", "fig8.yaml", "cantilever.yaml"])
def test_eigenvalues_equal_flexsim_modes(name):
    report = json.loads(cli("modes", scene_path(name), "--json").stdout)
    modes = [m for m in report["modes"] if m["root"] == "pair"]   # the oscillatory ones, as frequencies()
    cli_w = np.array([m["omega_rad_s"] for m in modes])
    lm = flexsim.linearize(flexsim.Scene.load(scene_path(name)))
    # the same matrix, eigenvalues by numpy instead of Eigen
    assert np.allclose(lm.frequencies(), cli_w, rtol=1e-9)
    for m in modes:   # Hz and period from the same omega
        assert m["frequency_hz"] == pytest.approx(m["omega_rad_s"] / (2 * np.pi), rel=1e-15)
        assert m["period_s"] == pytest.approx(2 * np.pi / m["omega_rad_s"], rel=1e-15)
    labels = [[(d["coordinate"], d["role"]) for d in m["dominant"]] for m in modes]
    if name == "case1.yaml":   # the unit's bending, the platform's bending, the libration
        assert labels[3][0] == ("delta_1_1", "link bending")
        assert labels[2][0] == ("platform_delta_1", "platform bending")
        assert ("pitch", "libration") in labels[0] and ("psi_1", "joint") in labels[0]
    py_modes = flexsim.modes(flexsim.Scene.load(scene_path(name)))
    assert [[(c, round(s, 12)) for c, s in m[1]] for m in py_modes] == \
        [[(d["coordinate"], round(d["share"], 12)) for d in m["dominant"]] for m in modes]
    # still the list of (omega, dominant) pairs it was, and beside it the whole report, every digit
    assert isinstance(py_modes, list) and all(isinstance(m, tuple) and len(m) == 2 for m in py_modes)
    assert py_modes.report == report


def test_closed_forms():
    cant = flexsim.linearize(flexsim.Scene.load(scene_path("cantilever.yaml")))
    exact = LAMBDA_1**2 * np.sqrt(5.5e5 / (200 / 7.5 * 7.5**4))
    # about the deflected initial state the differences' rounding, eps |f| / (h |f'|) at h = 1e-4
    # of the component's size (linearize.cpp), is left: measured 1.7e-12; bound 1e-11
    assert cant.frequencies() == pytest.approx([exact], rel=1e-11)
    assert cant.states == ["delta_1_1", "delta_1_1_rate"]
    # the free-free platform in orbit: lambda^2 sqrt(EI/(rho L^4)) and the pitch libration at
    # sqrt(3) n0, both exact for this model at pitch 0 (the gravity gradient and the orbit's
    # rotation add no stiffness to the along-track bending: physics_test's Frequencies).  About
    # the equilibrium the differences are of small accelerations, the Richardson step's
    # truncation on the tidal torque ~ sin 2 psi is of h^4: round-off is left (measured 4.4e-16
    # and 2.2e-16; bound 1e-14, 50 eps)
    plat = flexsim.Scene.from_dict({"name": "plat", "environment": {"type": "orbit", "altitude": 400e3},
                                    "platform": {"mass": 120000, "length": 120, "EI": 5.5e8, "modes": 1,
                                                 "pitch": {"initial_deg": 0, "mode": "free"}}})
    w = flexsim.linearize(plat).frequencies()
    n0 = np.sqrt(3.986004418e14 / (6378.137e3 + 400e3) ** 3)
    assert w[0] == pytest.approx(np.sqrt(3) * n0, rel=1e-14)
    assert w[1] == pytest.approx(LAMBDA_FF**2 * np.sqrt(5.5e8 / (1000 * 120**4)), rel=1e-14)


def rate_rows_by_differences(sim, lm, h):
    """A's rate rows by central differences of sim.accel in each state component (step h)."""
    q0, qd0 = sim.q, sim.qd
    cols = []
    for name in lm.states:
        rate = name.endswith("_rate")
        c = sim.coordinates.index(name[:-5] if rate else name)
        ap, am = [], []
        for sign, out in ((1, ap), (-1, am)):
            q, qd = q0.copy(), qd0.copy()
            (qd if rate else q)[c] += sign * h
            out.append(sim.accel(lm.t, q, qd)[0])
        cols.append((ap[0] - am[0]) / (2 * h))
    rows = [sim.coordinates.index(n[:-5]) for n in lm.states if n.endswith("_rate")]
    return np.array(cols).T[rows]


@pytest.mark.parametrize("name", ["case1.yaml", "fig8.yaml"])
def test_derivatives_against_finite_differences(name):
    sim = flexsim.Simulation(flexsim.Scene.load(scene_path(name)))
    lm = flexsim.linearize(sim)
    n = len(lm.states) // 2
    assert np.allclose(lm.A[:n], np.hstack([np.zeros((n, n)), np.eye(n)]), atol=1e-11)
    A = lm.A[n:]
    scale = np.abs(A).max()
    e1 = np.abs(rate_rows_by_differences(sim, lm, 2e-3) - A).max()
    e2 = np.abs(rate_rows_by_differences(sim, lm, 1e-3) - A).max()
    # central differences converge to A as h^2: halving h divides the error by ~4 (3 leaves room
    # for the next order); the error at 1e-3 is small against A's entries
    assert e2 < e1 / 3, (e1, e2)
    assert e2 < 1e-5 * scale, (e2, scale)
    # B against differences in u (q'' is affine in u: exact to rounding)
    for j, u_name in enumerate(lm.inputs):
        u = np.zeros(len(lm.inputs))
        u[j] = 1.0
        ap = sim.accel(lm.t, sim.q, sim.qd, u=u)[0]
        am = sim.accel(lm.t, sim.q, sim.qd, u=-u)[0]
        rows = [sim.coordinates.index(s[:-5]) for s in lm.states[n:]]
        assert np.allclose((ap - am)[rows] / 2, lm.B[n:, j], rtol=1e-8, atol=1e-12), u_name
    assert not lm.B[:n].any()


def test_output_matrix_by_hand():
    lm = flexsim.linearize(flexsim.Scene.load(scene_path("case1.yaml")))
    z, x = lm.outputs.index, lm.states.index
    # tip_defl_1 = sum of the unit's modal amplitudes (phi_j(1) = 1), pitch_deg = pitch in degrees
    assert lm.C[z("tip_defl_1"), x("delta_1_1")] == pytest.approx(1.0, rel=1e-10)
    assert lm.C[z("pitch_deg"), x("pitch")] == pytest.approx(180 / np.pi, rel=1e-10)
    assert lm.C[z("length_1")] == pytest.approx(np.zeros(len(lm.states)), abs=1e-12)   # locked
    assert not lm.D.any() and lm.D.shape == (len(lm.outputs), 0)
    assert lm.z0[z("alpha_deg_1")] == pytest.approx(50.0, rel=1e-12)


def test_command_line_files_equal_python(tmp_path):
    path = scene_path("fig8.yaml")
    cli("linearize", path, "--out", tmp_path)
    lm = flexsim.linearize(flexsim.Scene.load(path))
    for m in "ABCD":
        got = np.loadtxt(tmp_path / f"{m}.csv", delimiter=",", ndmin=2)
        assert np.array_equal(got, getattr(lm, m)), m   # %.17g: exact
    names = json.loads((tmp_path / "names.json").read_text())
    assert names["states"] == lm.states and names["inputs"] == lm.inputs and names["outputs"] == lm.outputs
    lm.save(tmp_path / "lin.npz")
    z = np.load(tmp_path / "lin.npz")
    assert np.array_equal(z["A"], lm.A) and list(z["states"]) == lm.states


def test_closed_loop_equals_the_command_line_and_is_not_the_open_loop(tmp_path):
    # Fig. 8 with its controller and the LQR of control.vibration acting (docs/control.md)
    text = scene_path("fig8.yaml").read_text().replace("  settling_time: 22.22\n",
                                                        "  settling_time: 22.22\n  vibration: {type: lqr}\n")
    path = tmp_path / "fig8_lqr.yaml"
    path.write_text(text)
    cli("linearize", path, "--closed-loop", "--out", tmp_path / "cl")
    scene = flexsim.Scene.load(path)
    closed = flexsim.linearize(scene, closed_loop=True)
    for m in "ABCD":
        got = np.loadtxt(tmp_path / "cl" / f"{m}.csv", delimiter=",", ndmin=2)
        assert np.array_equal(got, getattr(closed, m)), m   # %.17g: exact
    assert not np.allclose(closed.A, flexsim.linearize(scene).A)
    with pytest.raises(ValueError, match="closed_loop needs a scene with a control section"):
        flexsim.linearize(flexsim.Scene.load(scene_path("case1.yaml")), closed_loop=True)


def test_to_scipy_is_the_state_space_of_the_chosen_outputs_and_inputs():
    scene = flexsim.Scene.load(scene_path("case1.yaml")).replace({"units[0].alpha.mode": "actuated"})
    lm = flexsim.linearize(scene)
    sys = lm.to_scipy(outputs=["tip_defl_1"], inputs=["alpha_1"])
    assert isinstance(sys, scipy.signal.StateSpace)
    z, u = lm.outputs.index("tip_defl_1"), lm.inputs.index("alpha_1")
    assert np.array_equal(sys.A, lm.A) and np.array_equal(sys.B[:, 0], lm.B[:, u])
    assert np.array_equal(sys.C[0], lm.C[z]) and sys.D.shape == (1, 1)
    w = 0.7   # its frequency response against C (jw I - A)^-1 B by hand
    g = lm.C[z] @ np.linalg.solve(1j * w * np.eye(len(lm.states)) - lm.A, lm.B[:, u])
    assert scipy.signal.freqresp(sys, [w])[1][0] == pytest.approx(g, rel=1e-9)
    assert lm.to_scipy().C.shape == lm.C.shape   # all outputs and inputs by default


def test_about_a_given_state():
    sim = flexsim.Simulation(flexsim.Scene.load(scene_path("cantilever.yaml")))
    q, qd = sim.q, sim.qd
    q[sim.coordinates.index("delta_1_1")] = 0.0
    lm = flexsim.linearize(sim, t=0.0, q=q, qd=qd)
    assert np.abs(lm.f0).max() < 1e-12   # the undeflected cantilever is an equilibrium
    assert lm.x0[0] == 0.0


def test_small_amplitude_run_follows_the_linear_model():
    """Case 1's system aligned (pitch 0, alpha 0: an equilibrium of the flexible parts), its platform
    deflected by 1 mm and its unit by 0.1 mm: the nonlinear run minus the undisturbed run against
    the linear model's free response (scipy.signal.lsim) over 100 s, about 300 periods of the
    19.8 rad/s unit mode and 7 of the 0.43 rad/s coupled mode."""
    base = flexsim.Scene.load(scene_path("case1.yaml")).replace({
        "platform.pitch.initial_deg": 0, "units[0].alpha.initial_deg": 0, "platform.deflection.initial": [0.0],
        "simulation.t_end": 100, "simulation.output_dt": 0.05})
    eq = flexsim.Simulation(base)
    lm = flexsim.linearize(eq)
    pert = flexsim.Simulation(base.replace({"platform.deflection.initial": [1e-3],
                                            "units[0].deflection.initial": [1e-4]}))
    dx = []
    for s in lm.states:
        rate = s.endswith("_rate")
        c = eq.coordinates.index(s[:-5] if rate else s)
        dx.append((pert.qd - eq.qd)[c] if rate else (pert.q - eq.q)[c])
    # (the undisturbed run carries what does not depend on the disturbance: the orbit, held in
    # the linear model, drifts by mm because the system's centre of mass is off the reference)
    ref, res = eq.run(), pert.run()
    n = len(lm.states)
    system = scipy.signal.StateSpace(lm.A, np.zeros((n, 1)), lm.C, np.zeros((len(lm.outputs), 1)))
    _, z, _ = scipy.signal.lsim(system, np.zeros(len(res.t)), res.t, X0=np.array(dx))
    print()
    for out in ["tip_defl_1", "platform_defl_plus", "pitch_deg", "beta_deg_1", "y_e"]:
        d = res[out] - ref[out]
        err = np.abs(d - z[:, lm.outputs.index(out)]).max() / np.abs(d).max()
        print(f"linear vs nonlinear, {out}: amplitude {np.abs(d).max():.3g}, relative error {err:.2g}")
        # observed 1e-7 .. 2e-5, the bound is the 1e-4.  pitch_deg's 1.9e-5 is the
        # nonlinearity (2.4e-6 at a tenth of the amplitude); tip_defl_1's 8.7e-6 partly the
        # integration error (4.9e-6 at rtol 1e-12).  A wrong entry of A or C shows as O(1).
        assert err < 1e-4, out
