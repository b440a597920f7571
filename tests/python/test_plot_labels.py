"""tools/plot.py's labels and units (FIXED, PER_UNIT, describe) against the simulation library's
column_unit (output_rows.hpp, the one rule for a column's unit; docs/outputs.md's table): every
column of every scene under scenes/ (the spatial model's, a controller's) and of the table has a
label of its own and column_unit's unit, so that the plots and the simulator never drift."""

import importlib.util
import re

import flexsim
from conftest import SOURCE
from flexsim.simulation import column_unit


def plot_module():
    spec = importlib.util.spec_from_file_location("flexsim_plot", SOURCE / "tools" / "plot.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def documented_columns():
    """docs/outputs.md's table of columns, k = 1, 2 read as unit numbers."""
    text = (SOURCE / "docs" / "outputs.md").read_text().split("### Columns and units", 1)[1]
    names = set()
    for cells in re.findall(r"^\| (.+) \| (.+) \|$", text.split("\n## ", 1)[0], re.M)[1:]:
        for name in re.findall(r"`(\w+)`", cells[0]):
            names |= {name.replace("_k", "_" + k) for k in "12"}
    return names


def test_every_column_has_a_label_and_column_units_unit():
    describe = plot_module().describe
    columns = documented_columns()
    scenes = sorted((SOURCE / "scenes").rglob("*.yaml"))
    assert any("spatial" in p.parts for p in scenes)
    for path in scenes:
        columns |= set(flexsim.Simulation(flexsim.Scene.load(path))._core.columns())
    for spatial in ("roll_deg", "platform_defl_w_base", "tip_defl_w_1", "twist_deg_1", "joint_z_1", "H_x",
                    "z_e", "u_yaw", "err_roll_deg"):
        assert spatial in columns, spatial   # the scenes and the table write the spatial model's
    unlabelled = sorted(c for c in columns if describe(c)[0] == c and c != "t")
    assert not unlabelled, unlabelled
    wrong = {c: (describe(c)[1], column_unit(c)) for c in columns if describe(c)[1] != column_unit(c)}
    assert not wrong, wrong
    # --full's coordinates and rates: their name, no unit (column_unit's "")
    assert describe("q_alpha_1") == ("alpha_1", column_unit("q_alpha_1") or "")
    assert describe("qd_delta_w_1_1") == ("delta_w_1_1 rate", column_unit("qd_delta_w_1_1"))
