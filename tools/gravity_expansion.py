#!/usr/bin/python3
"""How far the gravity-gradient expansion is from the exact inverse-square field (MODEL.md §3).

An independent computation, in NumPy, along a run's states: the geometry of every material point
from the coordinates (MODEL.md §1-2: the platform's free-free and the units' clamped-free mode
shapes, the chain of frames), checked against the run's end-effector columns x_e, y_e; then per
body, expanded about its frame origin D_i as the model does, the part of the exact potential
-mu/|D_i + rho| that the second-order expansion leaves out:

    1/|D + rho| = (1/|D|) sum_n P_n(x) t^n,  t = |rho|/|D|,  x = -D.rho / (|D| |rho|),

so the remainder is (mu/|D|) sum_{n>=3} P_n(x) t^n (n = 3..8, t <= 1e-5: the series is exact in
double precision, with no cancellation against the 7e12 J of the point-mass term), integrated by
Gauss-Legendre quadrature over each segment, with the point masses (joints, base, payloads).
The expansion's own part, the second-order (tidal) term, is integrated the same way.  The
generalized forces of both on every coordinate but the orbit's (r, theta) are central differences.

Prints, per scene, the largest over the run of
  |dV| / |V_2|                 the left-out potential against the tidal potential,
  max_c |dQ_c| / max_c |Q2_c|  the left-out generalized force against the largest tidal force,
  per coordinate max |dQ_c| / max |Q2_c|.
Usage: PYTHONPATH=build/python /usr/bin/python3 tools/gravity_expansion.py [--t-end 200] [--dt 2] SCENE...
"""
import argparse
import math
import sys

import numpy as np

import flexsim

FF = [4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464]
CF = [1.8751040687119611, 4.694091132974175, 7.854757438237613, 10.995540734875467]
GAUSS = np.polynomial.legendre.leggauss(24)


def free_free(k, xi):
    lam = FF[k]
    sig = (math.cosh(lam) - math.cos(lam)) / (math.sinh(lam) - math.sin(lam))
    f = lambda z: np.cosh(lam * z) + np.cos(lam * z) - sig * (np.sinh(lam * z) + np.sin(lam * z))
    df = lambda z: lam * (np.sinh(lam * z) - np.sin(lam * z) - sig * (np.cosh(lam * z) + np.cos(lam * z)))
    return f(xi) / f(1.0), df(xi) / f(1.0)


def clamped_free(k, xi):
    lam = CF[k]
    sig = (math.cosh(lam) + math.cos(lam)) / (math.sinh(lam) + math.sin(lam))
    f = lambda z: np.cosh(lam * z) - np.cos(lam * z) - sig * (np.sinh(lam * z) - np.sin(lam * z))
    df = lambda z: lam * (np.sinh(lam * z) + np.sin(lam * z) - sig * (np.cosh(lam * z) - np.cos(lam * z)))
    return f(xi) / f(1.0), df(xi) / f(1.0)


