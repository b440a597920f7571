"""flexsim: planar dynamics of orbiting flexible space manipulators, from Python.

The C++ core does the work; this package is its Python face (docs/python.md)::

    import flexsim
    scene = flexsim.Scene.load("scenes/case1.yaml")
    sim = flexsim.Simulation(scene)
    res = sim.run(t_end=200)
    res.t, res["tip_defl_1"]
"""

import sys

try:
    import numpy  # noqa: F401  (the package and its binding need it)
except ImportError:
    _message = (f"flexsim needs numpy, which this Python ({sys.executable}) does not have: use Debian's "
                "/usr/bin/python3 (numpy from python3-numpy, make deps) or a venv made from it with --system-site-packages")
    if hasattr(sys, "ps1"):   # an interactive session: an ImportError, which leaves the session running
        raise ImportError(_message) from None
    raise SystemExit(_message)   # a script or python -c: this one line on stderr, not a traceback

from .errors import FlexsimError, FlexsimWarning, FolderError, SceneError, SolverError  # noqa: F401  (first: _core uses them)
from . import _core
from .scene import Scene  # noqa: F401
from .simulation import Result, Simulation  # noqa: F401
from .linear import LinearModel, linearize  # noqa: F401
from .sweeps import SweepError, sweep  # noqa: F401
from . import animate  # noqa: F401  (flexsim.animate.animate: a run folder as a GIF or MP4)

__version__ = _core.__version__
__all__ = ["Scene", "Simulation", "Result", "LinearModel", "linearize", "modes", "Modes", "SceneError", "SolverError",
           "FolderError", "FlexsimError", "FlexsimWarning", "sweep", "SweepError", "__version__"]


class Modes(list):
    """The oscillatory modes about a scene's initial state, ``(omega_rad_s, [(coordinate, share), ...])``
    ascending in omega (what ``flexsim.modes`` always gave), with the whole of ``flexsim modes``:
    ``report``, the dict of ``flexsim modes --json`` (every root: pairs, real and zero roots by
    ascending |lambda|, each with its kind, Re lambda, |lambda|, damping ratio, growth and dominant
    coordinates; the equilibrium residual and whether the state is one)."""

    def __init__(self, pairs, report):
        super().__init__(pairs)
        self.report = report

    @property
    def roots(self):
        """Every root, as ``report["modes"]``: dicts with root ('pair', 'real', 'zero'), omega_rad_s,
        frequency_hz, period_s, real_part_1_s, magnitude_rad_s, damping_ratio, unstable, label, dominant."""
        return self.report["modes"]

    @property
    def growing(self):
        """The roots with Re lambda above the zero bound (``unstable``: GROWING in the table)."""
        return [r for r in self.roots if r["unstable"]]

    @property
    def equilibrium(self):
        """Whether the initial state is an equilibrium (residual <= 1e-6, modes.hpp's kEquilibrium)."""
        return self.report["equilibrium"]

    @property
    def residual(self):
        """The acceleration residual rho of the initial state (modes.hpp: ModeReport)."""
        return self.report["equilibrium_residual"]


def modes(scene):
    """Natural modes about the initial state of a Scene or Simulation (planar or spatial), as
    ``flexsim modes`` gives them: a :class:`Modes`, the list of ``(omega_rad_s, [(coordinate,
    share), ...])`` of the pairs ascending in omega, its ``report`` that of ``flexsim modes --json``."""
    sim = scene if isinstance(scene, Simulation) else Simulation(scene)
    return Modes(sim._core.modes(), sim._core.mode_report())
