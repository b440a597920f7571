"""A user-written PD controller: a 10 degree slew of case 1's joint by a torque computed in Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/pd_controller.py [--out DIR]

Case 1 with a rigid joint, alpha_1 actuated and the platform undeflected at t = 0: every
h = 0.01 s the script reads the joint angle and rate (sim.q, sim.qd), computes
tau = Kp (alpha_d - alpha) - Kv alpha', holds it (sim.set_input) and integrates on
(sim.advance).  The gains are critically damped for the arm's inertia about the joint in the
rigid model (from sim.accel: 1 / (d alpha''/d tau)).  Writes DIR/pd_controller.png.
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
    ap.add_argument("--t-end", type=float, default=40.0)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    scene = flexsim.Scene.load(ROOT / "scenes" / "case1.yaml").replace(
        {"units[0].alpha.mode": "actuated", "units[0].joint.stiffness": "rigid", "platform.deflection.initial": [0.0],
         "simulation.output_dt": 0.01})
    # the gains from the rigid model (every mode left out), as the paper's controller is designed:
    # its inertia about the joint is 1 / (alpha'' per unit torque) at the initial state.  (The
    # flexible model's instantaneous response is that of the joint's neighbourhood only: the
    # link bends before the payload follows.)
    rigid = flexsim.Simulation(scene.replace({"units[0].modes": 0, "platform.modes": 0,
                                              "platform.deflection": None}))
    a1, _ = rigid.accel(0.0, rigid.q, rigid.qd, u=[1.0])
    a0, _ = rigid.accel(0.0, rigid.q, rigid.qd, u=[0.0])
    inertia = 1.0 / (a1[rigid.coordinates.index("alpha_1")] - a0[rigid.coordinates.index("alpha_1")])
    sim = flexsim.Simulation(scene, t_end=a.t_end)
    ia = sim.coordinates.index("alpha_1")
    omega = 0.5                                  # rad/s: settles (2 %) in 5.8 / omega = 12 s
    kp, kv = inertia * omega**2, 2 * inertia * omega
    alpha_d = sim.q[ia] + np.radians(10)
    h = 0.01   # s: the unit bends at 19.6 rad/s; a hold of 0.05 s lags it by 30 deg and destabilizes it
    times, torques = [], []
    while sim.t < a.t_end - 1e-9:
        tau = kp * (alpha_d - sim.q[ia]) - kv * sim.qd[ia]
        sim.set_input("alpha_1", tau)
        times.append(sim.t)
        torques.append(tau)
        sim.advance(sim.t + h)
    res = sim.result()
    err = np.degrees(alpha_d) - res["alpha_deg_1"][-1]
    print(f"inertia about the joint {inertia:.1f} kg m^2, Kp {kp:.1f} N m/rad, Kv {kv:.1f} N m s/rad")
    peak = np.abs(res["tip_defl_1"]).max()
    print(f"alpha error after {a.t_end:g} s: {err:.2e} deg; peak |tip_defl_1| {peak * 1e3:.3f} mm")

    fig, axs = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    axs[0].plot(res.t, res["alpha_deg_1"])
    axs[0].axhline(np.degrees(alpha_d), ls="--", c="k", lw=0.8)
    axs[0].set_ylabel("alpha_1 (deg)")
    axs[1].step(times, torques, where="post")
    axs[1].set_ylabel("torque (N m)")
    axs[2].plot(res.t, res["tip_defl_1"] * 1e3)
    axs[2].set_ylabel("tip deflection (mm)")
    axs[2].set_xlabel("t (s)")
    fig.suptitle("case 1, PD slew by a Python controller (set_input / advance)")
    fig.tight_layout()
    fig.savefig(out / "pd_controller.png", dpi=120)
    print("->", out / "pd_controller.png")


if __name__ == "__main__":
    main()
