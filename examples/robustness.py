"""Robustness of Fig. 8's controlled maneuver: a Monte Carlo on Dask and the delay margin (issue 27).

    PYTHONPATH=build/python /usr/bin/python3 examples/robustness.py [--out DIR] [--workers N]
        [--scheduler tcp://HOST:8786] [--quick]

1. The sweep examples/sweeps/fig8_robustness.yaml (the plant's payload and link stiffness
   dispersed about the controller's model, a sampled, delayed and noisy loop, sample i's noise
   seed 1 + i) on a LocalCluster of --workers processes, or on the Dask cluster at --scheduler:
   DIR/sweep/ (the sweep's own outputs, docs/sweeps.md), DIR/robustness.csv (its rows with the
   payload mismatch and the verdict) and the plots DIR/verdict.png, DIR/peak_tip.png,
   DIR/settling.png.
2. The delay margin of the continuous loop (control.delay without sampling, no noise, the nominal
   plant): predicted from the linear models along the nominal run, found by bisection on runs;
   printed with their ratio.

The prediction.  The controller reads the state of t - d, so linearized the loop is
x'(t) = A x(t) + dA x(t - d), A the open loop's (flexsim.linearize), dA = A_cl - A what the
controller adds (A_cl: linearize(closed_loop=True), the same states and inputs).  A root s = i w
needs det(I - e^(-i w d) (i w I - A)^-1 dA) = 0: an eigenvalue mu of (i w I - A)^-1 dA on the unit
circle, and then w d = arg(mu) (mod 2 pi).  The margin is the least such d over w; the closed
loop's own matrix, not the open loop and a gain matrix, because the feedback linearization's gain
is the whole state's (the inertia and the Coriolis terms), which A_cl - A holds exactly.  The
maneuver extends the arm (10 to 12 m), which raises the inertia the law multiplies its rate
feedback by, so the margin falls along the run: the prediction is the least over linear models
every PREDICTION_DT s of the nominal run, the arm's state frozen at each.

The verdict of a run: `unstable` if it failed (the integrator stops when a coordinate leaves its
range, as a growing oscillation's length does) or its `stable` metric is 0 (the slew torque grew
more than twofold over its last 10 s), `stable` if it completed with `stable` 1, else `unknown`
(a timeout, an error).
"""

import argparse
import math
import pathlib
import time
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

import flexsim  # noqa: E402
from flexsim import _core  # noqa: E402
from flexsim.sweep_metrics import Metric  # noqa: E402
from flexsim.sweeps import run_case  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
SWEEP = ROOT / "examples" / "sweeps" / "fig8_robustness.yaml"
PAYLOAD = "units[0].payload.mass"
BISECTION_T_END = 40.0   # s: the arm is extended from about 25 s on, where the margin is least
PREDICTION_DT = 5.0      # s between the frozen linear models of the prediction
QUICK = {"samples": 1, "delays": [0, 0.002], "sample_period": 0.001, "t_end": 20, "tol": 0.125}
FULL_TOL = 0.01          # the bisection's bracket, relative to the prediction


def load_study(quick=False):
    """The sweep file as a dict (the scene files' reader), its scene path absolute; --quick: one
    sample, no delay and one beyond the margin, a coarser sampling and a shorter run."""
    d, _ = _core.load_yaml(SWEEP.read_text(), str(SWEEP))
    d["scene"] = str((SWEEP.parent / d["scene"]).resolve())
    if quick:
        d["monte_carlo"]["samples"] = QUICK["samples"]
        d["grid"]["control.delay"] = QUICK["delays"]
        d["overrides"]["simulation.t_end"] = QUICK["t_end"]
        d["overrides"]["control.sample_period"] = QUICK["sample_period"]
    return d


def verdict(status, stable):
    """The run's verdict from its sweep status and its `stable` metric (module docstring)."""
    if status == "failed" or (status == "ok" and stable == 0):
        return "unstable"
    return "stable" if status == "ok" and stable == 1 else "unknown"


def nominal_scene(study):
    """The plant at its nominal values with the continuous loop over BISECTION_T_END: the study's
    overrides without the sampling and the noise (and without control.model, which the nominal
    plant matches)."""
    scene = flexsim.Scene.load(study["scene"]).replace(study["overrides"])
    return scene.replace({"control.sample_period": None, "control.noise": None, "control.model": None,
                          "simulation.t_end": BISECTION_T_END})


def delay_margin(A, dA, w_min=1e-3, w_max=1e4, n=2000):
    """(d, w): the least delay d at which x' = A x + dA x(t - d) has the root i w (module
    docstring); (0, 0) if the loop without delay is not stable."""
    if np.linalg.eigvals(A + dA).real.max() >= 0:
        return 0.0, 0.0
    eye = np.eye(len(A))

    def mus(w):
        return np.linalg.eigvals(np.linalg.solve(1j * w * eye - A, dA))

    def radius(w, k):   # the k-th largest |mu|: continuous in w, where eigenvalues cross too
        return np.sort(np.abs(mus(w)))[::-1][k] - 1

    ws = np.geomspace(w_min, w_max, n)
    r = np.array([np.sort(np.abs(mus(w)))[::-1] for w in ws]) - 1
    best = (math.inf, 0.0)
    for k in range(r.shape[1]):
        for i in np.nonzero(np.sign(r[:-1, k]) != np.sign(r[1:, k]))[0]:
            w = brentq(radius, ws[i], ws[i + 1], args=(k,), xtol=1e-12, rtol=1e-14)
            m = mus(w)
            mu = m[np.argmin(np.abs(np.abs(m) - 1))]
            best = min(best, (np.mod(np.angle(mu), 2 * np.pi) / w, w))
    return best


