"""Parameter sweeps and Monte Carlo studies on Dask distributed (docs/sweeps.md).

A sweep file names a base scene, what varies (a grid and/or Monte Carlo samples) and the metrics
to record per case.  Every case is built and validated before anything runs; each case travels
to its worker as its scene text (one impure task a case) and comes back as plain data.  Rows are
appended to DIR/sweep.csv as cases complete (whole rows, fsync'd), and a rerun of the same sweep
skips the cases already there, identified by a hash of their scene text, run settings, metrics
and the flexsim build::

    df = flexsim.sweep("study.yaml", out="out/study", workers=2)

    python3 -m flexsim sweep study.yaml --out out/study [--workers N] [--scheduler tcp://host:8786]
"""

import argparse
import csv
import functools
import hashlib
import inspect
import io
import itertools
import json
import math
import os
import platform
import signal
import sys
import threading
import time

import numpy as np

from . import _core
from .errors import FlexsimError, SceneError, SolverError
from .scene import Scene
from .simulation import Simulation
from .sweep_metrics import Metric

FINAL = ("ok", "failed")   # a rerun keeps these rows; timeout and error cases run again
SECTIONS = ("scene", "overrides", "grid", "monte_carlo", "metrics", "settings")
SETTINGS = ("state", "case_timeout", "save_runs")
DISTRIBUTIONS = ("normal", "uniform", "lognormal")
SAMPLE_INDEX = "index"   # monte_carlo.vary's {index: first}: sample i gets first + i (a noise seed)


class WorkerError(FlexsimError, RuntimeError):
    """The cluster cannot run the cases: no worker, or workers that cannot import flexsim."""


class Terminated(BaseException):
    """SIGTERM (or SIGHUP) in `flexsim sweep`: the sweep stops as at Ctrl-C, recorded interrupted."""

    def __init__(self, signal_name):
        super().__init__(signal_name)
        self.signal = signal_name


class SweepError(FlexsimError, ValueError):
    """A sweep file that cannot be run: ``file``, ``key`` (e.g. ``monte_carlo.vary.platform.mass``)
    and ``reason``; for invalid cases the message lists each with its parameters."""

    def __init__(self, message, file="", key="", reason="", line=0):
        super().__init__(message)
        self.file, self.key, self.reason, self.line = file, key, reason, line


# ---- the sweep file -----------------------------------------------------------------------------

