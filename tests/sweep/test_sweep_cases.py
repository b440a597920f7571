"""Sweep files to cases, metrics, outputs and resume (serial runs, no Dask processes)."""

import csv
import hashlib
import json
import os
import subprocess
import time

import numpy as np
import pytest

import flexsim
from flexsim import sweeps
from flexsim.sweep_metrics import Metric
from flexsim.sweeps import Spec, SweepError, build_cases

from conftest import BINARY, SOURCE, write_sweep

CANTILEVER = {"scene": str(SOURCE / "scenes" / "cantilever.yaml"), "overrides": {"simulation.t_end": 2},
              "metrics": {"peak_tip": "max_abs(tip_defl_1)", "final_tip": "final(tip_defl_1)"}}


def test_grid_times_monte_carlo_every_dispersion_in_the_case_scene():
    spec = Spec({
        **CANTILEVER,
        "grid": {"units[0].slewing.EI": [4e5, 5.5e5], "units[0].deflection.initial": [[0.01], [0.02], [0.05]]},
        "monte_carlo": {"samples": 4, "seed": 7, "vary": {
            "units[0].slewing.mass": {"normal": [200, 10]},
            "simulation.output_dt": {"uniform": [0.01, 0.02]},
            "units[0].slewing.length": {"lognormal": [2.0, 0.1]}}}})
    cases = build_cases(spec)
    assert len(cases) == 2 * 3 * 4
    # the draws: numpy's default_rng(seed), one array a key in the file's order (the documented rule)
    rng = np.random.default_rng(7)
    mass, dt, length = rng.normal(200, 10, 4), rng.uniform(0.01, 0.02, 4), rng.lognormal(2.0, 0.1, 4)
    for n, c in enumerate(cases):
        i, j, k = n // 12, (n // 4) % 3, n % 4
        want = {"units[0].slewing.EI": [4e5, 5.5e5][i], "units[0].deflection.initial": [[0.01], [0.02], [0.05]][j],
                "units[0].slewing.mass": mass[k], "simulation.output_dt": dt[k], "units[0].slewing.length": length[k]}
        assert c.params == want
        d = flexsim.Scene.from_yaml(c.scene.text).to_dict()   # what the worker gets, parsed again
        u = d["units"][0]
        assert (u["slewing"]["EI"], u["deflection"]["initial"], u["slewing"]["mass"], u["slewing"]["length"]) == \
            (want["units[0].slewing.EI"], want["units[0].deflection.initial"], mass[k], length[k])
        assert d["simulation"]["output_dt"] == dt[k] and d["simulation"]["t_end"] == 2   # override kept
    assert len({c.hash for c in cases}) == len(cases)


def test_an_invalid_case_is_reported_with_its_parameters_and_nothing_runs(tmp_path):
    sweep = write_sweep(tmp_path, {**CANTILEVER, "grid": {"units[0].slewing.mass": [200, -5, 100]}})
    r = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "out", "--workers", "0"],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    # at the sweep file's line of the grid key (the case's scene text, made by replace, is in no file)
    line = sweep.read_text().splitlines().index("  units[0].slewing.mass:") + 1
    assert f'case 1 {{"units[0].slewing.mass": -5}}: {sweep}:{line}: grid.units[0].slewing.mass: must be > 0' \
        in r.stderr, r.stderr
    assert "case 0" not in r.stderr and "case 2" not in r.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("metric, reason", [
    ("max_abs(no_such_column)", "no output column `no_such_column`"),
    ("peak(tip_defl_1)", "unknown function `peak`"),
    ("settling_time(tip_defl_1)", "takes the column and 1 number"),
    ("rms(tip_defl_1, before: 3)", "unknown option `before`"),
    ("max_abs tip_defl_1", "is not function(column"),
])
def test_bad_metrics_are_refused_before_running(metric, reason):
    with pytest.raises(SweepError) as e:
        build_cases(Spec({**CANTILEVER, "metrics": {"m": metric}}))
    assert reason in str(e.value) and "m" in str(e.value)


