"""The robustness study (examples/robustness.py, examples/sweeps/fig8_robustness.yaml; docs/control.md
"Robustness studies"): its metrics on hand-made rows, its delay-margin prediction on a closed form,
the quick study end to end on a LocalCluster, and its nominal case against the plain run."""

import importlib.util
import math
import re
import subprocess
import sys

import matplotlib.image
import numpy as np
import pandas as pd
import pytest

import flexsim
from flexsim.sweep_metrics import Metric

from conftest import SOURCE

spec = importlib.util.spec_from_file_location("robustness", SOURCE / "examples" / "robustness.py")
robustness = importlib.util.module_from_spec(spec)
spec.loader.exec_module(robustness)


def test_growth_and_stable_on_known_rows():
    t = np.arange(7.0)
    x = np.array([1.0, -1.0, 4.0, 2.0, -1.0, -3.0, 0.5])
    res = flexsim.Result(["t", "x"], np.column_stack([t, x]), "{}")
    # window 2: the last rows t > 4 (|-3|, 0.5) over the rows 2 < t <= 4 (2, |-1|)
    assert Metric.parse("growth(x, 2)")(res) == 1.5
    assert Metric.parse("stable(x, 2, 2)")(res) == 1.0
    assert Metric.parse("stable(x, 2, 1.4)")(res) == 0.0
    # window 1: t > 5 (0.5) over 4 < t <= 5 (3)
    assert Metric.parse("growth(x, 1)")(res) == 0.5 / 3
    # a run shorter than two windows has no verdict
    assert math.isnan(Metric.parse("growth(x, 4)")(res))
    assert math.isnan(Metric.parse("stable(x, 4, 2)")(res))
    assert Metric.parse("stable(x, 2, 2)").unit == "" and Metric.parse("growth(x, 2)").unit == ""


def test_verdict():
    v = robustness.verdict
    assert (v("ok", 1.0), v("ok", 0.0), v("failed", math.nan), v("timeout", math.nan), v("ok", math.nan)) == (
        "stable", "unstable", "unstable", "unknown", "unknown")


def test_delay_margin_of_the_delayed_double_integrator():
    """x'' = -(Kp x + Kv x')(t - d): omega^4 = Kp^2 + Kv^2 omega^2, omega d* = arg(Kp + i Kv omega)
    (control_loop_test's DelayDestabilizesWhereTheLinearAnalysisSays: 2.544 rad/s, 0.3556 s)."""
    kp, kv = 4.0, 2.0
    w = math.sqrt((kv**2 + math.sqrt(kv**4 + 4 * kp**2)) / 2)
    d, w_found = robustness.delay_margin(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0, 0.0], [-kp, -kv]]))
    assert w_found == pytest.approx(w, rel=1e-10) and round(w, 3) == 2.544
    assert d == pytest.approx(math.atan2(kv * w, kp) / w, rel=1e-10) and round(d, 4) == 0.3556
    # unstable without delay: no margin
    assert robustness.delay_margin(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0, 0.0], [kp, -kv]])) == (0, 0)