class Spec:
    """A parsed sweep file: base scene, overrides, grid, Monte Carlo, metrics and run settings."""

    def __init__(self, source):
        self.lines = {}   # key path -> line of the file
        if isinstance(source, dict):
            self.file, self.text, d, base_dir = "<dict>", json.dumps(source, indent=1, default=repr), source, os.getcwd()
        else:
            self.file = os.fspath(source)
            try:
                with open(self.file) as f:
                    self.text = f.read()
            except OSError as e:
                raise SweepError(f"{self.file}: {e.strerror}", self.file, "", e.strerror) from None
            try:   # the scene files' reader (yaml-cpp, YAML 1.2's core schema): 5e3 is a number in both
                d, self.lines = _core.load_yaml(self.text, self.file)
            except SceneError as e:
                raise SweepError(str(e), self.file, "", e.reason, e.line) from None
            base_dir = os.path.dirname(os.path.abspath(self.file))
        self.raw = d
        if not isinstance(d, dict):
            self._fail("", "a sweep file is a mapping (scene, grid, monte_carlo, metrics, ...)")
        for key in d:
            if key not in SECTIONS:
                self._fail(key, f"unknown section (known: {', '.join(SECTIONS)})")
        self.base = self._scene(d.get("scene"), base_dir)
        self.overrides = self._mapping(d, "overrides")
        self.grid = self._mapping(d, "grid")
        for key, values in self.grid.items():
            if not isinstance(values, list) or not values:
                self._fail(f"grid.{key}", "a non-empty list of values")
        self.samples, self.seed, self.vary = self._monte_carlo(d.get("monte_carlo"))
        for key in self.vary:
            if key in self.grid:
                self._fail(f"monte_carlo.vary.{key}", "also in grid: a key varies one way")
        self.metrics = self._metrics(self._mapping(d, "metrics"))
        self.settings = self._mapping(d, "settings")
        for key in self.settings:
            if key not in SETTINGS:
                self._fail(f"settings.{key}", f"unknown setting (known: {', '.join(SETTINGS)})")
        save_runs, timeout = self.settings.get("save_runs", False), self.settings.get("case_timeout")
        if not isinstance(save_runs, bool):   # YAML 1.2: `yes` is a word, not true
            self._fail("settings.save_runs", f"true or false, found {save_runs!r}")
        if timeout is not None and (isinstance(timeout, bool) or not isinstance(timeout, (int, float))
                                    or not timeout > 0 or not math.isfinite(timeout)):
            self._fail("settings.case_timeout", f"seconds of wall time, a number > 0, found {timeout!r}")

    @property
    def keys(self):
        """The varied key paths, grid first, in the file's order (sweep.csv's parameter columns)."""
        return list(self.grid) + list(self.vary)

    def _fail(self, key, reason):
        line = self._line(key)
        where = f"{self.file}:{line}" if line else self.file
        raise SweepError(f"{where}: {key or '(top)'}: {reason}", self.file, key, reason, line)

    def case_error(self, e):
        """A case's scene error at the line of this file that sets the key it names (grid,
        monte_carlo.vary, overrides, metrics): the scene text a case is parsed from is made
        by Scene.replace, and its lines are in no file; the scene's own message otherwise."""
        key = getattr(e, "key", "")
        for path in (f"grid.{key}", f"monte_carlo.vary.{key}", f"overrides.{key}", key):
            if key and path in self.lines:
                return f"{self.file}:{self.lines[path]}: {path}: {e.reason}"
        return str(e)

    def _line(self, key):
        """The line of key, or of its longest prefix in the file (0 for a dict or none)."""
        while key:
            if key in self.lines:
                return self.lines[key]
            key = key[:max(key.rfind("."), key.rfind("["), 0)]
        return 0

    def _mapping(self, d, key):
        v = d.get(key) or {}
        if not isinstance(v, dict):
            self._fail(key, "a mapping")
        return v

    def _scene(self, v, base_dir):
        try:
            if isinstance(v, str):
                return Scene.load(os.path.join(base_dir, v))
            if isinstance(v, dict):
                return Scene.from_dict(v, name=f"{self.file} (scene)")
        except SceneError as e:
            self._fail("scene", str(e))
        self._fail("scene", "the base scene: a path (relative to the sweep file) or an inline mapping")

    def _monte_carlo(self, mc):
        if mc is None:
            return 0, 0, {}
        if not isinstance(mc, dict):
            self._fail("monte_carlo", "a mapping (samples, seed, vary)")
        for key in mc:
            if key not in ("samples", "seed", "vary"):
                self._fail(f"monte_carlo.{key}", "unknown key (known: samples, seed, vary)")
        samples, seed = mc.get("samples"), mc.get("seed", 0)
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            self._fail("monte_carlo.samples", "the number of samples, an integer >= 1")
        if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
            self._fail("monte_carlo.seed", "an integer >= 0")
        vary = mc.get("vary")
        if not isinstance(vary, dict) or not vary:
            self._fail("monte_carlo.vary", "a mapping of key paths to distributions")
        for key, dist in vary.items():
            where = f"monte_carlo.vary.{key}"
            if not isinstance(dist, dict) or len(dist) != 1 or next(iter(dist)) not in (*DISTRIBUTIONS, SAMPLE_INDEX):
                self._fail(where, f"one distribution: {{normal: [mean, sd]}}, {{uniform: [a, b]}}, "
                                  "{lognormal: [mu, sigma]} (of the logarithm) or {index: first} (first + the "
                                  "sample's index)")
            (name, p), = dist.items()
            if name == SAMPLE_INDEX:
                if not isinstance(p, int) or isinstance(p, bool) or p < 0:
                    self._fail(where, "index: first, an integer >= 0 (sample i gets first + i)")
                continue
            if (not isinstance(p, list) or len(p) != 2
                    or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                               for x in p)):
                self._fail(where, f"{name} takes two finite numbers")
            if name in ("normal", "lognormal") and p[1] < 0:
                self._fail(where, f"{name}: the standard deviation must be >= 0")
            if name == "uniform" and p[1] < p[0]:
                self._fail(where, "uniform: [a, b] with a <= b")
        return samples, seed, vary

    def _metrics(self, metrics):
        if not metrics:
            self._fail("metrics", "at least one metric, e.g. peak_tip: max_abs(tip_defl_1)")
        parsed = {}
        for name, spec in metrics.items():
            if callable(spec):
                parsed[name] = spec
                continue
            try:
                parsed[name] = Metric.parse(str(spec))
            except ValueError as e:
                self._fail(f"metrics.{name}", str(e))
        return parsed

    def draws(self):
        """The Monte Carlo samples: a list of {key: value}, one draw per key in the file's order
        from numpy's default_rng(seed), an {index: first} key first + the sample's index (sample i
        of every grid point alike); [{}] without Monte Carlo."""
        if not self.samples:
            return [{}]
        rng = np.random.default_rng(self.seed)
        columns = {}
        for key, dist in self.vary.items():
            (name, p), = dist.items()
            if name == SAMPLE_INDEX:   # whole numbers, no draw: the others' draws are as without it
                columns[key] = [p + i for i in range(self.samples)]
            else:
                columns[key] = [float(x) for x in getattr(rng, name)(p[0], p[1], self.samples)]
        return [{k: v[i] for k, v in columns.items()} for i in range(self.samples)]


