"""The sweep's metrics of a loop's robustness (growth, stable) on hand-made rows, and docs/sweeps.md's
metric table against the metric functions."""

import math
import re

import numpy as np

import flexsim
from flexsim.sweep_metrics import Metric

from conftest import SOURCE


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


def test_the_metric_table_of_docs_sweeps_is_the_functions():
    """docs/sweeps.md's metric table names every metric function, and no other (FUNCTIONS)."""
    from flexsim.sweep_metrics import FUNCTIONS

    rows = [line for line in (SOURCE / "docs" / "sweeps.md").read_text().splitlines() if line.startswith("  | `")]
    documented = {name for line in rows for name in re.findall(r"`(\w+)\(", line.split("|")[1])}
    assert documented == set(FUNCTIONS)
