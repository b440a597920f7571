"""Spatial scenes (model: spatial, docs/spatial.md) from Python: Simulation, Result and accel give the
command line's numbers and files; a saved run continues with `flexsim run --from` and set_state;
Scene.replace takes the spatial keys with a scene file's errors; what reads the planar model
(linearize, modes) refuses a spatial scene at its `model` key."""

import json

import numpy as np
import pytest

import flexsim
from conftest import SOURCE, cli, scene_path
from test_continue import largest_difference, state_lines, y_of
from test_dynamics import cli_accel

FREE_ARM = scene_path("spatial/free_arm_3.yaml")
# SPATIAL.md S6's columns beside the planar ones
SPATIAL_COLUMNS = ["roll_deg", "yaw_deg", "z_e", "joint_z_1", "H_x", "H_y", "H_z"]


def without_wall_time(run_json):
    j = json.loads(run_json)
    for k in ("wall_time_s", "real_time_factor"):
        j.pop(k)
    return j


@pytest.mark.parametrize("name,t_end,options", [
    ("free_arm_3.yaml", 5, {}),                                              # the scene's dopri5 at 1e-12
    ("free_arm_3.yaml", 3, {"integrator": "bdf", "rtol": 1e-9, "state": "absolute"}),
    ("ground_arm_gravity.yaml", 2, {"integrator": "adams"}),
    ("orbit_platform_arm.yaml", 5, {"integrator": "auto"}),
    ("free_arm_control.yaml", 5, {})])                                        # its controller's columns