@pytest.mark.parametrize("spec, key", [
    ({"grid": {"units[0].slewing.mass": 200}}, "grid.units[0].slewing.mass"),
    ({"monte_carlo": {"samples": 0, "vary": {"a": {"normal": [0, 1]}}}}, "monte_carlo.samples"),
    ({"monte_carlo": {"samples": 3, "vary": {"units[0].slewing.mass": {"normal": [200, -1]}}}},
     "monte_carlo.vary.units[0].slewing.mass"),
    ({"monte_carlo": {"samples": 3, "vary": {"units[0].slewing.mass": {"gamma": [1, 2]}}}},
     "monte_carlo.vary.units[0].slewing.mass"),
    ({"monte_carlo": {"samples": 3, "vary": {"control.noise.seed": {"index": -1}}}},
     "monte_carlo.vary.control.noise.seed"),
    ({"monte_carlo": {"samples": 3, "vary": {"control.noise.seed": {"index": 1.5}}}},
     "monte_carlo.vary.control.noise.seed"),
    ({"gird": {}}, "gird"),
    ({"scene": "no_such.yaml"}, "scene"),
])
def test_bad_sweep_files_name_the_key(spec, key):
    with pytest.raises(SweepError) as e:
        Spec({**CANTILEVER, **spec})
    assert e.value.key == key


def test_duplicate_cases_are_refused():
    with pytest.raises(SweepError, match="the same scene as case 0"):
        build_cases(Spec({**CANTILEVER, "grid": {"units[0].slewing.mass": [200, 200]}}))


def test_metrics_on_known_rows():
    t = np.arange(6.0)
    x = np.array([10.0, 5.0, -0.3, 0.1, 0.15, 0.05])
    res = flexsim.Result(["t", "x"], np.column_stack([t, x]), "{}")
    assert Metric.parse("max_abs(x)")(res) == 10.0
    assert Metric.parse("final(x)")(res) == 0.05
    assert Metric.parse("min(x)")(res) == -0.3
    assert Metric.parse("rms(x, after: 3)")(res) == np.sqrt((0.01 + 0.0225 + 0.0025) / 3)
    assert Metric.parse("rms(x, after=3)")(res) == Metric.parse("rms(x, after: 3)")(res)
    # band 0.02 * 10 = 0.2: the last row outside is t = 2 (|-0.3|), settled from t = 3 on
    assert Metric.parse("settling_time(x, 0.02)")(res) == 3.0
    # band 0.1: 0.15 at t = 4 is outside, the last row alone is inside: a crossing, not settled at t_end
    assert np.isnan(Metric.parse("settling_time(x, 0.01)")(res))
    assert np.isnan(Metric.parse("settling_time(x, 0.001)")(res))  # the last row is outside: never
    assert Metric.parse("settling_time(x, 0.04, after: 1)")(res) == 3.0   # band 0.2 of max 5 from t = 1


