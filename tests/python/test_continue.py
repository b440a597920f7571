"""Continuing runs from Python: Result.state (state.txt), Simulation.set_state, Result.load, a folder
that Result.save wrote continued by the real ``flexsim run SCENE --from DIR`` like a CLI one, and
save's folder rule (FolderError, force=True)."""

import numpy as np
import pytest

import flexsim
from conftest import cli, scene_path

T_SPLIT, T_END = 3, 6


def state_lines(text):
    """state.txt's lines ("key value"), less the wall time (which no two runs share)."""
    return [line for line in text.splitlines() if not line.startswith("wall_time_s ")]


def y_of(text):
    """The state y of state.txt: its lines "y NAME VALUE" (%.17g: the doubles bit for bit)."""
    return np.array([float(line.split()[-1]) for line in state_lines(text) if line.startswith("y ")])


def largest_difference(rows, ref):
    """The largest difference of two runs' rows, each column against its scale (energy_residual,
    itself an error, left out as tests/lifecycle_test.cpp does)."""
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-300)
    return (np.abs(rows - ref) / scale).max()


@pytest.fixture(scope="module")
def fig8():
    return flexsim.Scene.load(scene_path("fig8.yaml"))


def test_a_folder_saved_from_python_continues_with_from_like_a_cli_one(tmp_path, fig8):
    path = scene_path("fig8.yaml")
    cli("run", path, "--out", tmp_path / "cli_a", "--t-end", T_SPLIT)
    cli("run", path, "--from", tmp_path / "cli_a", "--out", tmp_path / "cli_b", "--t-end", T_END)
    with pytest.warns(flexsim.FlexsimWarning):   # fig8's control bandwidth, as the CLI warns
        first = flexsim.Simulation(fig8, t_end=T_SPLIT).run()
    first.save(tmp_path / "py_a")
    cli("run", path, "--from", tmp_path / "py_a", "--out", tmp_path / "py_b", "--t-end", T_END)
    # the same state file (but the wall time), so the same continuation byte for byte
    assert state_lines((tmp_path / "py_a" / "state.txt").read_text()) == \
        state_lines((tmp_path / "cli_a" / "state.txt").read_text())
    for f in ("timeseries.csv", "geometry.bin"):
        assert (tmp_path / "py_b" / f).read_bytes() == (tmp_path / "cli_b" / f).read_bytes(), f
    # the state at the split is the uninterrupted run's bit for bit (the steps depend on the output times only)
    whole = flexsim.Simulation(fig8, t_end=T_END)
    whole.advance(T_SPLIT)
    assert np.array_equal(y_of(whole.result().state), y_of(first.state))


def test_set_state_then_advance_equals_the_uninterrupted_run(tmp_path, fig8):
    with pytest.warns(flexsim.FlexsimWarning):
        whole = flexsim.Simulation(fig8, t_end=T_END).run()
        first = flexsim.Simulation(fig8, t_end=T_SPLIT).run()
    second = flexsim.Simulation(fig8, t_end=T_END)
    second.set_state(first)
    assert second.t == T_SPLIT and len(second.result()) == 0
    assert np.array_equal(y_of(second.result().state), y_of(first.state))   # the state at the split bit for bit
    with pytest.warns(flexsim.FlexsimWarning):
        second.advance(T_END)
    assert second.status == "completed"
    rows = np.vstack([first.rows, second.result().rows])
    assert rows.shape == whole.rows.shape and np.array_equal(rows[:, 0], whole.t)
    keep = [i for i, c in enumerate(whole.columns) if c != "energy_residual"]
    # the restart re-initializes the integrator: within 1e3 rtol of each column's scale, as the
    # CLI's split run (tests/lifecycle_test.cpp), and not the same steps
    worst = largest_difference(rows[:, keep], whole.rows[:, keep])
    assert 0 < worst <= 1e3 * whole.meta["rtol"], worst
    # the same from the folder: Result.load of the saved first half continues bit for bit alike
    first.save(tmp_path / "a")
    loaded = flexsim.Result.load(tmp_path / "a")
    assert loaded.state == first.state and loaded.columns == first.columns
    assert loaded.geometry.tobytes() == first.geometry.tobytes() and loaded.meta == first.meta
    np.testing.assert_allclose(loaded.rows, first.rows, rtol=1e-14, atol=0)   # timeseries.csv's %.15g
    again = flexsim.Simulation(fig8, t_end=T_END)
    again.set_state(loaded)
    with pytest.warns(flexsim.FlexsimWarning):
        again.advance(T_END)
    assert np.array_equal(again.result().rows, second.result().rows)
    # Result.load(dir).save(other) writes the folder's files again
    loaded.save(tmp_path / "b")
    for f in ("timeseries.csv", "geometry.bin", "geometry.json", "state.txt"):
        assert (tmp_path / "b" / f).read_bytes() == (tmp_path / "a" / f).read_bytes(), f


def test_set_state_of_another_scene_is_refused_with_the_reason(fig8):
    case1 = flexsim.Simulation(flexsim.Scene.load(scene_path("case1.yaml")), integrator="dopri5", rtol=1e-6,
                               t_end=2).run()
    sim = flexsim.Simulation(fig8, t_end=T_END)
    with pytest.raises(ValueError, match="another system or maneuver"):
        sim.set_state(case1)
    # still this scene's run, from its start, with its own integrator (not the refused state's)
    assert sim.t == 0 and sim.status == "running"
    assert (sim.result().meta["integrator"], sim.result().meta["rtol"]) == ("bdf", 1e-10)
    with pytest.raises(ValueError, match="<state>:1: "):
        sim.set_state("not a state\n")


def test_save_into_a_folder_with_a_run_needs_force(tmp_path, fig8):
    with pytest.warns(flexsim.FlexsimWarning):
        res = flexsim.Simulation(fig8, t_end=1).run()
    res.save(tmp_path / "r")
    before = {f.name: f.read_bytes() for f in (tmp_path / "r").iterdir()}
    with pytest.raises(flexsim.FolderError) as e:
        res.save(tmp_path / "r")
    assert isinstance(e.value, flexsim.FlexsimError) and e.value.folder == str(tmp_path / "r")
    msg = str(e.value)
    assert f"output folder {tmp_path / 'r'} holds another run (" in msg
    assert "save(..., force=True) replaces it" in msg and "--force" not in msg, msg
    assert {f.name: f.read_bytes() for f in (tmp_path / "r").iterdir()} == before   # nothing written
    res.save(tmp_path / "r", force=True)
    assert (tmp_path / "r" / "timeseries.csv").read_bytes() == before["timeseries.csv"]