def build_inputs():
    """The files a case's numbers come from, whose bytes build_id() digests: the compiled core
    (the scene parser, the dynamics, the generated kernels, the integrators' driver and the
    binding, statically linked), the shared libraries it loads (SUNDIALS, yaml-cpp, libm and the
    C and C++ runtimes: ldd's list, as the loader resolves them here), numpy's core (the metrics'
    arithmetic) and the package's modules on a case's path (run_case: the scene, the simulation,
    the metrics).  Not the command line, the viewer or the docs: a rebuild of those alone leaves
    every one of these files as it was (the build is reproducible: docs/sweeps.md)."""
    import subprocess

    import numpy.core._multiarray_umath as umath

    from . import scene, simulation, sweep_metrics

    p = subprocess.run(["ldd", _core.__file__], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"flexsim.sweeps.build_inputs: ldd {_core.__file__} failed: {p.stderr.strip()}")
    libraries = []
    for line in p.stdout.splitlines():   # "libm.so.6 => /lib/.../libm.so.6 (0x...)", "/lib64/ld-linux... (0x...)"
        name, _, target = line.strip().partition(" => ")
        path = (target if target else name).rsplit(" (0x", 1)[0]
        if path == "not found":
            raise RuntimeError(f"flexsim.sweeps.build_inputs: {_core.__file__} needs {name}: not found")
        if path.startswith("/"):   # not the kernel's vdso, which is no file
            libraries.append(os.path.realpath(path))
    return [_core.__file__, *sorted(set(libraries)), umath.__file__,
            *(m.__file__ for m in (scene, simulation, sweep_metrics, sys.modules[__name__]))]


@functools.lru_cache(maxsize=None)
def build_files():
    """{path: sha256 of its bytes} of build_inputs(), once a process (sweep.json records it)."""
    digests = {}
    for path in build_inputs():
        with open(path, "rb") as f:
            digests[path] = hashlib.sha256(f.read()).hexdigest()
    return digests


@functools.lru_cache(maxsize=None)
def build_id():
    """What computes a row's numbers: flexsim's version and a digest of build_files() (the bytes
    of build_inputs(), not their paths), e.g. ``0.1+3f9c0a17b2e4``.  A case's hash holds it, so a
    rerun with another build, other shared libraries or another numpy runs every case again, and
    a worker whose files differ from the client's gives errors, not rows."""
    digests = "".join(d + "\n" for d in build_files().values())
    return f"{_core.__version__}+{hashlib.sha256(digests.encode()).hexdigest()[:12]}"


class Case:
    """One run of a sweep: its index, varied values, full scene and id (``hash``: of the scene
    text, the run settings, the metrics and the flexsim build)."""

    def __init__(self, index, params, scene, settings, metric_ids):
        self.index, self.params, self.scene = index, params, scene
        key = json.dumps({"scene": scene.text, "settings": settings, "metrics": metric_ids, "build": build_id()},
                         sort_keys=True)
        self.hash = hashlib.sha256(key.encode()).hexdigest()[:16]


def _metric_id(m):
    """What identifies a metric in the case hash: its spec, or a callable's source (its name if
    the source is not available)."""
    if isinstance(m, Metric):
        return m.spec
    try:
        return inspect.getsource(m)
    except (OSError, TypeError):
        return getattr(m, "__qualname__", repr(m))


def build_cases(spec):
    """Every case of the sweep, each scene built and validated by the scene parser, and the run's
    columns checked against the metrics.  Raises SweepError listing each invalid case with its
    parameters and the scene's error (key path); nothing has run then."""
    cases, invalid = valid_cases(spec)
    if invalid:
        raise SweepError(f"{spec.file}: {len(invalid)} invalid case(s), nothing was run:\n  " + _listed(invalid),
                         spec.file, "", "invalid cases")
    return cases


def _listed(lines, shown=20):
    return "\n  ".join(lines[:shown] + ([f"... and {len(lines) - shown} more"] if len(lines) > shown else []))


def valid_cases(spec):
    """(the valid cases, each invalid one as "case INDEX {params}: the scene's error"): build_cases'
    checks; a case whose scene is an earlier case's is invalid (a case is its hash)."""
    settings = {"state": spec.settings.get("state", "encke")}
    metric_ids = {name: _metric_id(m) for name, m in spec.metrics.items()}
    points = [dict(zip(spec.grid, values)) for values in itertools.product(*spec.grid.values())]
    cases, errors = [], []
    for index, (point, draw) in enumerate(itertools.product(points, spec.draws())):
        params = {**point, **draw}
        try:
            scene = spec.base.replace({**spec.overrides, **params})
            columns = Simulation(scene, state=settings["state"])._core.columns()
            for name, m in spec.metrics.items():
                if isinstance(m, Metric) and m.column not in columns:
                    reason = f"no output column `{m.column}` (columns: {', '.join(columns)})"
                    raise SceneError(f"metrics.{name}: {reason}", spec.file, f"metrics.{name}", 0, reason)
        except (SceneError, ValueError) as e:
            errors.append(f"case {index} {json.dumps(params)}: {spec.case_error(e)}")
            continue
        cases.append(Case(index, params, scene, settings, metric_ids))
    seen, unique = {}, []
    for c in cases:   # a case is its hash (resume): two cases with one scene would be one
        if c.hash in seen:
            errors.append(f"case {c.index} {json.dumps(c.params)}: the same scene as case {seen[c.hash]}")
        else:
            seen[c.hash] = c.index
            unique.append(c)
    return unique, sorted(errors, key=lambda e: int(e.split()[1]))