def test_serial_sweep_equals_plain_runs_and_resumes(tmp_path):
    sweep = {**CANTILEVER, "grid": {"units[0].slewing.EI": [3e5, 5.5e5, 8e5]},
             "metrics": {**CANTILEVER["metrics"], "tip_rms": "rms(tip_defl_1, after: 1)",
                         "peak_python": lambda res: float(np.max(res["tip_defl_1"]))}}
    df = flexsim.sweep(sweep, out=tmp_path, workers=0)
    assert list(df.columns) == ["case", "units[0].slewing.EI", "peak_tip", "final_tip", "tip_rms", "peak_python",
                                "status", "wall_s", "worker", "message", "warnings", "hash"]
    base = flexsim.Scene.load(SOURCE / "scenes" / "cantilever.yaml")
    for i, ei in enumerate([3e5, 5.5e5, 8e5]):
        # the sweep's task (a case from its scene text) gives a plain run's numbers bit for bit
        res = flexsim.Simulation(base.replace({"units[0].slewing.EI": ei, "simulation.t_end": 2})).run()
        x = res["tip_defl_1"]
        assert df["peak_tip"][i] == np.max(np.abs(x)) and df["final_tip"][i] == x[-1]
        assert df["tip_rms"][i] == np.sqrt(np.mean(x[res.t >= 1] ** 2)) and df["peak_python"][i] == np.max(x)
        assert df["status"][i] == "ok" and df["worker"][i] == "local"
    text = (tmp_path / "sweep.csv").read_text()
    assert flexsim.sweep(sweep, out=tmp_path, workers=0).equals(df)   # nothing ran again:
    assert (tmp_path / "sweep.csv").read_text() == text                # the same wall times
    info = json.loads((tmp_path / "sweep.json").read_text())
    assert info["kept_from_before"] == 3 and info["totals"] == {"ok": 3} and info["state"] == "completed"
    # a lost row runs again, alone
    lines = text.splitlines(keepends=True)
    (tmp_path / "sweep.csv").write_text("".join(lines[:2] + lines[3:]))
    flexsim.sweep(sweep, out=tmp_path, workers=0)
    assert json.loads((tmp_path / "sweep.json").read_text())["kept_from_before"] == 2
    rows = list(csv.reader((tmp_path / "sweep.csv").open()))
    assert rows[1] == next(csv.reader([lines[1]])) and rows[3] == next(csv.reader([lines[3]]))
    assert rows[2][:6] == next(csv.reader([lines[2]]))[:6]              # the same numbers again
    # the full scene of every case, as it ran
    cases = [json.loads(line) for line in (tmp_path / "cases.jsonl").read_text().splitlines()]
    assert [c["hash"] for c in cases] == list(df["hash"])
    assert flexsim.Scene.from_yaml(cases[2]["scene"]).to_dict()["units"][0]["slewing"]["EI"] == 8e5
    # another metric is another case: everything runs again
    flexsim.sweep({**sweep, "metrics": {"peak_tip": "max_abs(tip_defl_1)"}}, out=tmp_path, workers=0)
    assert json.loads((tmp_path / "sweep.json").read_text())["kept_from_before"] == 0


def test_rows_are_appended_as_cases_finish_and_a_cut_row_runs_again(tmp_path):
    seen = []   # sweep.csv's data rows as each case computes its metric (serial: here, in order)

    def rows_so_far(res):
        seen.append(len((tmp_path / "sweep.csv").read_text().splitlines()) - 1)
        return 0.0

    sweep = {**CANTILEVER, "grid": {"units[0].slewing.EI": [3e5, 5.5e5, 8e5]},
             "metrics": {"peak_tip": "max_abs(tip_defl_1)", "rows": rows_so_far}}
    df = flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    assert seen == [0, 1, 2]                 # each finished case's row is there before the next runs
    text = (tmp_path / "sweep.csv").read_text()
    # a kill in the middle of a row's write: the cut row is not a row, its case runs again
    (tmp_path / "sweep.csv").write_text(text[:-30])
    again = flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    assert json.loads((tmp_path / "sweep.json").read_text())["kept_from_before"] == 2
    assert again.drop(columns="wall_s").equals(df.drop(columns="wall_s"))
    assert again["wall_s"][:2].equals(df["wall_s"][:2]) and again["wall_s"][2] != df["wall_s"][2]
    assert (tmp_path / "sweep.csv").read_text().count("\n") == 4      # the header and 3 whole rows


def test_another_flexsim_build_runs_every_case_again(tmp_path, monkeypatch, capsys):
    # a folder's rows come from the build that computed them: another build (here: told so) must
    # not reuse them silently
    sweep = {**CANTILEVER, "grid": {"units[0].slewing.EI": [3e5, 8e5]}}
    first = flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    assert json.loads((tmp_path / "sweep.json").read_text())["versions"]["flexsim_build"] == sweeps.build_id()
    capsys.readouterr()
    monkeypatch.setattr(sweeps, "build_id", lambda: "0.1+000000000000")
    again = flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    assert json.loads((tmp_path / "sweep.json").read_text())["kept_from_before"] == 0
    assert "2 row(s) of" in capsys.readouterr().err          # said, not silent
    assert not set(again["hash"]) & set(first["hash"])
    assert again.drop(columns=["hash", "wall_s"]).equals(first.drop(columns=["hash", "wall_s"]))
    assert flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)["wall_s"].equals(again["wall_s"])  # kept


