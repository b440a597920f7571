"""tools/gravity_expansion.py, the independent measure of what the gravity-gradient expansion
leaves out (docs/scenes.md, `gravity: exact`): its series against 60-digit arithmetic, its
geometry against the run's end effector, and case 1's figures over a short run."""

import math
import sys

import numpy as np

from conftest import SOURCE

sys.path.insert(0, str(SOURCE / "tools"))
import gravity_expansion as g  # noqa: E402


def test_remainder_series_against_sixty_digits():
    mp = __import__("mpmath")
    mp.mp.dps = 60
    mu = 3.986004418e14
    D = np.array([6778137.0 * math.cos(0.3), 6778137.0 * math.sin(0.3)])
    rho = np.array([[12.3, -4.1], [-60.0, 0.8], [7.0, 7.0]])
    w = np.array([1.0, 2.0, 3.0])
    rem, tid = g.potentials([(D, rho, w)], mu)
    R = mp.sqrt(mp.mpf(D[0]) ** 2 + mp.mpf(D[1]) ** 2)
    exact_rem = exact_tid = mp.mpf(0)
    for r, m in zip(rho, w):
        c = mp.mpf(D[0]) * r[0] + mp.mpf(D[1]) * r[1]
        s2 = mp.mpf(r[0]) ** 2 + mp.mpf(r[1]) ** 2
        full = -mu * m / mp.sqrt((mp.mpf(D[0]) + r[0]) ** 2 + (mp.mpf(D[1]) + r[1]) ** 2)
        second = -mu * m * (3 * c ** 2 - R ** 2 * s2) / (2 * R ** 5)
        exact_rem += full - (-mu * m * (1 / R - c / R ** 3)) - second
        exact_tid += second
    assert abs(rem / float(exact_rem) - 1) < 1e-13   # measured 2e-16
    assert abs(tid / float(exact_tid) - 1) < 1e-13


def test_case1_geometry_and_figures():
    r = g.study(str(SOURCE / "scenes" / "case1.yaml"), 10, 2)
    # the reconstruction from MODEL.md's shapes and frames meets the model's x_e, y_e (measured 6e-10 m)
    assert r["ee"] < 1e-8
    # what the expansion leaves out: 2.2e-7 of the tidal potential, 4.2e-8 of the pitch's tidal torque
    # over 200 s (tools/gravity_expansion.py); the units' forces 2e-6 (their extent over the radius)
    assert 1e-8 < r["dV"] < 1e-6
    dq, q2 = r["per"]["pitch"]
    assert 1e-9 < dq / q2 < 1e-7
    dq, q2 = r["per"]["psi_1"]
    assert 1e-7 < dq / q2 < 1e-5
