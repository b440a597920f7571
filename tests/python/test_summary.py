"""run.json's summary (runtime/run/run_summary.cpp) and the sweeps' metrics (sweep_metrics.py) are
two codes of the same rules: a settling time, a peak and a final value of a column read alike."""
import math

import pytest

import flexsim
from flexsim.sweep_metrics import Metric
from conftest import scene_path


@pytest.fixture(scope="module")
def fig8():
    # 60 s of Fig. 8: every controlled error settles into 2 % of its peak well before the end
    return flexsim.Simulation(flexsim.Scene.load(scene_path("fig8.yaml"))).run(t_end=60)


def test_the_summarys_figures_are_the_sweep_metrics_of_the_same_rows(fig8):
    summary = fig8.meta["summary"]
    assert summary["tracking"], summary
    for name, k in summary["tracking"].items():
        column = k["column"]
        settling = Metric.parse(f"settling_time({column}, 0.02)")(fig8)
        assert not math.isnan(settling), name
        assert k["settling_time_s"] == settling, (name, k, settling)
        assert k["final_error"] == Metric.parse(f"final({column})")(fig8), name
        assert k["peak_error"] == Metric.parse(f"max_abs({column})")(fig8), name
    for name, p in summary["peak_control"].items():
        assert p["value"] == Metric.parse(f"max_abs({name})")(fig8), name