# ---- one case, on a worker ----------------------------------------------------------------------

def run_case(scene_text, name, settings, metrics):
    """Runs one case from its scene text and returns plain data: ``status`` (ok | failed |
    timeout | error), ``message``, ``metrics`` ({name: float}), ``wall_s``, ``worker`` and
    ``build`` (build_id()).

    ``settings``: ``state``, ``case_timeout`` (s of wall time: the run stops at the first step
    past it, so the worker is freed), ``save_dir`` (writes the run's folder there: timeseries.csv,
    run.json, and the geometry, which only a saved run computes: the metrics see none).
    """
    build = build_id()   # once a process
    start = time.perf_counter()
    out = {"status": "ok", "message": "", "warnings": "", "metrics": {k: math.nan for k in metrics},
           "worker": _worker(), "build": build}
    try:
        # the geometry frames are the viewer's drawing of a saved run: a case that is not saved
        # computes none (docs/sweeps.md)
        sim = Simulation(Scene.from_yaml(scene_text, name), state=settings.get("state", "encke"),
                         geometry=bool(settings.get("save_dir")))
        timeout = settings.get("case_timeout")
        # the run's stop check reads the clock at every step: past case_timeout the run stops at
        # a step boundary and the worker is free (cancelling a Dask future would not stop it)
        limit = max(start + timeout - time.perf_counter(), 1e-6) if timeout else None
        if sim.advance(sim.t_end, wall_limit=limit) == "interrupted":
            out["status"] = "timeout"
            out["message"] = (f"stopped at t = {sim.t:.6g} s of {sim.t_end:.6g} s: the case ran past "
                              f"case_timeout = {timeout:g} s")
        res = sim.result()
        if out["status"] == "ok":
            out["metrics"] = {k: float(m(res)) for k, m in metrics.items()}
    except SolverError as e:
        out["status"], out["message"], res = "failed", str(e), e.result
    except Exception as e:   # noqa: BLE001  a metric or a scene that fails: recorded, the sweep goes on
        out["status"], out["message"], res = "error", f"{type(e).__name__}: {e}", None
    if res is not None:
        out["warnings"] = warnings_cell(res.meta.get("warnings", []))
    if settings.get("save_dir") and res is not None:
        res.save(settings["save_dir"])
    out["wall_s"] = time.perf_counter() - start
    return out


def warnings_cell(warnings):
    """sweep.csv's `warnings`: run.json's validity warnings of a case (those the command line prints),
    each as ``kind: quantity > bound, worst W (subject)``, joined by "; "; empty when there is none."""
    return "; ".join(f"{w['kind']}: {w['quantity']} {'<' if w['warns_when'] == 'below' else '>'} {w['bound']:.4g}, "
                     f"worst {w['worst']:.4g} ({w['subject']})" for w in warnings)


def _worker():
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return "local"


# ---- outputs ------------------------------------------------------------------------------------

def _write_atomic(path, text):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _cell(v):
    # a list or mapping value (a joint axis, a hub) as JSON, which json.loads and a scene read back
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return repr(v) if isinstance(v, float) else str(v)


