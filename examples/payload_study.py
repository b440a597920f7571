"""Payload-mass study: case 1's peak tip deflection against the payload mass.

    PYTHONPATH=build/python /usr/bin/python3 examples/payload_study.py [--out DIR] [--t-end T]

One scene, many validated copies (Scene.replace), one run each; writes DIR/payload_study.png and
prints the table.

Why the curve is not monotonic.  Nothing drives the unit but the platform's free vibration (1 m at
its end, its first bending mode at omega_p = 1.15 rad/s).  The payload sets the frequency omega_u
of the unit's lowest flexible mode (its joint and link bending: 0.84 rad/s at 50 kg, 0.55 at
400 kg, 0.40 at 1600 kg; flexsim.modes at the initial state), and in a band of payloads around
170 kg (omega_p / omega_u near 1.7) the unit takes up the platform's vibration: its joint swings
far beyond the rest of the curve while the platform's vibration dies down, then the energy goes
back (a slow exchange, about 140 s to and fro at 150 kg).  Measured with ``--t-end 300``: at 170 kg
the platform's end amplitude falls from 1 m to 0.20 m and the joint deflection beta reaches
112 deg (peak tip deflection 813 mm); at 100 kg and below and at 250 kg and above the platform
keeps 0.99-1 m and beta stays below 31 deg (tip 92-223 mm).  The linear frequencies at the initial
state are in no whole-number ratio there: the exchange is a nonlinear one of large swings (the
spin and slope checks warn in it).  So the 434 mm at 200 kg against 101 mm at 400 kg over the
default 60 s is that band's flank, and in 60 s the exchange has not reached its height (643 mm at
170 kg): the columns "platform down to" and "omega_p / omega_u" show which payloads are in the band.
"""

import argparse
import pathlib
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flexsim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
MASSES = [50, 100, 150, 170, 200, 250, 400, 800, 1600]   # kg: the band around 170 kg and either side


def study(case1, m, t_end):
    """One payload: the run's peaks and how far the platform's vibration fell (its end amplitude,
    the largest |platform_defl_base| in each 10 s, at its smallest), and the two frequencies."""
    scene = case1.replace({"units[0].payload.mass": m, "simulation.output_dt": 0.1})
    omegas = [w for w, _ in flexsim.modes(scene)]   # ascending: libration, the unit's, the platform's, ...
    with warnings.catch_warnings():   # the spin and slope checks warn in the band (counted below)
        warnings.simplefilter("ignore", flexsim.FlexsimWarning)
        res = flexsim.Simulation(scene, geometry=False).run(t_end=t_end)
    base = np.abs(res["platform_defl_base"])
    windows = [base[(res.t >= a) & (res.t < a + 10)].max() for a in np.arange(0, t_end, 10)]
    return dict(tip=np.abs(res["tip_defl_1"]).max(), beta=np.abs(res["beta_deg_1"]).max(), platform=min(windows),
                omega_u=omegas[1], omega_p=omegas[2], warnings=len(res.meta["warnings"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/examples")
    ap.add_argument("--t-end", type=float, default=60.0)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    case1 = flexsim.Scene.load(ROOT / "scenes" / "case1.yaml")
    rows = []
    print(f"over {a.t_end:g} s: payload, peak |tip_defl_1|, peak |beta_deg_1|, the platform's end amplitude at its"
          " smallest (from 1 m), omega_u (the unit's lowest flexible mode), omega_p / omega_u")
    for m in MASSES:
        r = study(case1, m, a.t_end)
        rows.append(r)
        print(f"payload {m:6.0f} kg: peak |tip_defl_1| = {r['tip'] * 1e3:8.3f} mm, beta {r['beta']:6.1f} deg, "
              f"platform down to {r['platform']:.2f} m, omega_u {r['omega_u']:.3f} rad/s, "
              f"omega_p / omega_u {r['omega_p'] / r['omega_u']:.3f}, {r['warnings']} warnings")

    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    ax.plot(MASSES, [r["tip"] * 1e3 for r in rows], "o-")
    ax.set_ylabel("peak |tip deflection| (mm)")
    ax.set_title(f"case 1, first {a.t_end:g} s: the unit takes up the platform's vibration near 170 kg", fontsize=9)
    bx.plot(MASSES, [r["platform"] for r in rows], "s-", color="C1")
    bx.set_ylabel("platform end amplitude,\nat its smallest (m)")
    bx.set_xlabel("payload mass (kg)")
    for x in (ax, bx):
        x.set_xscale("log")
        x.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "payload_study.png", dpi=120)
    print("->", out / "payload_study.png")


if __name__ == "__main__":
    main()
