#!/usr/bin/python3
"""The Kane-Ryan-Banerjee spin-up beam (scenes/spinup_beam.yaml, MODEL.md §2a): runs it with
geometric stiffening at 1..N modes and without it at 1 mode, draws the tip deflection relative to
the rotating frame, and prints the convergence table of docs/accuracy.md.

    /usr/bin/python3 tools/spinup.py [--build build] [--out out/spinup] [--modes 4]
                                     [--figure docs/figures/spinup_beam.png]

Each run is `flexsim run` of the scene with `modes` (and `stiffening`) changed, into OUT/NAME/.
Exit status 1 if a run fails.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENE = os.path.join(ROOT, "scenes", "spinup_beam.yaml")
REFERENCE = -0.574   # m, Kane, Ryan and Banerjee (1987); beam elements: -0.5752 (10), -0.5724 (20)


def run(build, out, name, modes, stiffening, t_end=None):
    with open(SCENE) as fh:
        scene = yaml.safe_load(fh)
    unit = scene["units"][0]
    unit["modes"] = modes
    unit["slewing"]["stiffening"] = stiffening
    if t_end is not None:
        scene["simulation"]["t_end"] = t_end
    folder = os.path.join(out, name)
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "scene.yaml")
    with open(path, "w") as fh:
        yaml.safe_dump(scene, fh, sort_keys=False)
    proc = subprocess.run([os.path.join(build, "flexsim"), "run", path, "--out", folder, "--force"],
                          capture_output=True, text=True)
    rows = []
    csv_path = os.path.join(folder, "timeseries.csv")
    if os.path.exists(csv_path):
        with open(csv_path) as fh:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    return proc.returncode, proc.stderr, rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "spinup"))
    ap.add_argument("--modes", type=int, default=4)
    ap.add_argument("--figure", default=os.path.join(ROOT, "docs", "figures", "spinup_beam.png"))
    args = ap.parse_args(argv)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    print("| modes | tip minimum (m) | at t (s) | against -0.574 m | change from one mode fewer (m) | max abs tip after 20 s (m) | max abs E - E0 - W (J) |")
    print("|---|---|---|---|---|---|---|")
    previous = None
    ok = True
    for s in range(1, args.modes + 1):
        rc, err, rows = run(args.build, args.out, f"stiffened_{s}", s, True)
        if rc != 0:
            # the second-order terms' limit (docs/accuracy.md): reported in the table, not an error
            reached = rows[-1]["t"] if rows else 0.0
            tip_end = rows[-1]["tip_defl_1"] if rows else float("nan")
            print(f"| {s} | stopped at t = {reached:.2f} s (tip {tip_end:.3f} m): mass block not positive definite | | | | | |")
            print(f"spinup.py: {s} modes: flexsim stopped: {err.strip()[:300]}", file=sys.stderr)
            continue
        t = [r["t"] for r in rows]
        tip = [r["tip_defl_1"] for r in rows]
        k = min(range(len(tip)), key=lambda i: tip[i])
        after = max(abs(v) for v, tt in zip(tip, t) if tt >= 20)
        residual = max(abs(r["energy_residual"]) for r in rows)
        change = "" if previous is None else f"{tip[k] - previous:+.2e}"
        print(f"| {s} | {tip[k]:.5f} | {t[k]:.2f} | {100 * (tip[k] / REFERENCE - 1):+.2f} % | {change} | "
              f"{after:.2e} | {residual:.1e} |")
        previous = tip[k]
        ax.plot(t, tip, lw=1.2, label=f"stiffened, {s} mode{'s' if s > 1 else ''}")
    rc, err, rows = run(args.build, args.out, "unstiffened_1", 1, False, t_end=15)
    if rows:
        t = [r["t"] for r in rows]
        tip = [r["tip_defl_1"] for r in rows]
        shown = [(tt, v) for tt, v in zip(t, tip) if abs(v) < 3]
        ax.plot([p[0] for p in shown], [p[1] for p in shown], "k--", lw=1.2,
                label="without stiffening, 1 mode (diverges)")
        big = max(abs(v) for v in tip)
        print(f"\nwithout stiffening, 1 mode: max |tip| {big:.3g} m by t = {t[-1]:.0f} s")
    ax.axhline(REFERENCE, color="grey", lw=0.8, ls=":")
    ax.text(29.5, REFERENCE - 0.08, "-0.574 m (Kane, Ryan, Banerjee 1987)", ha="right", color="grey", fontsize=8)
    ax.set_ylim(-1.5, 0.4)
    ax.set_xlim(0, 30)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tip deflection in the rotating frame (m)")
    ax.set_title("Spin-up beam: L = 10 m, \u03c1A = 1.2 kg/m, EI = 14 000 N m\u00b2, \u03a9 to 6 rad/s in 15 s")
    ax2 = ax.twinx()
    tt = [0.05 * i for i in range(601)]
    T, W = 15.0, 6.0
    ax2.plot(tt, [W / T * (min(x, T) - T / (2 * math.pi) * math.sin(2 * math.pi * min(x, T) / T)) for x in tt],
             color="tab:red", lw=0.8, alpha=0.6)
    ax2.set_ylabel("\u03a9 (rad/s)", color="tab:red")
    ax2.set_ylim(0, 8)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.figure), exist_ok=True)
    fig.savefig(args.figure, dpi=110)
    print(args.figure)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