class Table:
    """sweep.csv: one row a case.  ``open()`` keeps the rows of an earlier run that are cases of
    this sweep (by hash) with a final status and rewrites the file with them (atomically: a
    temporary file, fsync, rename); rows of finished cases are then appended, a batch a write()
    with fsync, so a finished case costs its own row and not a rewrite of the table; ``close()``
    rewrites the file once more, in case order.  A row cut short by a kill is not taken for a
    row: its cell count or its hash (the last cell) does not match, and the next open drops it.
    ``path`` None: no file."""

    def __init__(self, path, spec, cases):
        self.path = path
        self.header = ["case", *spec.keys, *spec.metrics, "status", "wall_s", "worker", "message", "warnings", "hash"]
        self.rows = {}   # case index -> [cells]
        self.dropped = 0   # rows in the file that are not kept
        self._file, self._pending = None, []
        by_hash = {c.hash: c for c in cases}
        if path is not None and os.path.exists(path):
            with open(path, newline="") as f:
                reader = csv.reader(f)
                same_columns = next(reader, None) == self.header
                for cells in reader:
                    row = dict(zip(self.header, cells))
                    c = by_hash.get(row.get("hash"))
                    if (same_columns and c is not None and row["status"] in FINAL
                            and len(cells) == len(self.header)):
                        self.rows[c.index] = [str(c.index), *cells[1:]]
                    else:
                        self.dropped += 1
        self.kept = len(self.rows)

    def add(self, case, result):
        cells = [str(case.index), *(_cell(case.params[k]) for k in self.header[1:1 + len(case.params)]),
                 *(_cell(result["metrics"][k]) for k in result["metrics"]),
                 result["status"], _cell(result["wall_s"]), result["worker"], result["message"],
                 result.get("warnings", ""), case.hash]
        self.rows[case.index] = cells
        self._pending.append(cells)

    def status(self, index):
        return self.rows[index][self.header.index("status")] if index in self.rows else None

    def text(self):
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.header)
        for index in sorted(self.rows):
            w.writerow(self.rows[index])
        return buf.getvalue()

    def open(self):
        self._pending = []
        if self.path is not None:
            _write_atomic(self.path, self.text())
            self._file = open(self.path, "a", newline="")

    def flush(self):
        """Appends the rows added since the last flush (one write, then fsync)."""
        if self._file is not None and self._pending:
            buf = io.StringIO()
            csv.writer(buf, lineterminator="\n").writerows(self._pending)
            self._file.write(buf.getvalue())
            self._file.flush()
            os.fsync(self._file.fileno())
        self._pending = []

    def close(self):
        if self._file is not None:
            self.flush()
            self._file.close()
            self._file = None
            _write_atomic(self.path, self.text())


def _versions():
    import dask
    import distributed
    import pandas

    return {"flexsim": _core.__version__, "flexsim_build": build_id(), "flexsim_build_files": build_files(),
            "python": platform.python_version(),
            "numpy": np.__version__,
            "pandas": pandas.__version__, "dask": dask.__version__, "distributed": distributed.__version__}


class Progress:
    """The line `done / total, failures, ETA` on stderr, redrawn in place on a terminal."""

    def __init__(self, total, kept, enabled):
        self.total, self.kept, self.enabled = total, kept, enabled
        self.start, self.done, self.failed = time.monotonic(), 0, 0

    def update(self, status):
        self.done += 1
        self.failed += status != "ok"
        if not self.enabled:
            return
        rate = self.done / max(time.monotonic() - self.start, 1e-9)
        left = (self.total - self.kept - self.done) / rate
        sys.stderr.write(f"\rflexsim sweep: {self.kept + self.done}/{self.total} done, {self.failed} failed, "
                         f"ETA {int(left) // 60}m{int(left) % 60:02d}s ")
        sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\n")


# ---- the local cluster --------------------------------------------------------------------------

# The Dask settings of the LocalCluster a sweep starts (docs/sweeps.md, "Measured").  With Dask's
# defaults its servers' periodic work -- an event-loop health tick every 20 ms in each, the
# worker's statistical profiler every 10 ms, the memory monitors every 100 ms, the system monitors
# every 500 ms, work stealing every 100 ms -- cost 75-110 ms of CPU a second on an idle 2-worker
# cluster (bench/sweep_bench.py), on a 2-core machine taken from the cases.  These settings cut
# it to 14-17 ms a second.
# Each worker holds only the case it runs (worker-saturation 1.0: the next case goes to the
# first worker that is free), so no case waits behind another and nothing needs stealing.
LOCAL_CLUSTER_CONFIG = {
    "distributed.admin.tick.interval": "1s",                  # only a warning about a blocked loop
    "distributed.worker.profile.enabled": False,              # the dashboard's profiles (no dashboard)
    "distributed.worker.memory.monitor-interval": "1s",       # the memory limits, checked each second
    "distributed.admin.system-monitor.interval": "5s",        # the dashboard's CPU/memory/network plots
    "distributed.admin.system-monitor.disk": False,
    "distributed.scheduler.work-stealing": False,
    "distributed.scheduler.worker-saturation": 1.0,
}


def local_cluster(n_workers):
    """The LocalCluster of a sweep: ``n_workers`` processes (each restarted by its nanny if it
    dies) of one thread each on 127.0.0.1, no dashboard, the settings above.  Dask's nanny sets
    OMP_NUM_THREADS, MKL_NUM_THREADS and OPENBLAS_NUM_THREADS to 1 in the worker processes."""
    import dask
    from distributed import LocalCluster

    with dask.config.set(LOCAL_CLUSTER_CONFIG):   # read when the servers start, passed to the workers
        # the scheduler serves HTTP even without a dashboard (no bokeh on Debian's), by default on
        # 8787 with a warning on stderr when that is taken: any free port, and no warning
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                            dashboard_address="127.0.0.1:0")