def rot(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def segment(a, b, rho):
    """Gauss nodes and weights (mass) on [a, b]."""
    x, w = GAUSS
    return 0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * w * rho


def bodies(d, q):
    """Per body: (D, points rho relative to D in the inertial frame, masses), and the end effector."""
    out = []
    r, th = q["r"], q["theta"]
    D = r * np.array([math.cos(th), math.sin(th)])
    p = d["platform"]
    L, m, psi = p["length"], p["mass"], q["pitch"]
    n_p = p.get("modes", 0)

    def v_p(x):
        v, dv = np.zeros_like(x), np.zeros_like(x)
        for k in range(n_p):
            f, df = free_free(k, x / L + 0.5)
            v += f * q["platform_delta_%d" % (k + 1)]
            dv += df / L * q["platform_delta_%d" % (k + 1)]
        return v, dv

    x, w = segment(-L / 2, L / 2, m / L)
    v, _ = v_p(x)
    T = rot(psi)
    out.append((D, (T @ np.vstack([x, v])).T, w))
    D1, T1 = D, T
    parent = ("platform", psi, v_p)
    s = q.get("s", 0.0)
    base_mass = d.get("base", {}).get("mass", 0)
    for k, u in enumerate(d["units"]):
        num = k + 1
        ppsi, pv = parent[1], parent[2]
        a = s if k == 0 else parent[3]
        dx = 0.0 if k == 0 else q.get("d_x_%d" % num, 0.0)
        vpa, dvpa = pv(np.array([a]))
        Tp = rot(ppsi)
        Dk = parent_D + Tp @ np.array([a + dx, vpa[0] + q.get("d_y_%d" % num, 0.0)]) if k else \
            D1 + T1 @ np.array([a, vpa[0] + q.get("d_y_%d" % num, 0.0)])
        alpha = q["alpha_%d" % num]
        psik = q["psi_%d" % num] if ("psi_%d" % num) in q else ppsi + dvpa[0] + alpha
        sl = u["slewing"]
        dep = u.get("deployable")
        l = q["length_%d" % num] if dep else sl["length"]
        nm = u.get("modes", 0)

        def v_u(x, l=l, nm=nm, num=num):
            v, dv = np.zeros_like(x), np.zeros_like(x)
            for j in range(nm):
                f, df = clamped_free(j, x / l)
                v += f * q["delta_%d_%d" % (num, j + 1)]
                dv += df / l * q["delta_%d_%d" % (num, j + 1)]
            return v, dv

        xs, ws = segment(0, sl["length"], sl["mass"] / sl["length"])
        pts = [xs]
        mass = [ws]
        if dep:
            xd, wd = segment(l - dep["length"], l, dep["mass"] / dep["length"])
            pts.append(xd)
            mass.append(wd)
        pts.append(np.array([0.0]))   # the joint mass (and the base on unit 1)
        mass.append(np.array([u["joint"].get("mass", 0) + (base_mass if k == 0 else 0)]))
        pay = u.get("payload", {}).get("mass", 0)
        pts.append(np.array([l]))
        mass.append(np.array([pay]))
        x = np.concatenate(pts)
        v, _ = v_u(x)
        Tk = rot(psik)
        out.append((Dk, (Tk @ np.vstack([x, v])).T, np.concatenate(mass)))
        vt, _ = v_u(np.array([l]))
        tip = Dk + Tk @ np.array([l, vt[0]])
        parent = ("unit", psik, v_u, l)
        parent_D = Dk
    ee = T1.T @ (tip - D1) if d["units"] else None
    return out, ee


def legendre(n_max, x):
    P = [np.ones_like(x), x]
    for n in range(1, n_max):
        P.append(((2 * n + 1) * x * P[n] - n * P[n - 1]) / (n + 1))
    return P


def potentials(blist, mu):
    """(left-out remainder, second-order tidal term), summed over the bodies (J)."""
    rem = tid = 0.0
    for D, rho, w in blist:
        R = math.hypot(*D)
        t = np.hypot(rho[:, 0], rho[:, 1]) / R
        with np.errstate(invalid="ignore", divide="ignore"):
            x = np.where(t > 0, -(rho @ D) / (np.hypot(rho[:, 0], rho[:, 1]) * R), 0.0)
        P = legendre(8, x)
        rem += -mu / R * np.sum(w * sum(P[n] * t ** n for n in range(3, 9)))
        tid += -mu / R * np.sum(w * P[2] * t ** 2)
    return rem, tid


def study(path, t_end, dt, mu=3.986004418e14):
    """The figures of one scene along its run: a dict (see the module's docstring)."""
    scene = flexsim.Scene.load(path)
    d = scene.to_dict()
    sim = flexsim.Simulation(scene, t_end=t_end)
    names = sim.coordinates
    coords = [c for c in names if c not in ("r", "theta") and not c.startswith("d_")]
    out = {"name": d["name"], "ee": 0.0, "dV": 0.0, "dQ": 0.0, "per": {c: [0.0, 0.0] for c in coords}}
    t = 0.0
    while True:
        sim.advance(t)
        q = dict(zip(names, sim.q))
        blist, ee = bodies(d, q)
        res = sim.result()
        row = dict(zip(res.columns, res.rows[-1]))
        if row["t"] == sim.t:   # at an output time: the run's own end effector
            out["ee"] = max(out["ee"], abs(ee[0] - row["x_e"]), abs(ee[1] - row["y_e"]))
        rem, tid = potentials(blist, mu)
        out["dV"] = max(out["dV"], abs(rem / tid))
        dq, q2 = [], []
        for c in coords:
            h = 1e-6 if c.startswith(("pitch", "alpha", "psi")) else 1e-4
            qp, qm = dict(q), dict(q)
            qp[c] += h
            qm[c] -= h
            rp, tp = potentials(bodies(d, qp)[0], mu)
            rm, tm = potentials(bodies(d, qm)[0], mu)
            dq.append(-(rp - rm) / (2 * h))
            q2.append(-(tp - tm) / (2 * h))
            per = out["per"][c]
            per[0] = max(per[0], abs(dq[-1]))
            per[1] = max(per[1], abs(q2[-1]))
        out["dQ"] = max(out["dQ"], max(abs(x) for x in dq) / max(abs(x) for x in q2))
        if t >= t_end:
            return out
        t = min(t_end, t + dt)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--t-end", type=float, default=200)
    ap.add_argument("--dt", type=float, default=2)
    a = ap.parse_args()
    for path in a.scenes:
        r = study(path, a.t_end, a.dt)
        print("%s (0..%g s every %g s): end effector reconstructed to %.2g m; |dV|/|V_2| <= %.3g; "
              "max |dQ| / max |Q_2| <= %.3g" % (r["name"], a.t_end, a.dt, r["ee"], r["dV"], r["dQ"]))
        for c, (dq, q2) in r["per"].items():
            if q2 > 0:
                print("    %-18s max |dQ| %.3g, max |Q_2| %.3g, ratio %.3g" % (c, dq, q2, dq / q2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