def test_the_quick_study_runs_and_its_found_margin_is_the_predicted_one(tmp_path):
    r = subprocess.run([sys.executable, str(SOURCE / "examples" / "robustness.py"), "--quick", "--workers", "2",
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(tmp_path / "robustness.csv")
    # the loop without delay is stable; 2 ms is beyond the continuous loop's margin of 0.93 ms
    assert list(df["control.delay"]) == [0, 0.002] and list(df["verdict"]) == ["stable", "unstable"]
    assert list(df["status"]) == ["ok", "failed"] and df["peak_tip"][0] > 0
    assert list(df["payload_mismatch"]) == list(df["units[0].payload.mass"] - 100)
    for name in ("verdict", "peak_tip", "settling"):
        image = matplotlib.image.imread(tmp_path / f"{name}.png")
        assert image.shape[0] > 300 and image.shape[1] > 400 and image.std() > 0.01
    number = r"([0-9.]+)"
    predicted = float(re.search(rf"predicted delay margin: {number} ms", r.stdout).group(1))
    found = float(re.search(rf"found delay margin: {number} ms", r.stdout).group(1))
    assert abs(found / predicted - 1) <= 0.10, r.stdout   # the bound
    assert float(re.search(rf"found / predicted: {number}", r.stdout).group(1)) == pytest.approx(
        found / predicted, abs=2e-4)


@pytest.mark.filterwarnings("ignore::flexsim.FlexsimWarning")   # Fig. 8's control_bandwidth, in both runs
def test_the_nominal_case_is_the_plain_run():
    """The study's case without mismatch (the plant's payload the model's 100 kg, the links' EI the
    scene's), noise 0 and no delay gives the metrics of the plain sampled run of Fig. 8 with that
    payload and no control.model, delay or noise, bit for bit."""
    study = robustness.load_study(quick=True)
    del study["monte_carlo"]
    study["overrides"]["simulation.t_end"] = 20
    study["grid"] = {"control.delay": [0], "units[0].slewing.EI": [5.5e5], "units[0].deployable.EI": [5.5e5],
                     "control.noise.angle_deg": [0],
                     "control.noise.rate_deg": [0], "control.noise.seed": [1]}
    row = flexsim.sweep(study, workers=0).iloc[0]
    assert row["status"] == "ok"

    plain = flexsim.Scene.load(SOURCE / "scenes" / "fig8.yaml").replace(
        {"units[0].payload.mass": 100, "control.sample_period": 0.001, "simulation.output_dt": 0.05})
    res = flexsim.Simulation(plain, geometry=False).run(t_end=20)
    assert row["peak_tip"] == np.abs(res["tip_defl_1"]).max()
    assert row["peak_u_alpha"] == np.abs(res["u_alpha_1"]).max()
    assert row["peak_u_length"] == np.abs(res["u_length_1"]).max()
    for name in ("settling_alpha", "settling_length", "growth", "stable"):
        value = Metric.parse(study["metrics"][name])(res)
        assert row[name] == value or (math.isnan(row[name]) and math.isnan(value)), name


@pytest.mark.filterwarnings("ignore::flexsim.FlexsimWarning")   # Fig. 8's control_bandwidth
def test_each_sample_has_its_own_noise_seed_and_a_seed_gives_its_row():
    """The study's noise seed is monte_carlo's {index: 1}: sample i runs with seed 1 + i.  Two
    samples (seeds 1, 2) at the same noise levels and plant differ; a study whose first sample is
    seed 2 gives that seed's row bit for bit."""
    def rows(first, samples):
        study = robustness.load_study(quick=True)
        study["grid"] = {"control.delay": [0]}
        study["overrides"].update({"simulation.t_end": 2, "control.noise.angle_deg": 0.01,
                                   "control.noise.rate_deg": 0.05})
        study["monte_carlo"].update(samples=samples, vary={"control.noise.seed": {"index": first}})
        return flexsim.sweep(study, workers=0)

    two, again = rows(1, 2), rows(2, 1)
    metrics = ["peak_tip", "peak_u_alpha", "peak_u_length"]
    assert list(two["control.noise.seed"]) == [1, 2] and list(again["control.noise.seed"]) == [2]
    assert (two["status"] == "ok").all() and again["status"][0] == "ok"
    assert all(two[m][0] != two[m][1] for m in metrics), two[metrics]
    assert list(two.iloc[1][metrics]) == list(again.iloc[0][metrics])


def test_the_metric_table_of_docs_sweeps_is_the_functions():
    """docs/sweeps.md's metric table names every metric function, and no other (FUNCTIONS)."""
    from flexsim.sweep_metrics import FUNCTIONS

    rows = [line for line in (SOURCE / "docs" / "sweeps.md").read_text().splitlines() if line.startswith("  | `")]
    documented = {name for line in rows for name in re.findall(r"`(\w+)\(", line.split("|")[1])}
    assert documented == set(FUNCTIONS)


def test_the_full_study_file_builds_every_case():
    """examples/sweeps/fig8_robustness.yaml as `flexsim sweep` reads it: every case a valid scene
    (each delay a whole number of samples, the controller's model a scene of its own)."""
    from flexsim.sweeps import Spec, build_cases

    cases = build_cases(Spec(SOURCE / "examples" / "sweeps" / "fig8_robustness.yaml"))
    study = robustness.load_study()
    assert len(cases) == study["monte_carlo"]["samples"] * len(study["grid"]["control.delay"])
    assert {c.params["control.delay"] for c in cases} == set(study["grid"]["control.delay"])
    # sample i's noise seed 1 + i, the same at every delay (common random numbers across the grid)
    samples = study["monte_carlo"]["samples"]
    assert [c.params["control.noise.seed"] for c in cases] == list(range(1, samples + 1)) * len(
        study["grid"]["control.delay"])