# ---- the sweep ----------------------------------------------------------------------------------

def sweep(source, out=None, workers=None, scheduler=None, client=None, case_timeout=None, save_runs=None,
          progress=None, plots=True, connect_timeout=10, scheduler_file=None, skip_invalid=False):
    """Runs a sweep file (a path or a dict as the YAML would give; metric values may be callables
    ``f(result) -> float``) and returns its table as a pandas DataFrame (sweep.csv's columns).

    The cases run on ``client`` (a distributed.Client), else on the Dask scheduler at
    ``scheduler`` (``tcp://host:8786``), else on a LocalCluster of ``workers`` processes
    (default: one per core) on 127.0.0.1; ``workers=0`` runs them here, one after the other.
    With ``out`` the outputs go to that folder (sweep.csv, sweep.json, cases.jsonl, plots/,
    runs/ with save_runs) and a rerun resumes: cases already there with status ok or failed are
    not run again.  ``case_timeout`` and ``save_runs`` override the file's ``settings:``.
    ``scheduler_file``: the JSON file ``dask scheduler --scheduler-file`` writes, for ``scheduler``.
    ``skip_invalid``: the valid cases run and the invalid ones are reported (stderr, sweep.json's
    ``invalid_cases``) instead of refusing the sweep.
    """
    import pandas as pd

    spec = source if isinstance(source, Spec) else Spec(source)
    cases, invalid = valid_cases(spec) if skip_invalid else (build_cases(spec), [])
    if invalid:
        print(f"flexsim sweep: {spec.file}: {len(invalid)} invalid case(s), not run:\n  " + _listed(invalid),
              file=sys.stderr)
    settings, save_runs = _sweep_settings(spec, out, case_timeout, save_runs)
    table = Table(os.path.join(out, "sweep.csv") if out is not None else None, spec, cases)
    todo = _to_run(table, cases)

    # connect before writing anything: an unreachable scheduler leaves no output behind
    own, cluster = client is None and workers != 0 and bool(todo), None
    if own:
        client, cluster = _connect(scheduler, scheduler_file, workers, connect_timeout)
    elif workers == 0 or not todo:
        client = None
    started = time.time()
    try:
        if out is not None:
            os.makedirs(out, exist_ok=True)
            _write_atomic(os.path.join(out, "cases.jsonl"), "".join(
                json.dumps({"case": c.index, "hash": c.hash, "params": c.params, "scene": c.scene.text}) + "\n"
                for c in cases))
        bar = Progress(len(cases), len(cases) - len(todo),
                       sys.stderr.isatty() if progress is None else progress)
        _write_summary(out, _summary(spec, cases, table, client, settings, started, "running", invalid=invalid))
        table.open()
        try:
            _run_cases(client, todo, _case_settings(settings, save_runs, out), spec.metrics, table, bar,
                       connect_timeout)
            state, reason = "completed", ""
        except BaseException as e:
            state, reason = _how_it_ended(e)
            raise
        finally:
            bar.close()
            table.close()
            _write_summary(out, _summary(spec, cases, table, client, settings, started, state, reason, invalid))
    finally:
        if own and client is not None:
            client.close()
        if cluster is not None:
            cluster.close()

    df = _frame(table, pd)
    if out is not None and plots:
        from .sweep_plots import plot_sweep

        plot_sweep(df, spec, os.path.join(out, "plots"))
    return df


def _sweep_settings(spec, out, case_timeout, save_runs):
    """(settings, save_runs): the file's ``settings:`` with the call's overrides, checked."""
    settings = {"state": spec.settings.get("state", "encke"),
                "case_timeout": case_timeout if case_timeout is not None else spec.settings.get("case_timeout")}
    save_runs = save_runs if save_runs is not None else bool(spec.settings.get("save_runs", False))
    if settings["case_timeout"] is not None and not float(settings["case_timeout"]) > 0:
        raise SweepError(f"{spec.file}: case_timeout must be > 0 s", spec.file, "settings.case_timeout")
    if save_runs and out is None:
        raise SweepError("save_runs needs an output folder (out)", spec.file, "settings.save_runs")
    return settings, save_runs


def _to_run(table, cases):
    """The cases not finished in the table (a rerun resumes), saying what is kept and what is not."""
    todo = [c for c in cases if table.status(c.index) not in FINAL]
    if table.kept:
        print(f"flexsim sweep: resuming {table.path}: {table.kept} kept, {len(todo)} to run", file=sys.stderr)
    if table.dropped:
        print(f"flexsim sweep: {table.dropped} row(s) of {table.path} are not reused: not finished cases of this "
              f"sweep as it is now (a timeout or an error, or another scene, settings, metrics or flexsim build "
              f"than {build_id()})", file=sys.stderr)
    return todo


