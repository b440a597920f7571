"""Simulations: runs, stepping with the caller's inputs, forward dynamics.

The run loop, the output rows and run.json are the C++ simulation library's (flexsim/run.hpp),
the same code as ``flexsim run``; this file only shapes them for Python.
"""

import json
import os
import pathlib
import re
import warnings

import numpy as np

from . import _core
from .errors import FlexsimWarning, SolverError

#: the integrator names a scene or Simulation takes (the C++ table, integrator.hpp)
INTEGRATORS = tuple(_core.integrator_names())


def column_unit(column):
    """The unit of an output column: ``column_unit("tip_defl_1") == "m"``, ``"deg"``, ``"J"``,
    ... (docs/outputs.md); "" for a column it does not know.  The C++ rule (output_rows.hpp),
    which flexsim view's plots also use."""
    return _core.column_unit(column)


def fixed_step_method(integrator):
    """Whether the integrator of this name takes fixed steps of max_step, its setting instead of
    rtol, which it ignores (``"exp-adams"``; the C++ rule, integrator.hpp); False for an unknown name."""
    return _core.fixed_step_method(integrator)


class Result:
    """The output rows of a run: ``res.t``, ``res["tip_defl_1"]`` (float64 arrays), ``res.columns``,
    ``res.meta`` (what run.json holds), ``res.geometry`` (a frame a row, as geometry.bin),
    ``res.state`` (state.txt's text), ``res.to_pandas()``, ``res.save(dir)``, ``Result.load(dir)``;
    the unit of a column is ``column_unit(name)``."""

    def __init__(self, columns, rows, run_json, geometry_layout="", geometry=None, state=None):
        self.columns = list(columns)
        self.rows = rows                 # (rows, columns) float64
        #: (rows, points, 4) float32: every member's points (x0, y0, dx, dy in m) at each row,
        #: geometry.bin's frames (docs/outputs.md); None when the scene's output has no geometry
        self.geometry = geometry if geometry_layout else None
        self._geometry_layout = geometry_layout
        self._run_json = run_json
        self.meta = json.loads(run_json)
        #: state.txt's text: where the run is at its last row, to continue it
        #: (``Simulation.set_state(res)``, ``flexsim run SCENE --from DIR`` after ``save(DIR)``); None
        #: for a folder without one
        self.state = state
        self._index = {c: i for i, c in enumerate(self.columns)}

    @classmethod
    def load(cls, directory):
        """The run in a folder that ``flexsim run`` or :meth:`save` wrote: timeseries.csv's rows (as
        written, ``%.15g``), run.json, geometry.bin's frames (checked to be of the run beside them,
        as ``flexsim view`` does) and state.txt, when they are there."""
        d = pathlib.Path(directory)
        run_json = (d / "run.json").read_text()
        with open(d / "timeseries.csv") as f:
            columns = f.readline().strip().split(",")
        rows = np.loadtxt(d / "timeseries.csv", delimiter=",", skiprows=1, ndmin=2).reshape(-1, len(columns))
        layout, geometry = "", None
        if (d / "geometry.json").exists():
            _core.check_run_files(os.fspath(d))   # the one check that the geometry is of these rows
            head = (d / "geometry.json").read_text()
            layout = head   # the layout save() writes again: the header, whose frames and times it leaves out
            h = json.loads(head)
            values = 2 * h.get("dims", 2)   # x0, y0, dx, dy; a spatial run's (dims 3) with z0, dz
            geometry = np.fromfile(d / "geometry.bin", dtype="<f4").reshape(-1, h["points"], values)
        state = (d / "state.txt").read_text() if (d / "state.txt").exists() else None
        return cls(columns, rows, run_json, layout, geometry, state)

    def __getitem__(self, column):
        try:
            return self.rows[:, self._index[column]]
        except KeyError:
            raise KeyError(f"no column {column!r} (columns: {', '.join(self.columns)})") from None

    def __contains__(self, column):
        return column in self._index

    def __len__(self):
        return self.rows.shape[0]

    @property
    def t(self):
        return self["t"]

    def to_pandas(self):
        """A pandas DataFrame indexed by time (the index ``t``, s), one column per other output column."""
        import pandas as pd

        it = self._index["t"]
        others = [c for c in self.columns if c != "t"]
        return pd.DataFrame(np.delete(self.rows, it, axis=1), columns=others,
                            index=pd.Index(self.rows[:, it].copy(), name="t"))

    def save(self, directory, force=False):
        """Writes DIR/timeseries.csv, DIR/run.json, DIR/state.txt, and geometry.bin and
        geometry.json when there is geometry: the files ``flexsim run`` writes (the same C++
        writer), each appearing only when complete, so that ``flexsim view DIR`` draws the run and
        ``flexsim run SCENE --from DIR`` continues it.  A folder holding another run raises
        FolderError unless ``force=True``, which replaces it (the command line's folder rule)."""
        geometry = self.geometry if self.geometry is not None else np.zeros((0, 0, 4), np.float32)
        _core.write_run(os.fspath(directory), self.columns, self.rows, self._run_json, self._geometry_layout, geometry,
                        self.state or "", bool(force))

    def __repr__(self):
        return f"<flexsim.Result {self.meta['scene_name']!r}: {len(self)} rows, status {self.meta['status']}>"


