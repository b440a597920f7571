"""Linear models about a state (runtime/analysis/flexsim/linearize.hpp does the work)."""

import json
import os

import numpy as np


class LinearModel:
    """``x' = f0 + A x + B u``, ``z = z0 + C x + D u`` about (t, x0).

    x: deviations of the free (integrated) coordinates and their rates from x0 (names in
    ``states``; in orbit the orbit's r and theta, and a spatial scene's z_1, are held on the
    reference circle); u: the generalized forces added on the actuated coordinates (``inputs``);
    z: the CSV's physical output columns (``outputs``: no t, orbits, r, theta or energy columns).  f0 is zero at an
    equilibrium.
    """

    def __init__(self, d):
        self.t = d["t"]
        self.A, self.B, self.C, self.D = d["A"], d["B"], d["C"], d["D"]
        self.x0, self.f0, self.z0 = d["x0"], d["f0"], d["z0"]
        self.states, self.inputs, self.outputs = list(d["states"]), list(d["inputs"]), list(d["outputs"])

    def eigenvalues(self):
        return np.linalg.eigvals(self.A)

    def frequencies(self):
        """Natural frequencies (rad/s, ascending): the positive imaginary parts of eig(A)."""
        ev = self.eigenvalues()
        return np.sort(ev.imag[ev.imag > 1e-8])

    def ss(self, outputs=None, inputs=None):
        """(A, B, C, D) restricted to some outputs and inputs (names), e.g. for scipy.signal.StateSpace."""
        zi = [self.outputs.index(o) for o in outputs] if outputs is not None else slice(None)
        ui = [self.inputs.index(u) for u in inputs] if inputs is not None else slice(None)
        return self.A, self.B[:, ui], self.C[zi, :], self.D[zi, :][:, ui]

    def to_scipy(self, outputs=None, inputs=None):
        """A scipy.signal.StateSpace of (A, B, C, D), restricted as :meth:`ss` (the deviations:
        f0 and z0 are not in it)."""
        from scipy import signal

        return signal.StateSpace(*self.ss(outputs, inputs))

    def save(self, path):
        """Writes PATH (.npz: A, B, C, D, x0, f0, z0, t and the names)."""
        np.savez(os.fspath(path), A=self.A, B=self.B, C=self.C, D=self.D, x0=self.x0, f0=self.f0, z0=self.z0,
                 t=self.t, states=np.array(self.states), inputs=np.array(self.inputs),
                 outputs=np.array(self.outputs))

    def __repr__(self):
        return (f"<flexsim.LinearModel at t={self.t}: {len(self.states)} states, {len(self.inputs)} inputs, "
                f"{len(self.outputs)} outputs>")


def linearize(scene_or_sim, t=None, q=None, qd=None, hold_orbit=True, closed_loop=False):
    """The linear model about the initial state of a Scene or Simulation (planar or spatial), or about (t, q, qd),
    all coordinates, with the specified ones on their profiles at t as the model holds them;
    what ``flexsim linearize`` writes.  A Simulation's current inputs are in f0.  closed_loop: the plant with
    the scene's controller acting (the feedback linearization, and control.vibration's LQR or rate
    feedback), what ``flexsim linearize --closed-loop`` writes (docs/control.md)."""
    from .simulation import Simulation

    sim = scene_or_sim if isinstance(scene_or_sim, Simulation) else Simulation(scene_or_sim)
    return LinearModel(sim._core.linearize(t, None if q is None else np.asarray(q, float),
                                           None if qd is None else np.asarray(qd, float), hold_orbit,
                                           closed_loop))