def _case_settings(settings, save_runs, out):
    """A case's settings: the sweep's, and with save_runs the folder of its run."""
    def of(c):
        s = dict(settings)
        if save_runs:
            s["save_dir"] = os.path.join(os.path.abspath(out), "runs", f"{c.index:05d}_{c.hash}")
        return s
    return of


def _write_summary(out, summary):
    if out is not None:
        _write_atomic(os.path.join(out, "sweep.json"), json.dumps(summary, indent=1) + "\n")


def _run_cases(client, todo, case_settings, metrics, table, bar, timeout):
    """The cases here, one after the other (client None), or on the client's cluster."""
    if client is None:
        for c in todo:
            r = run_case(c.scene.text, c.scene.path, case_settings(c), metrics)
            table.add(c, r)
            table.flush()
            bar.update(r["status"])
    else:
        _check_workers(client, timeout)
        _run_on(client, todo, case_settings, metrics, table, bar, timeout)


def _connect(scheduler, scheduler_file, workers, timeout):
    """(client, cluster): a client of the scheduler at `scheduler` or of `scheduler_file`, or of a
    new LocalCluster of `workers` processes (cluster None otherwise); ConnectionError if none."""
    from distributed import Client

    if scheduler_file and not os.path.isfile(scheduler_file):
        raise ConnectionError(f"{scheduler_file}: no such scheduler file (dask scheduler --scheduler-file)")
    if not (scheduler or scheduler_file):
        cluster = local_cluster(workers or os.cpu_count())
        return Client(cluster), cluster
    try:
        return Client(scheduler, scheduler_file=scheduler_file, timeout=timeout), None
    except (OSError, TimeoutError, ValueError) as e:
        where = f"at {scheduler}" if scheduler else f"of {scheduler_file}"
        raise ConnectionError(f"cannot reach the Dask scheduler {where}: {e}") from None


def _how_it_ended(e):
    """sweep.json's state and reason for what stopped a sweep: a signal (interrupted) or an error."""
    if isinstance(e, Terminated):
        return "interrupted", e.signal
    if isinstance(e, KeyboardInterrupt):
        return "interrupted", "SIGINT"
    return "failed", str(e) if isinstance(e, WorkerError) else f"{type(e).__name__}: {e}"


def _run_on(client, todo, case_settings, metrics, table, bar, no_worker_timeout):
    """One impure task a case (its own key), submitted at once; rows are appended as batches of
    cases complete, a batch's results fetched in one gather.  A case whose task failed (e.g. its
    workers were killed too often) is recorded with status error; a cluster left without workers
    for no_worker_timeout s is a WorkerError."""
    from distributed import as_completed

    # one map call, not a submit a case: Dask reads the caller's source for each call (7 ms)
    submitted = client.map(run_case, [c.scene.text for c in todo], [c.scene.path for c in todo],
                           [case_settings(c) for c in todo], metrics=metrics, pure=False,
                           key=[f"flexsim-case-{c.index}-{c.hash}-{os.urandom(4).hex()}" for c in todo])
    futures = {f.key: (f, c) for f, c in zip(submitted, todo)}
    watch = _NoWorkers(client, submitted, no_worker_timeout)
    watch.start()
    try:
        for batch in as_completed([f for f, _ in futures.values()]).batches():
            if watch.reason:
                raise WorkerError(watch.reason)
            done = [f for f in batch if f.status == "finished"]
            results = dict(zip((f.key for f in done), client.gather(done)))
            for f in batch:
                c = futures[f.key][1]
                r = results.get(f.key)
                if r is not None and r["build"] != build_id():   # a cluster's worker of another build
                    r = {**r, "status": "error", "metrics": {k: math.nan for k in metrics},
                         "message": f"the worker {r['worker']} runs flexsim {r['build']}, this sweep {build_id()}"}
                if r is None:
                    e = f.exception()
                    r = {"status": "error", "message": f"{type(e).__name__}: {e}", "wall_s": math.nan,
                         "worker": "", "metrics": {k: math.nan for k in metrics}}
                table.add(c, r)
                bar.update(r["status"])
            table.flush()
    finally:
        watch.stop.set()
        client.cancel([f for f, _ in futures.values()])


class _NoWorkers(threading.Thread):
    """Watches the cluster while the cases run: once it has had no worker for `timeout` s (they
    died, and no nanny restarts them), it cancels the cases, which the scheduler would hold for
    ever, and says why in `reason`."""

    def __init__(self, client, futures, timeout):
        super().__init__(daemon=True, name="flexsim-sweep-workers")
        self.client, self.futures, self.timeout = client, futures, timeout
        self.reason, self.stop = "", threading.Event()

    def run(self):
        since = None
        while not self.stop.wait(min(2.0, self.timeout / 2)):
            try:
                workers = self.client.scheduler_info()["workers"]
            except Exception:   # noqa: BLE001  the client is closing: the sweep is ending anyway
                return
            since = None if workers else since or time.monotonic()
            if since is not None and time.monotonic() - since >= self.timeout:
                self.reason = (f"the Dask scheduler at {self.client.scheduler.address} has had no worker for "
                               f"{self.timeout:g} s: they died (their logs say why) and none replaced them")
                self.client.cancel(self.futures)
                return