def predicted_margin(scene, dt=PREDICTION_DT):
    """(d, w, t): the least delay margin of the linear models about the scene's run's states at
    t = 0, dt, ..., t_end, the frequency of its crossing and the time of that model."""
    sim = flexsim.Simulation(scene, geometry=False)
    best = (math.inf, 0.0, 0.0)
    for t in np.arange(0, sim.t_end + dt / 2, dt):
        sim.advance(t)
        at = dict(t=sim.t, q=sim.q, qd=sim.qd)
        A = flexsim.linearize(scene, **at).A
        d, w = delay_margin(A, flexsim.linearize(scene, closed_loop=True, **at).A - A)
        best = min(best, (d, w, sim.t))
    return best


def run_verdict(scene, delay, stable_spec):
    """The verdict of the scene's run with control.delay = delay (the sweep's task, run_case)."""
    case = scene.replace({"control.delay": delay})
    out = run_case(case.text, "bisection", {}, {"stable": Metric.parse(stable_spec)})
    return verdict(out["status"], out["metrics"]["stable"])


def found_margin(scene, guess, stable_spec, tol):
    """(lo, hi): the bracket of the least unstable delay by bisection on runs, from [0, 2 guess],
    to hi - lo <= tol guess; None if 2 guess is not unstable."""
    lo, hi = 0.0, 2 * guess
    if run_verdict(scene, hi, stable_spec) != "unstable":
        return None
    while hi - lo > tol * guess:
        mid = (lo + hi) / 2
        if run_verdict(scene, mid, stable_spec) == "unstable":
            hi = mid
        else:
            lo = mid
    return lo, hi


def table(df, study):
    """The sweep's rows with the payload mismatch (plant - controller's model) and the verdict."""
    model = study["overrides"]["control.model"][PAYLOAD]
    df = df.copy()
    df["payload_mismatch"] = df[PAYLOAD] - model
    df["verdict"] = [verdict(s, v) for s, v in zip(df["status"], df["stable"])]
    return df


COLOURS = {"stable": "C2", "unstable": "C3", "unknown": "0.5"}


def plot(df, out, margin):
    delay_ms = df["control.delay"] * 1e3
    fig, ax = plt.subplots(figsize=(6, 4))
    for v, c in COLOURS.items():
        k = df["verdict"] == v
        if k.any():
            ax.scatter(delay_ms[k], df["payload_mismatch"][k], c=c, marker="o" if v == "stable" else "x",
                       label=f"{v} ({k.sum()})")
    ax.axvline(margin * 1e3, ls="--", c="k", lw=0.8, label=f"continuous loop's margin {margin * 1e3:.3g} ms")
    ax.set_xlabel("control.delay (ms)")
    ax.set_ylabel("payload: plant - controller's model (kg)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "verdict.png", dpi=110)
    plt.close(fig)

    for name, column, scale, label in (("peak_tip", "peak_tip", 1e3, "peak |tip deflection| (mm)"),
                                       ("settling", "settling_alpha", 1, "slew settling time, 2 % (s)")):
        fig, ax = plt.subplots(figsize=(6, 4))
        for i, (d, g) in enumerate(df.groupby("control.delay")):
            ok = g[np.isfinite(g[column])]
            ax.scatter(ok["payload_mismatch"], ok[column] * scale, c=f"C{i}",
                       label=f"delay {d * 1e3:g} ms ({len(ok)} of {len(g)} with a value)")
        ax.set_xlabel("payload: plant - controller's model (kg)")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / f"{name}.png", dpi=110)
        plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/robustness")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:8786")
    ap.add_argument("--quick", action="store_true", help="a few short cases (the tests)")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    study = load_study(a.quick)
    # Fig. 8's control_bandwidth warning in every run (docs/control.md); a case's are in its row
    warnings.simplefilter("ignore", flexsim.FlexsimWarning)

    started = time.perf_counter()
    df = table(flexsim.sweep(study, out=str(out / "sweep"), workers=a.workers, scheduler=a.scheduler), study)
    df.to_csv(out / "robustness.csv", index=False)
    print(f"{len(df)} cases in {time.perf_counter() - started:.1f} s")
    for d, g in df.groupby("control.delay"):
        counts = g["verdict"].value_counts()
        print(f"delay {d * 1e3:g} ms: " + ", ".join(f"{counts.get(v, 0)} {v}" for v in COLOURS))

    scene = nominal_scene(study)
    predicted, w, t = predicted_margin(scene)
    print(f"predicted delay margin: {predicted * 1e3:.4f} ms (crossing at {w:.1f} rad/s, "
          f"the linear model at t = {t:g} s)")
    bracket = found_margin(scene, predicted, study["metrics"]["stable"], QUICK["tol"] if a.quick else FULL_TOL)
    plot(df, out, predicted)
    if bracket is None:
        print(f"found delay margin: none (the run at {2 * predicted * 1e3:.4f} ms is not unstable)")
        return 1
    found = sum(bracket) / 2
    print(f"found delay margin: {found * 1e3:.4f} ms (stable at {bracket[0] * 1e3:.4f}, unstable at "
          f"{bracket[1] * 1e3:.4f} ms)")
    print(f"found / predicted: {found / predicted:.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