def test_the_build_id_is_a_digest_of_every_file_a_case_runs(tmp_path, monkeypatch):
    # what a case's numbers come from: the compiled core, the shared libraries the loader gives it
    # (here, independently: the files mapped into this process, which has imported the core), numpy's
    # core and the package's modules on a case's path; not the command line or the viewer
    inputs = sweeps.build_inputs()
    with open("/proc/self/maps") as f:
        mapped = {line.split()[-1] for line in f if "/" in line}
    import numpy.core._multiarray_umath as umath
    needed = [p for p in mapped if any(os.path.basename(p).startswith(lib) for lib in
                                       ("libsundials_cvode", "libsundials_arkode", "libyaml-cpp", "libm.",
                                        "libstdc++", "libc.", "libgcc_s"))]
    assert len(needed) == 7 and set(needed) <= set(inputs), (needed, inputs)
    for f in (sweeps._core.__file__, umath.__file__, sweeps.__file__, flexsim.simulation.__file__,
              flexsim.scene.__file__, flexsim.sweep_metrics.__file__):
        assert f in inputs
    assert not any(os.path.basename(p) in ("flexsim", "view.html") or "/cli/" in p for p in inputs)
    assert sweeps.build_files() == {p: hashlib.sha256(open(p, "rb").read()).hexdigest() for p in inputs}
    real = sweeps.build_id()
    assert real.startswith(flexsim.__version__ + "+")
    # each file's bytes are in it (one bit of any one changes it), their paths are not (another
    # folder with the same files is the same build)
    copies = []
    for i, p in enumerate(inputs):
        copies.append(tmp_path / f"{i}_{os.path.basename(p)}")
        copies[-1].write_bytes(open(p, "rb").read())
    monkeypatch.setattr(sweeps, "build_inputs", lambda: [str(c) for c in copies])
    try:
        sweeps.build_files.cache_clear(), sweeps.build_id.cache_clear()
        assert sweeps.build_id() == real
        for c in copies:
            data = bytearray(c.read_bytes())
            data[len(data) // 2] ^= 1
            c.write_bytes(bytes(data))
            sweeps.build_files.cache_clear(), sweeps.build_id.cache_clear()
            assert sweeps.build_id() != real, c.name
            data[len(data) // 2] ^= 1
            c.write_bytes(bytes(data))
    finally:
        monkeypatch.undo()
        sweeps.build_files.cache_clear(), sweeps.build_id.cache_clear()
    assert sweeps.build_id() == real


def test_a_case_not_saved_computes_and_holds_no_geometry(tmp_path, monkeypatch):
    # the geometry frames are the viewer's drawing of a saved run: without save_runs a case's run
    # has no geometry (no members to draw: none computed, no frame held), with it every row has its
    # frame and runs/ its geometry.bin; the table is the same either way but the wall times
    ran = []

    class Recorded(flexsim.Simulation):
        def advance(self, t, wall_limit=None):
            ran.append(self)
            return super().advance(t, wall_limit)

    monkeypatch.setattr(sweeps, "Simulation", Recorded)
    sweep = {**CANTILEVER, "grid": {"units[0].slewing.EI": [3e5, 8e5]}}
    plain = flexsim.sweep(sweep, out=tmp_path / "plain", workers=0, plots=False)
    assert len(ran) == 2
    for sim in ran:
        assert sim._core.geometry_layout() == "" and sim._core.geometry().size == 0 and sim.result().geometry is None
    ran.clear()
    saved = flexsim.sweep(sweep, out=tmp_path / "saved", workers=0, plots=False, save_runs=True)
    assert len(ran) == 2
    for sim in ran:
        res = sim.result()
        assert res.geometry.shape[0] == len(res) and res.geometry.shape[1] > 0
    assert len(list((tmp_path / "saved" / "runs").glob("*/geometry.bin"))) == 2
    assert saved.drop(columns="wall_s").equals(plain.drop(columns="wall_s"))


def test_progress_line(capsys):
    spec = {**CANTILEVER, "grid": {"simulation.integrator": ["bdf", "dopri5"]},
                 "overrides": {"simulation.t_end": 0.5}}
    flexsim.sweep(spec, workers=0, progress=True)
    err = capsys.readouterr().err
    assert err.startswith("\rflexsim sweep: 1/2 done, 0 failed, ETA ")
    assert "\rflexsim sweep: 2/2 done, 0 failed, ETA 0m00s" in err and err.endswith("\n")


def test_a_timed_out_case_runs_again_on_resume(tmp_path):
    # case 1 over 300 s takes a second or more; 0.2 s stops it (serially: the same task code)
    spec = {"scene": str(SOURCE / "scenes" / "case1.yaml"), "grid": {"simulation.t_end": [300, 2]},
            "metrics": {"peak_tip": "max_abs(tip_defl_1)"}}
    df = flexsim.sweep(spec, out=tmp_path, workers=0, case_timeout=0.2, plots=False)
    assert list(df["status"]) == ["timeout", "ok"] and df["wall_s"][0] < 1.0
    df = flexsim.sweep(spec, out=tmp_path, workers=0, plots=False)   # no timeout now
    assert list(df["status"]) == ["ok", "ok"]
    info = json.loads((tmp_path / "sweep.json").read_text())
    assert info["kept_from_before"] == 1 and info["totals"] == {"ok": 2}


def test_a_misspelt_dispersion_is_refused_not_silently_dropped():
    # Basilisk's #1164: dispersions silently not applied.  Here a key path the scene does not
    # have is an unknown key of the scene parser, for every case, before anything runs.
    spec = Spec({**CANTILEVER, "monte_carlo": {"samples": 3, "seed": 1,
                                               "vary": {"units[0].slewing.mas": {"normal": [200, 5]}}}})
    with pytest.raises(SweepError) as e:
        build_cases(spec)
    assert str(e.value).count("units[0].slewing.mas: unknown key (did you mean `mass`?)") == 3


def test_wall_limit_stops_at_a_step_and_the_run_continues_unchanged():
    # case_timeout's mechanism: the run's stop check reads the clock at every integrator step
    scene = flexsim.Scene.load(SOURCE / "scenes" / "case1.yaml")
    sim = flexsim.Simulation(scene, t_end=300)    # about a second of one core, more when loaded
    t0 = time.perf_counter()
    assert sim.advance(300, wall_limit=0.05) == "interrupted"
    # a step of case 1 is well under a millisecond; 0.5 s is the margin for a shared machine
    assert time.perf_counter() - t0 < 0.5 and 0 < sim.t < 300
    assert sim.advance(300) == "completed"
    assert np.array_equal(sim.result().rows, flexsim.Simulation(scene, t_end=300).run().rows)
    with pytest.raises(ValueError, match="wall_limit must be > 0"):
        sim.advance(300, wall_limit=0)


def test_plots_carry_the_metrics_units_and_name_their_scale(tmp_path, monkeypatch):
    import matplotlib.figure
    import pandas as pd

    from flexsim.sweep_plots import _scale

    assert Metric.parse("max_abs(tip_defl_1)").unit == "m" and Metric.parse("final(pitch_deg)").unit == "deg"
    assert Metric.parse("settling_time(err_alpha_deg_1, 0.02)").unit == "s"
    assert _scale(pd.Series([-5.1e-11, 2e-12]), "deg") == (1e-11, " (1e-11 deg)")
    assert _scale(pd.Series([3e4, 1e3]), "") == (1.0, "") and _scale(pd.Series([0.004, 0.01]), "m") == (1.0, " (m)")
    labels = {}   # each saved figure's axis names and offset texts (what overlapped before)

    def record(fig, path, **kw):
        fig.canvas.draw()   # the offset texts are set when the ticks are drawn
        labels[path.rsplit("/", 1)[1]] = [(a.get_xlabel(), a.get_ylabel(), a.xaxis.get_offset_text().get_text(),
                                           a.yaxis.get_offset_text().get_text()) for a in fig.axes]
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", record)
    # EI within 0.5 of 5.5e5: without useOffset=False its axes would get an offset text
    spec = {**CANTILEVER, "monte_carlo": {"samples": 6, "seed": 2,
                                          "vary": {"units[0].slewing.EI": {"uniform": [550000, 550000.5]}}},
            "metrics": {"peak_tip": "max_abs(tip_defl_1)", "energy_residual": "max_abs(energy_residual)"}}
    flexsim.sweep(spec, out=tmp_path, workers=0)
    assert labels["hist_peak_tip.png"][0][0] == "peak_tip = max_abs(tip_defl_1) (m)"
    assert labels["hist_energy_residual.png"][0][0].startswith("energy_residual = max_abs(energy_residual) (1e-")
    names = [n for axes in labels["scatter_matrix.png"] for n in axes[:2] if n]
    assert "peak_tip (m)" in names and any(n.startswith("energy_residual\n(1e-") for n in names), names
    assert all(not t for axes in labels.values() for a in axes for t in a[2:]), labels   # no offset texts


def test_the_warnings_column_holds_each_case_s_validity_warnings(tmp_path):
    # a 1 m initial tip deflection on the 7.5 m cantilever is past the 0.1 x length of the
    # small-deflection model: run.json warns (docs/outputs.md), and so does the case's row
    sweep = {**CANTILEVER, "overrides": {"simulation.t_end": 0.2},
             "grid": {"units[0].deflection.initial": [[0.05], [1.0]]}}
    df = flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    base = flexsim.Scene.load(SOURCE / "scenes" / "cantilever.yaml")
    for i, e in enumerate([0.05, 1.0]):
        res = flexsim.Simulation(base.replace({"units[0].deflection.initial": [e], "simulation.t_end": 0.2})).run()
        assert df["warnings"][i] == sweeps.warnings_cell(res.meta["warnings"])
    assert df["warnings"][0] == "" and "deflection: " in df["warnings"][1], df["warnings"]
    assert rows_of(tmp_path)[1]["warnings"] == df["warnings"][1]


def test_a_resumed_sweep_says_so(tmp_path, capsys):
    sweep = {**CANTILEVER, "grid": {"units[0].slewing.EI": [3e5, 5.5e5, 8e5]}}
    flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    assert "resuming" not in capsys.readouterr().err
    text = (tmp_path / "sweep.csv").read_text().splitlines(keepends=True)
    (tmp_path / "sweep.csv").write_text("".join(text[:-1]))
    flexsim.sweep(sweep, out=tmp_path, workers=0, plots=False)
    assert f"flexsim sweep: resuming {tmp_path / 'sweep.csv'}: 2 kept, 1 to run\n" in capsys.readouterr().err


def rows_of(directory):
    with open(directory / "sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_skip_invalid_runs_the_valid_cases_and_reports_the_others(tmp_path):
    sweep = write_sweep(tmp_path, {**CANTILEVER, "grid": {"units[0].slewing.mass": [200, -5, 100, 200]}})
    r = subprocess.run([BINARY, "sweep", sweep, "--out", tmp_path / "out", "--workers", "0", "--no-plots",
                        "--skip-invalid"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "2 invalid case(s), not run:" in r.stderr
    assert 'case 1 {"units[0].slewing.mass": -5}: ' in r.stderr and "units[0].slewing.mass: must be > 0" in r.stderr
    assert 'case 3 {"units[0].slewing.mass": 200}: the same scene as case 0' in r.stderr
    assert [row["case"] for row in rows_of(tmp_path / "out")] == ["0", "2"]
    info = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert len(info["invalid_cases"]) == 2 and info["invalid_cases"][0].startswith("case 1 ")
    assert info["cases"] == 2 and info["totals"] == {"ok": 2}