class Simulation:
    """A scene made ready to integrate: the C++ run session of ``flexsim run``.

    ``integrator`` ({integrators}), ``rtol``, ``t_end`` and ``output_dt``
    override the scene's; ``state`` is ``"encke"`` (default) or ``"absolute"``, as
    ``flexsim run --state``; ``geometry=False`` computes and keeps no geometry frames (the
    scene's ``output.geometry_points: 0``: ``Result.geometry`` None).
    """

    def __init__(self, scene, integrator=None, rtol=None, state="encke", t_end=None, output_dt=None, geometry=True):
        self.scene = scene
        self._settings = dict(integrator=integrator, rtol=rtol, state=state, t_end=t_end, output_dt=output_dt,
                              geometry=geometry)
        self._core = _core.Simulation(scene._core, self._make_settings(**self._settings))
        coords = self._core.coordinates()
        self.coordinates = [name for name, _ in coords]   #: names of q, in order
        self.coordinate_modes = dict(coords)              #: name -> free | locked | ramps | actuated
        self.inputs = self._core.inputs()                 #: the actuated coordinates, set_input's names
        #: the specified coordinates (locked or on ramps), the order of accel()'s multipliers
        self.specified = [c for c, m in coords if m in ("locked", "ramps")]

    __doc__ = __doc__.format(integrators=" | ".join(INTEGRATORS))

    @staticmethod
    def _make_settings(integrator=None, rtol=None, state="encke", t_end=None, output_dt=None, geometry=True):
        # 0 and "" mean "the scene's" to _core: a caller's 0 is refused here, not taken for that
        for name, v in (("rtol", rtol), ("t_end", t_end), ("output_dt", output_dt)):
            if v is not None and not float(v) > 0:
                raise ValueError(f"{name} must be > 0")
        s = _core.Settings()
        s.integrator = integrator or ""
        s.rtol = 0.0 if rtol is None else float(rtol)
        s.t_end = 0.0 if t_end is None else float(t_end)
        s.output_dt = 0.0 if output_dt is None else float(output_dt)
        s.state = state
        s.geometry = bool(geometry)
        return s

    @property
    def solver(self):
        """The forward dynamics' solver: 'articulated' or 'multipliers' (run.json's, the one rule of
        which runs: a spatial scene's is always 'articulated'); read when asked, as run.json costs
        some 27 us to write."""
        return json.loads(self._core.run_json())["solver"]

    # ---- whole runs ---------------------------------------------------------------------------

    def run(self, t_end=None, output_dt=None):
        """A whole run from t = 0 (this simulation restarts, with the scene's inputs) to t_end;
        returns its Result.  t_end and output_dt default to the simulation's."""
        if t_end is not None or output_dt is not None:
            s = dict(self._settings)
            if t_end is not None:
                s["t_end"] = t_end
            if output_dt is not None:
                s["output_dt"] = output_dt
            self._core = _core.Simulation(self.scene._core, self._make_settings(**s))
        else:
            self._core.reset()
        self._advance(self._core.t_end, None, stacklevel=3)
        return self.result()

    # ---- stepping -----------------------------------------------------------------------------

    def reset(self):
        """Back to t = 0 and the initial state, the scene's inputs, no rows."""
        self._core.reset()

    @property
    def t(self):
        return self._core.t

    @property
    def t_end(self):
        return self._core.t_end

    @property
    def status(self):
        """running | completed | failed | refused | interrupted (docs/outputs.md)"""
        return self._core.status

    @property
    def q(self):
        """All coordinates at t (a new array), in the order of ``coordinates``."""
        return self._core.state()[0]

    @property
    def qd(self):
        """All rates at t (a new array)."""
        return self._core.state()[1]

    def set_state(self, state):
        """Continues from a state, as ``flexsim run SCENE --from DIR`` does: ``state`` is a Result
        (its ``state``, e.g. ``Result.load(DIR)``) or state.txt's text.  The state's integrator,
        tolerances and form apply, the ones given to this Simulation over them; its time, output
        row, energy record and checks go on from there, and ``result()`` holds the rows after it.
        A state of another scene or maneuver raises ValueError (this simulation is then reset)."""
        text = state.state if isinstance(state, Result) else state
        if not isinstance(text, str):
            raise ValueError("set_state takes a Result with a state or state.txt's text")
        self._core.set_state(text)

    def input(self, name):
        return self._core.input(name)

    def set_input(self, name, value):
        """Sets the generalized force (N m or N) on actuated coordinate ``name``, held from t on
        until changed; a scene's controller adds its own inputs to it."""
        self._core.set_input(name, float(value))

    def advance(self, t, wall_limit=None):
        """Integrates to t (clipped to t_end), recording the output rows at the output times on
        the way.  After set_input changed a force the integrator restarts at the current state
        (its history belongs to the old force).  Raises SolverError if the integrator fails.
        With ``wall_limit`` (s) it stops at the first step past that much wall time and returns
        "interrupted" (advance continues from there).  When the run ends (completed, failed or
        refused), each validity warning is issued once as a FlexsimWarning (``warnings.warn``)."""
        return self._advance(t, wall_limit, stacklevel=3)

    def _advance(self, t, wall_limit, stacklevel):
        if wall_limit is not None and not float(wall_limit) > 0:
            raise ValueError("wall_limit must be > 0")
        ended = ("completed", "failed", "refused")
        was_over = self._core.status in ended
        status = self._core.advance(float(t), float(wall_limit or 0.0))
        if status in ended and not was_over:   # the run's end: its warnings, once, as flexsim run prints them
            for kind, message in self._core.warnings():
                warnings.warn(FlexsimWarning(message, kind), stacklevel=stacklevel)
        if status in ("failed", "refused"):   # the integrator or the controller gave up
            msg = self._core.failure
            m = re.search(r"largest weighted local error in (\S+?)\)?[:,)]", msg + ")")
            raise SolverError(msg, t=self._core.failure_t, last_step=self._core.last_step,
                              component=m.group(1) if m else "", result=self.result())
        return status

    def result(self):
        """The rows so far (since the last reset or run) as a Result."""
        return Result(self._core.columns(), self._core.rows(), self._core.run_json(), self._core.geometry_layout(),
                      self._core.geometry(), self._core.state_text())

    # ---- forward dynamics -----------------------------------------------------------------------

    def accel(self, t, q, qd, u=None):
        """(q'', Lambda) at (t, q, qd): the accelerations of every coordinate and the multipliers
        of the specified ones (Model order), for the plant's forces: u (one per input, N m or N)
        or, when None, the current inputs.  The specified coordinates' accelerations come from
        their profiles at t.  The scene's controller is not applied (as ``flexsim accel``)."""
        return self._core.accel(t, q, qd, u)   # the conversions are _core's: no Python work per call

    def __repr__(self):
        return f"<flexsim.Simulation {self.scene.name!r} at t={self.t} ({self.status})>"
