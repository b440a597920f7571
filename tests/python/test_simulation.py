"""Runs and stepping from Python: the command line's numbers bit for bit, advance/set_input with a
user's controller against the closed form, reset, results, solver failures, Ctrl-C."""

import json
import re
import select
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import flexsim
from flexsim.simulation import fixed_step_method
from conftest import SOURCE, cli, scene_path

RIGID_ARM = {   # one rigid unit on the ground, no gravity: alpha'' = u / I
    "name": "rigid_arm",
    "environment": {"type": "ground", "gravity": "none"},
    "units": [{"slewing": {"mass": 20, "length": 2, "EI": 1e4}, "modes": 0,
               "payload": {"mass": 5, "inertia": 0.5},
               "alpha": {"initial_deg": 0, "mode": "actuated"}}],
    "simulation": {"t_end": 6, "output_dt": 0.01, "rtol": 1e-12},
}
I_ARM = 20 * 2**2 / 3 + 5 * 2**2 + 0.5   # m L^2/3 + m_p L^2 + J_p (kg m^2)


@pytest.mark.parametrize("name,t_end,options", [
    ("case1.yaml", 20, {}), ("fig8.yaml", 10, {}), ("case3.yaml", 30, {}),
    ("case1.yaml", 10, {"integrator": "dopri5", "rtol": 1e-8, "state": "absolute"})])