def _check_workers(client, timeout):
    """Raises WorkerError unless the cluster has a worker within timeout s and each of its
    workers imports flexsim: a worker that cannot unpickle a case's task (no flexsim on its
    PYTHONPATH) closes, and the scheduler would wait for another for ever.  `eval` is a builtin,
    which any worker can unpickle; it returns the worker's build_id()."""
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError:
        raise WorkerError(f"no Dask worker joined the scheduler at {client.scheduler.address} "
                          f"within {timeout:g} s") from None
    builds = client.run(eval, "__import__('flexsim.sweeps').sweeps.build_id()", on_error="return")
    broken = {w: e for w, e in sorted(builds.items()) if isinstance(e, BaseException)}
    if broken:
        w, e = next(iter(broken.items()))
        raise WorkerError(f"{len(broken)} of {len(builds)} Dask worker(s) cannot import flexsim, e.g. {w}: "
                          f"{type(e).__name__}: {e} (a worker needs flexsim's build/python on its "
                          "PYTHONPATH: docs/sweeps.md, \"On a cluster\")")


def _summary(spec, cases, table, client, settings, started, state, reason="", invalid=()):
    counts = {}
    for c in cases:
        s = table.status(c.index) or "pending"
        counts[s] = counts.get(s, 0) + 1
    return {"sweep_file": spec.file, "sweep": spec.text, "state": state, "reason": reason, "versions": _versions(),
            "scheduler": client.scheduler.address if client is not None else "serial",
            "workers": len(client.scheduler_info()["workers"]) if client is not None else 0,
            "settings": settings, "cases": len(cases), "kept_from_before": table.kept,
            "totals": counts, "invalid_cases": list(invalid), "wall_s": time.time() - started}


def _frame(table, pd):
    return pd.read_csv(io.StringIO(table.text()), float_precision="round_trip", keep_default_na=False,
                       na_values={c: ["nan"] for c in table.header if c not in ("message", "worker", "status", "warnings")})


# ---- command line -------------------------------------------------------------------------------

def main(argv=None):
    p = argparse.ArgumentParser(prog="flexsim sweep", description="Runs a sweep file's cases on Dask.")
    p.add_argument("sweep_file")
    p.add_argument("--out", required=True, help="output folder (sweep.csv, sweep.json, cases.jsonl, plots/)")
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes of the local cluster (default: one per core; 0: serial, here)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, tcp://host:8786")
    where.add_argument("--scheduler-file", default=None,
                       help="the JSON file of a running Dask scheduler (dask scheduler --scheduler-file FILE)")
    p.add_argument("--case-timeout", type=float, default=None, help="wall seconds a case may run")
    p.add_argument("--save-runs", action="store_true", help="also write each case's run folder (runs/)")
    p.add_argument("--connect-timeout", type=float, default=10,
                   help="seconds to reach the scheduler, for a first worker to join, and a cluster may be left "
                        "without workers before the sweep fails")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--skip-invalid", action="store_true",
                   help="run the valid cases and report the invalid ones (default: refuse the sweep)")
    p.add_argument("--dask-log", action="store_true",
                   help="Dask's own log (INFO: stale worker folders purged, connections) on stderr")
    a = p.parse_args(argv)
    if not a.dask_log:   # read when distributed is imported, here and in the workers it starts
        os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "warning")

    def terminate(signum, frame):
        raise Terminated(signal.Signals(signum).name)

    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, terminate)
    try:
        df = sweep(a.sweep_file, out=a.out, workers=a.workers, scheduler=a.scheduler,
                   case_timeout=a.case_timeout, save_runs=a.save_runs or None, plots=not a.no_plots,
                   connect_timeout=a.connect_timeout, scheduler_file=a.scheduler_file,
                   skip_invalid=a.skip_invalid)
    except (SweepError, SceneError) as e:
        print(f"flexsim sweep: {e}", file=sys.stderr)
        return 2
    except (ConnectionError, WorkerError) as e:
        print(f"flexsim sweep: {e}", file=sys.stderr)
        return 1
    except (KeyboardInterrupt, Terminated) as e:
        print(f"flexsim sweep: interrupted{' by ' + e.signal if isinstance(e, Terminated) else ''}; the finished "
              f"cases are in {a.out}/sweep.csv, the same command resumes", file=sys.stderr)
        return 128 + (getattr(signal, e.signal) if isinstance(e, Terminated) else signal.SIGINT)
    counts = df["status"].value_counts().to_dict()
    print(f"flexsim sweep: {len(df)} cases, " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
          + f"; {os.path.join(a.out, 'sweep.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