def test_a_spatial_run_equals_the_command_line(tmp_path, name, t_end, options):
    path = scene_path("spatial/" + name)
    flags = [x for k, v in options.items() for x in ("--" + k, v)]
    cli("run", path, "--out", tmp_path / "cli", "--t-end", t_end, *flags)
    res = flexsim.Simulation(flexsim.Scene.load(path), **options).run(t_end=t_end)
    res.save(tmp_path / "py")
    for f in ("timeseries.csv", "geometry.bin", "geometry.json"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    cli_json = (tmp_path / "cli" / "run.json").read_text()
    assert without_wall_time((tmp_path / "py" / "run.json").read_text()) == without_wall_time(cli_json)
    assert state_lines((tmp_path / "py" / "state.txt").read_text()) == \
        state_lines((tmp_path / "cli" / "state.txt").read_text())
    assert res.meta["status"] == "completed" and res.columns == json.loads(cli_json)["columns"]
    if name == "free_arm_3.yaml":
        assert set(SPATIAL_COLUMNS) <= set(res.columns)
    head = json.loads((tmp_path / "py" / "geometry.json").read_text())
    assert head["dims"] == 3 and res.geometry.shape == (len(res), head["points"], 6)
    assert res.geometry.tobytes() == (tmp_path / "cli" / "geometry.bin").read_bytes()
    df = res.to_pandas()
    assert list(df.columns) == res.columns[1:] and np.array_equal(df.index.to_numpy(), res.t)
    assert np.array_equal(df["z_e"].to_numpy(), res["z_e"])
    again = flexsim.Result.load(tmp_path / "py")   # the rows as the CSV prints them (%.15g)
    assert again.columns == res.columns and np.array_equal(again.geometry, res.geometry)


def test_the_free_arm_keeps_its_angular_momentum():
    # cli_test's SpatialRunKeepsTheAngularMomentumOfTheFreeArm from Python: H about the mass centre
    # constant to 1e-10 of |H| over the scene's 100 s (its dopri5 at rtol 1e-12; issue 25's bound)
    res = flexsim.Simulation(flexsim.Scene.load(FREE_ARM), geometry=False).run()
    assert len(res) == 1001 and res.meta["status"] == "completed"
    H = np.column_stack([res[c] for c in ("H_x", "H_y", "H_z")])
    norm = np.linalg.norm(H[0])
    assert norm > 0
    assert np.abs(H - H[0]).max() <= 1e-10 * norm, np.abs(H - H[0]).max() / norm
    assert np.abs(res["roll_deg"]).max() > 0   # out of the plane


T_SPLIT, T_END = 3, 6


def test_a_spatial_run_saved_from_python_continues_with_from_and_set_state(tmp_path):
    scene = flexsim.Scene.load(FREE_ARM)
    cli("run", FREE_ARM, "--out", tmp_path / "cli_a", "--t-end", T_SPLIT)
    cli("run", FREE_ARM, "--from", tmp_path / "cli_a", "--out", tmp_path / "cli_b", "--t-end", T_END)
    first = flexsim.Simulation(scene, t_end=T_SPLIT).run()
    first.save(tmp_path / "py_a")
    assert state_lines(first.state) == state_lines((tmp_path / "cli_a" / "state.txt").read_text())
    cli("run", FREE_ARM, "--from", tmp_path / "py_a", "--out", tmp_path / "py_b", "--t-end", T_END)
    for f in ("timeseries.csv", "geometry.bin"):
        assert (tmp_path / "py_b" / f).read_bytes() == (tmp_path / "cli_b" / f).read_bytes(), f
    # set_state from the saved folder: the continued rows are --from's, the state at the split
    # the straight run's bit for bit, and the rows after it that run's to a restart's tolerance
    second = flexsim.Simulation(scene, t_end=T_END)
    second.set_state(flexsim.Result.load(tmp_path / "py_a"))
    second.advance(T_END)
    cont = second.result()
    cli_b = flexsim.Result.load(tmp_path / "cli_b")
    after = cli_b.t > T_SPLIT
    printed = np.vectorize(lambda v: float(f"{v:.15g}"))(cont.rows)   # as timeseries.csv prints them
    assert np.array_equal(printed, cli_b.rows[after], equal_nan=True)   # energy_var_pct: NaN once W outgrows |E0|
    whole = flexsim.Simulation(scene, t_end=T_END)
    whole.advance(T_SPLIT)
    assert np.array_equal(y_of(whole.result().state), y_of(first.state))
    whole.advance(T_END)
    straight = whole.result().rows[whole.result().t > T_SPLIT]
    # lifecycle_test's restart bound: 500 rtol of each column's scale, the energy figures left out
    # (energy_var_pct is NaN once the torque's work W outgrows |E0|)
    keep = [i for i, c in enumerate(cont.columns) if c not in ("energy_residual", "energy_var_pct")]
    assert largest_difference(cont.rows[:, keep], straight[:, keep]) <= 500 * 1e-12
    heavier = scene.replace({"units[2].payload.mass": 31})   # another system: refused by its digest
    with pytest.raises(ValueError, match="digest"):
        flexsim.Simulation(heavier, t_end=T_END).set_state(first)


@pytest.mark.parametrize("path", [FREE_ARM, scene_path("spatial/ground_arm_gravity.yaml"),
                                  scene_path("spatial/orbit_platform_arm.yaml"),
                                  scene_path("spatial/peers_chain_10.yaml")], ids=lambda p: p.stem)
def test_spatial_accel_equals_the_command_line(path):
    sim = flexsim.Simulation(flexsim.Scene.load(path))
    qdd, lam = sim.accel(0.0, sim.q, sim.qd)
    assert qdd.shape == (len(sim.coordinates),) and lam.shape == (len(sim.specified),)
    index = {c: i for i, c in enumerate(sim.coordinates)}
    ref = cli_accel(path)
    assert ref
    orbit = "theta" in index
    for name, value in ref.items():
        # in orbit pitch'' = psi_1'' - theta'' (flexsim accel prints pitch relative to the orbit)
        mine = qdd[index[name]] - (qdd[index["theta"]] if name == "pitch" and orbit else 0.0)
        assert mine == pytest.approx(value, rel=1e-11, abs=1e-300), name   # 12 digits printed
    assert sim.solver == "articulated"   # the spatial model's only one (run.json's)


def test_spatial_inputs_drive_the_run():
    sim = flexsim.Simulation(flexsim.Scene.load(FREE_ARM), t_end=1)
    assert sim.inputs == ["alpha_2"] and sim.input("alpha_2") == 15
    q, qd = sim.q, sim.qd
    a0, _ = sim.accel(0.0, q, qd)
    a1, _ = sim.accel(0.0, q, qd, u=np.array([16.0]))
    assert not np.array_equal(a0, a1) and sim.input("alpha_2") == 15   # accel leaves the inputs alone
    sim.set_input("alpha_2", 16.0)
    sim.advance(1)
    cli_like = flexsim.Simulation(flexsim.Scene.load(FREE_ARM).replace({"units[1].alpha.torque": 16}), t_end=1).run()
    assert np.array_equal(sim.result().rows, cli_like.rows)   # the force from t = 0: the same run


SPATIAL_SCENES = [FREE_ARM, scene_path("spatial/orbit_platform_arm.yaml"), scene_path("spatial/peers_chain_10.yaml")]


@pytest.mark.parametrize("path", SPATIAL_SCENES, ids=lambda p: p.stem)
def test_spatial_linearize_equals_the_command_line(tmp_path, path):
    cli("linearize", path, "--out", tmp_path)
    lm = flexsim.linearize(flexsim.Scene.load(path))
    for m in "ABCD":
        text = (tmp_path / f"{m}.csv").read_text()   # a matrix without columns is an empty file
        got = np.loadtxt(text.splitlines(), delimiter=",", ndmin=2) if text else np.zeros(getattr(lm, m).shape)
        assert np.array_equal(got, getattr(lm, m)), m   # %.17g: exact
    names = json.loads((tmp_path / "names.json").read_text())
    assert names["states"] == lm.states and names["inputs"] == lm.inputs and names["outputs"] == lm.outputs
    for v in ("x0", "f0", "z0"):
        assert np.array_equal(np.array(names[v], float), getattr(lm, v)), v
    assert lm.to_scipy().A.shape == (len(lm.states), len(lm.states))
    sim = flexsim.Simulation(flexsim.Scene.load(path))   # about a given (t, q, qd): the same point, the same A
    assert np.array_equal(flexsim.linearize(sim, t=0.0, q=sim.q, qd=sim.qd).A, lm.A)


@pytest.mark.parametrize("path", SPATIAL_SCENES, ids=lambda p: p.stem)
def test_spatial_modes_equal_the_command_line(path):
    report = json.loads(cli("modes", path, "--json").stdout)
    modes = flexsim.modes(flexsim.Scene.load(path))
    assert modes.report == report   # every root, kind, number (round-trip digits) and the residual
    pairs = sorted((m for m in report["modes"] if m["root"] == "pair"), key=lambda m: m["omega_rad_s"])
    assert list(modes) == [(m["omega_rad_s"], [(d["coordinate"], d["share"]) for d in m["dominant"]]) for m in pairs]
    assert modes.equilibrium == report["equilibrium"] and modes.residual == report["equilibrium_residual"]


def test_a_growing_root_of_a_spatial_scene_is_flagged():
    """A rigid platform along track (pitch 90 deg, roll and yaw locked) is an unstable
    equilibrium of pitch'' = -(3/2) n0^2 sin 2 pitch (modes_test's planar one written as
    spatial): the real roots +-sqrt(3) n0, the positive one growing."""
    scene = flexsim.Scene.from_dict({
        "name": "along_track", "model": "spatial", "environment": {"type": "orbit", "altitude": 400e3},
        "platform": {"mass": 120000, "length": 120, "EI": 5.5e8, "modes": 0,
                     "pitch": {"initial_deg": 90, "mode": "free"},
                     "roll": {"initial_deg": 0, "mode": "locked"}, "yaw": {"initial_deg": 0, "mode": "locked"}}})
    modes = flexsim.modes(scene)
    lam = np.sqrt(3) * np.sqrt(3.986004418e14 / (6378.137e3 + 400e3) ** 3)
    assert modes.equilibrium and modes.residual < 1e-12
    assert list(modes) == []   # no pair: the oscillatory list is empty
    assert [r["root"] for r in modes.roots] == ["real", "real"]
    (grows,) = modes.growing
    assert grows["real_part_1_s"] == pytest.approx(lam, rel=1e-9) and grows["damping_ratio"] == -1
    assert grows["period_s"] is None and grows["dominant"][0]["coordinate"] == "pitch"
    decays = [r for r in modes.roots if not r["unstable"]]
    assert decays[0]["real_part_1_s"] == pytest.approx(-lam, rel=1e-9)


def test_replace_takes_the_spatial_keys():
    scene = flexsim.Scene.load(FREE_ARM)
    changed = scene.replace({
        "units[0].joint.axis": "x", "units[1].joint.axis": [0, 0.6, 0.8],
        "platform.roll": {"initial_deg": 2}, "platform.yaw": {"initial_deg": -3, "mode": "locked"},
        "platform.hub": {"mass": 400, "inertia": [900, 500, 700]}, "platform.modes_w": 0, "platform.EI_w": 4e8,
        "units[0].modes_w": 0, "units[0].torsion_modes": 0, "units[0].slewing.EI_w": 6e5,
        "units[0].slewing.GJ": 3e5, "units[0].slewing.torsional_inertia": 0.2,
        "units[2].payload.inertia": [3, 2, 2]})
    d = changed.to_dict()
    assert d["units"][1]["joint"]["axis"] == [0, 0.6, 0.8] and d["platform"]["hub"]["inertia"] == [900, 500, 700]
    sim = flexsim.Simulation(changed)
    assert sim.coordinate_modes["yaw"] == "locked"
    i = sim.coordinates.index("roll")
    assert sim.q[i] == pytest.approx(np.radians(2), rel=1e-15)
    base = flexsim.Simulation(scene)
    assert not np.array_equal(sim.accel(0.0, sim.q, sim.qd)[0], base.accel(0.0, base.q, base.qd)[0])
    # the changed scene is the file with the same values: the same accelerations
    same = flexsim.Scene.from_yaml(changed.to_yaml())
    s2 = flexsim.Simulation(same)
    assert np.array_equal(s2.accel(0.0, s2.q, s2.qd)[0], sim.accel(0.0, sim.q, sim.qd)[0])
    # the orbiting arm set free: no orbit coordinates, the platform origin's instead
    orbit = flexsim.Scene.load(scene_path("spatial/orbit_platform_arm.yaml"))
    assert "theta" in flexsim.Simulation(orbit).coordinates
    free = flexsim.Simulation(orbit.replace({"environment": {"type": "free"}}))
    assert "theta" not in free.coordinates and {"x_1", "y_1", "z_1"} <= set(free.coordinates)
    assert free.run(t_end=1).meta["status"] == "completed"


BAD = SOURCE / "tests" / "scenes" / "bad"


@pytest.mark.parametrize("bad,changes", [
    ("spatial_zero_axis.yaml", {"units[1].joint.axis": [0, 0, 0]}),
    ("spatial_axis_word.yaml", {"units[0].joint.axis": "w"}),
    ("spatial_axis_two_numbers.yaml", {"units[0].joint.axis": [1, 0]}),
    ("spatial_torsion_modes_2.yaml", {"units[0].torsion_modes": 2}),
    ("spatial_twist_without_GJ.yaml", {"units[0].torsion_modes": 1}),
    ("spatial_free_yaw_without_inertia.yaml", {"platform.hub": None}),
])
def test_replace_of_a_bad_spatial_value_is_the_scene_files_error(bad, changes):
    with pytest.raises(flexsim.SceneError) as filed:
        flexsim.Scene.load(BAD / bad)
    with pytest.raises(flexsim.SceneError) as replaced:
        flexsim.Scene.load(FREE_ARM).replace(changes)
    expected = (BAD / bad).read_text().splitlines()[0].removeprefix("# expect-key: ")
    assert filed.value.key == expected and replaced.value.key == expected
    # the same reason; a value from a dict is quoted in the parser's text (JSON): `w` is the string "w" there
    assert replaced.value.reason.split(", found")[0] == filed.value.reason.split(", found")[0]
    assert ", found" in filed.value.reason or replaced.value.reason == filed.value.reason


def test_a_spatial_key_in_a_planar_scene_is_refused_by_its_key():
    with pytest.raises(flexsim.SceneError) as e:
        flexsim.Scene.load(scene_path("case1.yaml")).replace({"units[0].joint.axis": "y"})
    assert e.value.key == "units[0].joint.axis" and "only in spatial scenes" in e.value.reason


def test_a_misspelt_spatial_key_is_refused_by_its_key():
    scene = flexsim.Scene.load(FREE_ARM)
    with pytest.raises(flexsim.SceneError) as e:
        scene.replace({"units[0].joint.axs": "y"})
    assert e.value.key == "units[0].joint.axs" and e.value.reason == "unknown key (did you mean `axis`?)"
    with pytest.raises(flexsim.SceneError) as e:
        scene.replace({"platform.hub.inertia": [800, 600]})
    assert e.value.key == "platform.hub.inertia" and e.value.line > 0   # the line in the replaced scene's text