def test_run_equals_the_command_line(tmp_path, name, t_end, options):
    path = scene_path(name)
    flags = [x for k, v in options.items() for x in ("--" + k, v)]
    cli("run", path, "--out", tmp_path / "cli", "--t-end", t_end, *flags)
    res = flexsim.Simulation(flexsim.Scene.load(str(path)), **options).run(t_end=t_end)
    res.save(tmp_path / "py")
    assert (tmp_path / "py" / "timeseries.csv").read_bytes() == (tmp_path / "cli" / "timeseries.csv").read_bytes()
    a = json.loads((tmp_path / "py" / "run.json").read_text())
    b = json.loads((tmp_path / "cli" / "run.json").read_text())
    for k in ("wall_time_s", "real_time_factor"):
        a.pop(k), b.pop(k)
    assert a == b and res.meta["status"] == "completed" and res.meta["t_reached"] == t_end
    assert res.columns == b["columns"] and res.t.dtype == np.float64 and res.t[-1] == t_end
    df = res.to_pandas()   # indexed by time
    assert df.index.name == "t" and np.array_equal(df.index.to_numpy(), res.t)
    assert list(df.columns) == [c for c in res.columns if c != "t"]
    assert np.array_equal(df["tip_defl_1"].to_numpy(), res["tip_defl_1"])
    assert df.loc[t_end, "tip_defl_1"] == res["tip_defl_1"][-1]
    # the geometry: the CLI's files byte for byte (the same kinematics and writer), and flexsim view draws it
    for f in ("geometry.bin", "geometry.json"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    # state.txt too, but its wall time (tests/python/test_continue.py continues it with --from)
    state = [(tmp_path / d / "state.txt").read_text().splitlines() for d in ("py", "cli")]
    assert [[x for x in s if not x.startswith("wall_time_s ")] for s in state] == [
        [x for x in state[1] if not x.startswith("wall_time_s ")]] * 2
    head = json.loads((tmp_path / "py" / "geometry.json").read_text())
    assert res.geometry.shape == (len(res), head["points"], 4) and res.geometry.dtype == np.float32
    assert res.geometry.tobytes() == (tmp_path / "cli" / "geometry.bin").read_bytes()
    v = cli("view", tmp_path / "py")
    assert v.stdout == "" and v.stderr.strip() == str(tmp_path / "py" / "view.html")
    assert f'"frames": {len(res)},' in (tmp_path / "py" / "view.html").read_text()


def test_advance_in_pieces_gives_the_same_rows_as_run():
    scene = flexsim.Scene.load(scene_path("case1.yaml"))
    whole = flexsim.Simulation(scene, t_end=10).run()
    sim = flexsim.Simulation(scene, t_end=10)
    for t in (0.3, 1.7, 1.7, 4.0, 9.99, 50):   # 50 is clipped to t_end
        sim.advance(t)
        assert sim.t == min(t, 10)
    assert sim.status == "completed"
    assert np.array_equal(sim.result().rows, whole.rows)   # bit for bit


def test_state_coordinates_and_reset():
    sim = flexsim.Simulation(flexsim.Scene.load(scene_path("case1.yaml")), t_end=5)
    assert sim.coordinates[:3] == ["r", "theta", "pitch"]
    assert sim.coordinate_modes["alpha_1"] == "locked" and sim.coordinate_modes["pitch"] == "free"
    q0, qd0 = sim.q, sim.qd
    assert q0[sim.coordinates.index("alpha_1")] == pytest.approx(np.radians(50), rel=1e-15)
    sim.advance(2.0)
    assert sim.t == 2.0 and len(sim.result()) == 2 / 2 + 1   # output_dt 2: rows at 0 and 2
    assert not np.array_equal(sim.q, q0)
    sim.reset()
    assert sim.t == 0 and len(sim.result()) == 0
    assert np.array_equal(sim.q, q0) and np.array_equal(sim.qd, qd0)


def test_user_pd_controller_against_the_closed_form():
    """u = -Kp (alpha - alpha_d) - Kv alpha', computed in Python and held over each step h
    (set_input, advance).  The rigid arm is a double integrator alpha'' = u / I, so the sampled
    closed loop is exactly x_{k+1} = Phi x_k + Gamma u_k, Phi = [[1, h], [0, 1]],
    Gamma = [h^2/2, h] / I."""
    sim = flexsim.Simulation(flexsim.Scene.from_dict(RIGID_ARM))
    assert sim.inputs == ["alpha_1"]
    ia = sim.coordinates.index("alpha_1")
    qdd, _ = sim.accel(0.0, sim.q, sim.qd, u=[1.0])
    assert qdd[ia] == pytest.approx(1 / I_ARM, rel=1e-12)   # the model's inertia is the closed form's
    h, w, alpha_d = 0.01, 2.0, 0.5
    kp, kv = I_ARM * w**2, 2 * I_ARM * w
    x = np.zeros(2)
    phi = np.array([[1, h], [0, 1]])
    gamma = np.array([h * h / 2, h]) / I_ARM
    worst = 0.0
    for k in range(1, 501):
        u = -kp * (sim.q[ia] - alpha_d) - kv * sim.qd[ia]
        u_exact = -kp * (x[0] - alpha_d) - kv * x[1]
        sim.set_input("alpha_1", u)
        assert sim.input("alpha_1") == u
        sim.advance(k * h)
        x = phi @ x + gamma * u_exact
        worst = max(worst, abs(sim.q[ia] - x[0]), abs(sim.qd[ia] - x[1]) / w)
    print("PD: worst deviation from the sampled closed form", worst)
    # the integration error over 500 restarts at rtol 1e-12: 4.3e-11 (this scene); the bound leaves
    # a factor 23.  A wrong inertia, a lost input or a force applied a step late would be off by
    # 1e-3 or more.
    assert worst < 1e-9, worst
    # docs/python.md states the measured figure: to the digits it shows
    doc = " ".join((SOURCE / "docs" / "python.md").read_text().split())
    said = re.search(r"meets the sampled closed form x_\{k\+1\} = Φx_k \+ Γu_k to (\S+) rad at rtol 1e-12", doc)
    assert said and said.group(1) == f"{worst:.1e}", (said and said.group(1), worst)
    assert abs(x[0] - alpha_d) < 1e-3   # it did settle (critically damped, 5 s = 10 / omega)
    res = sim.result()
    assert len(res) == 501 and res["alpha_deg_1"][-1] == pytest.approx(np.degrees(sim.q[ia]), rel=1e-12)


def test_solver_failure_raises_solver_error():
    # an actuated deployment pushed with 1e6 N leaves the length range [7.5, 15] m within a second
    d = json.loads(json.dumps(RIGID_ARM))
    d["units"][0] = {"slewing": {"mass": 200, "length": 7.5, "EI": 5.5e5},
                     "deployable": {"mass": 200, "length": 7.5, "EI": 5.5e5}, "modes": 0,
                     "alpha": {"initial_deg": 0, "mode": "locked"},
                     "length": {"initial": 10, "mode": "actuated", "force": 1e6}}
    d["simulation"]["t_end"] = 10
    sim = flexsim.Simulation(flexsim.Scene.from_dict(d))
    with pytest.raises(flexsim.SolverError) as e:
        sim.run()
    err = e.value
    assert 0 < err.t < 1 and err.last_step > 0
    assert "left its range" in str(err) and "integrator failed at t =" in str(err)
    assert err.result.meta["status"] == "failed" and len(err.result) >= 1
    # e.t is the failure time, the message's (6 digits there), past the last row and the time
    # the run stands at (sim.t: the last output time it reached)
    said = float(re.search(r"integrator failed at t = (\S+) s", str(err)).group(1))
    assert err.t == pytest.approx(said, rel=1e-5) and err.t > err.result.t[-1] == sim.t
    if "largest weighted local error in" in str(err):
        assert err.component and err.component in str(err)


CHILD = r"""
import sys, time, flexsim
sim = flexsim.Simulation(flexsim.Scene.load(sys.argv[1]), t_end=1e5)
print("start", flush=True)
try:
    sim.advance(1e5)
    print("not interrupted", flush=True)
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), sim.t, flush=True)
t = sim.t
sim.advance(t + 1.0)   # still usable
print("advanced", sim.t - t, sim.status, flush=True)
"""


def readline(p, timeout=10.0):
    """A line of the child's output, or an AssertionError after `timeout` s (a child that does not
    react would otherwise integrate for minutes)."""
    ready, _, _ = select.select([p.stdout], [], [], timeout)
    if not ready:
        p.kill()
        raise AssertionError(f"no output from the child within {timeout} s")
    return p.stdout.readline()


def test_ctrl_c_interrupts_within_half_a_second():
    p = subprocess.Popen([sys.executable, "-c", CHILD, str(scene_path("case1.yaml"))], stdout=subprocess.PIPE,
                         text=True, bufsize=1)
    assert readline(p).strip() == "start"
    time.sleep(1.0)   # inside advance(), GIL released
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    line = readline(p).split()
    assert line[0] == "interrupted", line
    print("Ctrl-C: KeyboardInterrupt %.3f s after SIGINT" % (float(line[1]) - sent))
    assert float(line[1]) - sent < 0.5, float(line[1]) - sent
    assert 0 < float(line[2]) < 1e5
    adv = readline(p).split()
    assert adv[0] == "advanced" and float(adv[1]) == pytest.approx(1.0) and adv[2] == "running", adv
    assert p.wait(timeout=30) == 0


def test_bad_arguments():
    scene = flexsim.Scene.load(scene_path("case1.yaml"))
    with pytest.raises(ValueError, match="unknown integrator"):
        flexsim.Simulation(scene, integrator="euler")
    with pytest.raises(ValueError, match="rtol"):
        flexsim.Simulation(scene, rtol=1.0)
    with pytest.raises(ValueError, match="rtol"):
        flexsim.Simulation(scene, rtol=0)
    with pytest.raises(ValueError, match="t_end"):
        flexsim.Simulation(scene).run(t_end=-1)
    with pytest.raises(KeyError, match="inputs: none"):
        flexsim.Simulation(scene).set_input("alpha_1", 1.0)


def test_simulations_in_threads_give_the_sequential_numbers():
    import threading

    scene = flexsim.Scene.load(scene_path("case1.yaml"))
    masses = (400, 800, 1600)
    ref = [flexsim.Simulation(scene.replace({"units[0].payload.mass": m})).run(t_end=20).rows for m in masses]
    out = [None] * len(masses)

    def work(i, m):
        out[i] = flexsim.Simulation(scene.replace({"units[0].payload.mass": m})).run(t_end=20).rows

    threads = [threading.Thread(target=work, args=(i, m)) for i, m in enumerate(masses)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(a, b) for a, b in zip(ref, out))


def test_every_output_column_has_the_unit_docs_outputs_md_gives():
    # the table in docs/outputs.md, k = 1, 2, ... read as the unit numbers 1 to 5 (case 2 has 5)
    import re

    from flexsim.simulation import column_unit

    text = (SOURCE / "docs" / "outputs.md").read_text().split("### Columns and units", 1)[1]
    documented = {}
    for cells in re.findall(r"^\| (.+) \| (.+) \|$", text.split("\n## ", 1)[0], re.M)[1:]:
        for name in re.findall(r"`(\w+)`", cells[0]):
            for k in "12345":
                documented[name.replace("_k", "_" + k)] = cells[1]
    assert len(documented) > 20 and documented["tip_defl_2"] == "m" and documented["u_pitch"] == "N m"
    assert {c: column_unit(c) for c in documented} == documented
    # every column the paper's scenes and the controlled Fig. 8 write is in the table
    for name in ("case1", "case2", "case3", "case4", "fig8", "cantilever"):
        columns = flexsim.Simulation(flexsim.Scene.load(scene_path(name + ".yaml")))._core.columns()
        assert set(columns) <= set(documented), (name, set(columns) - set(documented))
    assert column_unit("no_such_column") == ""


def test_a_scene_without_geometry_saves_none(tmp_path):
    scene = flexsim.Scene.load(scene_path("cantilever.yaml")).replace({"output.geometry_points": 0})
    res = flexsim.Simulation(scene).run(t_end=0.2)
    assert res.geometry is None
    res.save(tmp_path / "py")
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == ["run.json", "state.txt", "timeseries.csv"]
    assert flexsim.Result.load(tmp_path / "py").geometry is None
    # geometry=False is the same switch on a scene with geometry: no frames, the same rows bit for bit
    full = flexsim.Scene.load(scene_path("cantilever.yaml"))
    off = flexsim.Simulation(full, geometry=False)
    assert off._core.geometry_layout() == ""
    rows = off.run(t_end=0.2)
    on = flexsim.Simulation(full).run(t_end=0.2)
    assert rows.geometry is None and on.geometry is not None and np.array_equal(rows.rows, on.rows)


def test_fixed_step_method_is_the_integrators_own_rule():
    # fixed_step_method (the bench's rule, bench/whole_runs.py) against what the integrator does:
    # a scene without max_step is refused exactly by the methods whose setting is their step
    scene = flexsim.Scene.load(scene_path("cantilever.yaml"))
    with pytest.raises(ValueError) as e:
        flexsim.Simulation(scene, integrator="no-such-method")
    names = re.search(r"\((.*)\)", str(e.value)).group(1).split(" | ")
    assert "exp-adams" in names and "bdf" in names
    for name in names:
        try:
            flexsim.Simulation(scene, integrator=name)
            refused = False
        except ValueError as err:
            refused = "fixed steps" in str(err)
        assert fixed_step_method(name) == refused, name
    assert not fixed_step_method("no-such-method")


def test_the_docstrings_integrator_list_is_the_cores():
    # the names the core accepts, from its own refusal (integrator.hpp's table), against the docstring
    with pytest.raises(ValueError) as e:
        flexsim.Simulation(flexsim.Scene.load(scene_path("cantilever.yaml")), integrator="no-such-method")
    names = re.search(r"\((.*)\)", str(e.value)).group(1).split(" | ")
    assert list(flexsim.simulation.INTEGRATORS) == names
    assert "``integrator`` (" + " | ".join(names) + ")" in " ".join(flexsim.Simulation.__doc__.split())


def test_validity_warnings_reach_python_as_the_command_line_prints_them(tmp_path):
    # fig8's controller is within a factor 5 of the lowest flexible mode: control_bandwidth
    path = scene_path("fig8.yaml")
    printed = [line.removeprefix("flexsim: warning: ") for line in
               cli("run", path, "--out", tmp_path / "cli", "--t-end", 2).stderr.splitlines()
               if line.startswith("flexsim: warning: ")]
    sim = flexsim.Simulation(flexsim.Scene.load(str(path)), t_end=2)
    with pytest.warns(flexsim.FlexsimWarning) as caught:
        res = sim.run()
    assert printed and [str(w.message) for w in caught] == printed
    assert [w.message.kind for w in caught] == [w["kind"] for w in res.meta["warnings"]]
    assert caught[0].filename == __file__   # issued at the caller's line
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sim.advance(5)   # the run has ended: its warnings are not issued again
        flexsim.Simulation(flexsim.Scene.load(scene_path("case1.yaml")), t_end=2).run()   # a run without any


def test_a_spatial_runs_folder_loads_and_saves_its_three_coordinates_a_point(tmp_path):
    # flexsim run of a spatial scene writes geometry.bin with dims 3 (x0, y0, z0, dx, dy, dz a point):
    # Result.load reads its frames as (rows, points, 6) and save writes the same bytes again
    d = tmp_path / "run"
    cli("run", scene_path("spatial/ground_arm_gravity.yaml"), "--t-end", "2", "--out", d)
    head = json.loads((d / "geometry.json").read_text())
    assert head["dims"] == 3
    res = flexsim.Result.load(d)
    assert res.geometry.shape == (len(res.rows), head["points"], 6)
    assert np.abs(res.geometry[..., 2]).max() > 0   # joint 2 turns about y: out of the X-Y plane
    res.save(tmp_path / "again")
    assert (tmp_path / "again" / "geometry.bin").read_bytes() == (d / "geometry.bin").read_bytes()
