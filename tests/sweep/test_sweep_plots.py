"""A sweep's plots: a metric no case has, cases without a value or not ok, and a grid of two
parameters (python/flexsim/sweep_plots.py)."""

import math
import re
import subprocess
import warnings

import matplotlib.figure
import pandas as pd
import pytest

import flexsim
from flexsim.sweep_plots import plot_sweep
from flexsim.sweeps import Spec

from conftest import BINARY, SOURCE, write_sweep

CANTILEVER = str(SOURCE / "scenes" / "cantilever.yaml")


@pytest.fixture
def figures(monkeypatch):
    """{file name: figure} of every PNG the plots would write (drawn, not written)."""
    saved = {}

    def record(fig, path, **kw):
        fig.canvas.draw()
        saved[path.rsplit("/", 1)[1]] = fig
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", record)
    return saved


def test_a_metric_no_case_has_is_reported_not_a_crash(tmp_path, figures):
    # the undamped cantilever never settles to 0.1 % of its first swing: nan in every case
    spec = {"scene": CANTILEVER, "overrides": {"simulation.t_end": 1},
            "monte_carlo": {"samples": 4, "seed": 1, "vary": {"units[0].slewing.EI": {"uniform": [5e5, 6e5]}}},
            "metrics": {"peak_tip": "max_abs(tip_defl_1)", "settle": "settling_time(tip_defl_1, 0.001)"}}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        df = flexsim.sweep(spec, out=tmp_path / "py", workers=0)
    # peak_tip is the initial 0.05 m in every case: a constant column, drawn without pandas' warning
    assert not [w for w in caught if "identical low and high" in str(w.message)], [str(w.message) for w in caught]
    assert df["settle"].isna().all() and list(df["status"]) == ["ok"] * 4
    title = figures["hist_settle.png"].axes[0].get_title()
    assert title == "0 of 4 cases; 4 never settled", title
    assert figures["hist_peak_tip.png"].axes[0].get_title().startswith("4 of 4 cases, mean 0.05 m")
    assert figures["scatter_matrix.png"]._suptitle.get_text() == "no case has a value of settle"
    # and the command line (it stopped with exit 1 in scatter_matrix, at every rerun)
    r = subprocess.run([BINARY, "sweep", write_sweep(tmp_path, spec), "--out", tmp_path / "cli", "--workers", "0"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cli" / "plots" / "scatter_matrix.png").exists()
    assert "nan,ok" in (tmp_path / "cli" / "sweep.csv").read_text()


def test_a_grid_plot_is_not_averaged_over_the_other_parameter_and_shows_failed_cases(figures, tmp_path):
    spec = Spec({"scene": CANTILEVER, "grid": {"units[0].slewing.EI": [3e5, 5e5, 8e5],
                                               "units[0].slewing.mass": [100, 200]},
                 "metrics": {"peak": "max_abs(tip_defl_1)", "settle": "settling_time(tip_defl_1, 0.5)"}})
    ei, mass = [3e5, 3e5, 5e5, 5e5, 8e5, 8e5], [100, 200] * 3
    df = pd.DataFrame({"case": range(6), "units[0].slewing.EI": ei, "units[0].slewing.mass": mass,
                       "peak": [1.0, 2.0, 3.0, 4.0, math.nan, 6.0], "settle": [1.0, math.nan, 1.0, 1.0, math.nan, 1.0],
                       "status": ["ok", "ok", "ok", "ok", "failed", "ok"]})
    plot_sweep(df, spec, str(tmp_path))
    ax = figures["peak_vs_units_0__slewing_EI.png"].axes[0]
    assert ax.get_xlabel() == "units[0].slewing.EI (N m²)"                # the key's unit (docs/scenes.md)
    lines = {line.get_label(): (list(line.get_xdata()), list(line.get_ydata())) for line in ax.get_lines()}
    # one line a mass, each through its own cases only (not one line zigzagging through both)
    assert lines["units[0].slewing.mass = 100"] == ([3e5, 5e5], [1.0, 3.0])
    assert lines["units[0].slewing.mass = 200"] == ([3e5, 5e5, 8e5], [2.0, 4.0, 6.0])
    assert lines["not ok (1: failed)"][0] == [8e5]                    # marked at its EI, at the bottom
    settle = {line.get_label(): list(line.get_xdata()) for line in figures[
        "settle_vs_units_0__slewing_EI.png"].axes[0].get_lines()}
    assert settle["never settled (1)"] == [3e5]


def documented_units():
    """{key path: unit} of docs/scenes.md: each numeric key of a section's table (under its path),
    and each key of the coordinates' table, `initial_deg` (deg), at each coordinate."""
    prefixes = {"## environment": ["environment."], "## platform": ["platform."], "## base": ["base."],
                "**joint**": ["units[0].joint."], "**segment**": ["units[0].slewing.", "units[0].deployable."],
                "## simulation": ["simulation."], "## control": ["control."], "## Coordinates": "coordinates"}
    units, where, tables_seen = {}, None, 0
    for line in (SOURCE / "docs" / "scenes.md").read_text().splitlines():
        head = next((h for h in prefixes if line.startswith(h)), None)
        if head or line.startswith("## "):
            where, tables_seen = prefixes.get(head), 0
        if line.startswith("| key"):
            tables_seen += 1
        if not line.startswith("| ") or where is None or tables_seen != 1:   # a section's first table only
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        if where == "coordinates":
            for column, paths in ((cells[1], ["platform.pitch.", "units[0].alpha."]),
                                  (cells[2], ["base.s.", "units[0].length."])):
                for key, unit in re.findall(r"`(\w+)` \(([^)]+)\)", column):
                    units.update({p + key: unit for p in paths})
        elif cells[1].startswith("number"):
            units.update({p + cells[0].strip("`"): cells[2] for p in where})
    return units


def test_a_parameter_axis_carries_the_scene_key_s_unit():
    from flexsim.sweep_plots import parameter_unit

    documented = documented_units()
    assert len(documented) >= 30 and documented["units[0].joint.stiffness"] == "N m/rad", documented
    assert {k: parameter_unit(k) for k in documented} == documented
    # the prose of the units' table: payload `mass` (kg) and `inertia` (kg m²), beta in deg, deg/s
    assert [parameter_unit(k) for k in ("units[2].payload.mass", "units[0].payload.inertia",
                                        "units[1].beta.initial_deg", "units[1].beta.rate_deg")] == \
        ["kg", "kg m²", "deg", "deg/s"]
    assert parameter_unit("name") == "" and parameter_unit("simulation.rtol") == ""
