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
__all__ = ["Scene", "Simulation", "Result", "LinearModel", "linearize", "modes", "SceneError", "SolverError",
           "FolderError", "FlexsimError", "FlexsimWarning", "sweep", "SweepError", "__version__"]


def modes(scene):
    """Natural modes about the scene's initial state, as ``flexsim modes`` prints them: a list of
    ``(omega_rad_s, [(coordinate, share), ...])``, ascending in omega."""
    sim = scene if isinstance(scene, Simulation) else Simulation(scene)
    return sim._core.modes()
