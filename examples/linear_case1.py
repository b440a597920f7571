"""The linear model of case 1 and its Bode plot, from the joint torque to the tip deflection.

    PYTHONPATH=build/python /usr/bin/python3 examples/linear_case1.py [--out DIR]

Case 1 with alpha_1 actuated (the torque is the input), linearized about its initial state
(flexsim.linearize: A, B, C, D and the names); its natural frequencies against `flexsim modes`'
and the Bode plot of tip_defl_1 / tau.  Writes DIR/linear_case1.png and
DIR/linear_case1.npz.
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
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    scene = flexsim.Scene.load(ROOT / "scenes" / "case1.yaml").replace({"units[0].alpha.mode": "actuated"})
    lm = flexsim.linearize(scene)
    print(lm)
    print("states: ", ", ".join(lm.states))
    print("inputs: ", ", ".join(lm.inputs))
    print("natural frequencies (rad/s):", ", ".join(f"{w:.6g}" for w in lm.frequencies()))
    for w, dominant in flexsim.modes(scene):
        print(f"  {w:12.6g} rad/s  " + ", ".join(f"{c} ({s:.2f})" for c, s in dominant))
    lm.save(out / "linear_case1.npz")

    A, B, C, D = lm.ss(outputs=["tip_defl_1"], inputs=["alpha_1"])
    w = np.logspace(-3, 2.5, 2000)
    # H(jw) = C (jw I - A)^-1 B + D, evaluated on the state-space form itself: scipy.signal.bode
    # would go through a transfer-function polynomial, badly conditioned for modes at 1e-3 and
    # 30 rad/s together.  scipy.signal.lsim checks the same model in the time domain
    # (tests/python/test_linearize.py).
    n = A.shape[0]
    H = np.array([(C @ np.linalg.solve(1j * wk * np.eye(n) - A, B) + D)[0, 0] for wk in w])
    mag, phase = 20 * np.log10(np.abs(H)), np.degrees(np.unwrap(np.angle(H)))
    fig, axs = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    axs[0].semilogx(w, mag)
    axs[0].set_ylabel("|tip_defl_1 / tau| (dB, m/(N m))")
    axs[1].semilogx(w, phase)
    axs[1].set_ylabel("phase (deg)")
    axs[1].set_xlabel("omega (rad/s)")
    for ax in axs:
        for f in lm.frequencies():
            ax.axvline(f, c="k", lw=0.5, ls=":")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("case 1, alpha_1 actuated: joint torque to tip deflection")
    fig.tight_layout()
    fig.savefig(out / "linear_case1.png", dpi=120)
    print("->", out / "linear_case1.png")


if __name__ == "__main__":
    main()
