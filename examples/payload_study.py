"""Payload-mass study: case 1's peak tip deflection against the payload mass.

    PYTHONPATH=build/python /usr/bin/python3 examples/payload_study.py [--out DIR] [--t-end T]

One scene, many validated copies (Scene.replace), one run each; writes DIR/payload_study.png and
prints the table.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flexsim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/examples")
    ap.add_argument("--t-end", type=float, default=60.0)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    case1 = flexsim.Scene.load(ROOT / "scenes" / "case1.yaml")
    masses = [50, 100, 200, 400, 800, 1600]
    peaks = []
    for m in masses:
        scene = case1.replace({"units[0].payload.mass": m, "simulation.output_dt": 0.1})
        res = flexsim.Simulation(scene).run(t_end=a.t_end)
        peaks.append(np.abs(res["tip_defl_1"]).max())
        print(f"payload {m:6.0f} kg: peak |tip_defl_1| = {peaks[-1] * 1e3:8.3f} mm over {a.t_end:g} s")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(masses, np.array(peaks) * 1e3, "o-")
    ax.set_xscale("log")
    ax.set_xlabel("payload mass (kg)")
    ax.set_ylabel("peak |tip deflection| (mm)")
    ax.set_title(f"case 1, first {a.t_end:g} s")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "payload_study.png", dpi=120)
    print("->", out / "payload_study.png")


if __name__ == "__main__":
    main()
