"""A sweep over a spatial scene (model: spatial) on the sweep's LocalCluster: a joint axis and the
hub's inertia vary, the cases run on the workers and their metrics are those of the same runs
made directly (and of a serial sweep, bit for bit)."""

import itertools
import json

import numpy as np

import flexsim

from conftest import SOURCE

FREE_ARM = SOURCE / "scenes" / "spatial" / "free_arm_3.yaml"
METRICS = {"final_roll": "final(roll_deg)", "peak_z_e": "max_abs(z_e)", "H_z": "final(H_z)"}
GRID = {"units[2].joint.axis": [[0.3, -0.5, 0.8], "y"],
        "platform.hub": [{"mass": 500, "inertia": [800, 600, 600]}, {"mass": 500, "inertia": [1600, 600, 600]}]}


def value(cell):
    """A parameter's value from its sweep.csv cell: a list or mapping is JSON there, a word itself."""
    try:
        return json.loads(cell)
    except ValueError:
        return cell


def test_a_spatial_sweep_runs_on_the_cluster(client):
    spec = {"scene": str(FREE_ARM), "overrides": {"simulation.t_end": 2, "simulation.output_dt": 0.5},
            "grid": GRID, "metrics": METRICS}
    df = flexsim.sweep(spec, client=client)
    assert list(df["status"]) == ["ok"] * 4, df["message"]
    assert set(df["worker"]) <= set(client.scheduler_info()["workers"])
    serial = flexsim.sweep(spec, workers=0)
    cols = [c for c in df.columns if c not in ("wall_s", "worker")]
    assert df[cols].equals(serial[cols])
    points = [dict(zip(GRID, v)) for v in itertools.product(*GRID.values())]
    assert [{k: value(row[k]) for k in GRID} for _, row in df.iterrows()] == points   # the cases, in order
    base = flexsim.Scene.load(FREE_ARM)
    for _, row in df.iterrows():
        changes = {k: value(row[k]) for k in GRID}
        res = flexsim.Simulation(base.replace({**spec["overrides"], **changes})).run()
        assert row["final_roll"] == res["roll_deg"][-1]
        assert row["peak_z_e"] == np.abs(res["z_e"]).max()
        assert row["H_z"] == res["H_z"][-1]
    # each key changes the motion: four different cases
    assert df["final_roll"].nunique() == 4
