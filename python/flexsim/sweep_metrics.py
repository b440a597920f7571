"""A sweep's metrics: one number per run, from the run's output columns (docs/sweeps.md).

A metric is written ``function(column[, number][, after: t0])``::

    max_abs(tip_defl_1)              max |x|
    final(pitch_deg)                 x at the last row
    rms(beta_deg_1, after: 100)      sqrt(mean(x^2)) over the rows with t >= 100 (also after=100;
                                     quote it in YAML: "rms(beta_deg_1, after: 100)")
    settling_time(err_alpha_deg_1, 0.02)
                                     the first output time from which on |x| stays within
                                     0.02 max|x| (nan if it is not inside for the last two
                                     rows: never settled)
    growth(u_alpha_1, 10)            max|x| over the last 10 s / max|x| over the 10 s before them
    stable(u_alpha_1, 10, 2)         1 if that growth is at most 2, else 0 (the loop's verdict)

or, from Python, any callable ``f(result) -> float`` on a :class:`flexsim.Result`.  The same
function computes a metric on a Dask worker and in a serial run, so the two agree bit for bit.
"""

import re

import numpy as np

from .simulation import column_unit

_SPEC = re.compile(r"^\s*([A-Za-z_]\w*)\s*\(\s*([A-Za-z_]\w*)\s*((?:,[^,()]*)*)\)\s*$")


def _max_abs(x, t):
    return np.max(np.abs(x))


def _final(x, t):
    return x[-1]


def _rms(x, t):
    return np.sqrt(np.mean(x * x))


def _settling_time(x, t, tol):
    """t at the first row from which on |x| <= tol max|x|, if the band holds for two rows or more:
    the last row alone inside is a crossing seen once, not a settling (nan, as never settled)."""
    a = np.abs(x)
    outside = np.nonzero(a > tol * np.max(a))[0]
    if len(outside) == 0:
        return t[0]
    first_inside = outside[-1] + 1
    return t[first_inside] if first_inside < len(t) - 1 else np.nan


def _growth(x, t, window):
    """max|x| over the last `window` s of the run (t > t_end - window) over max|x| in the window
    before it: below 1 a decaying response, about 1 a stationary one (noise), above 1 a growing one;
    nan when the run is shorter than two windows."""
    a, t_end = np.abs(x), t[-1]
    last, before = a[t > t_end - window], a[(t > t_end - 2 * window) & (t <= t_end - window)]
    if t_end - t[0] < 2 * window or len(before) == 0 or len(last) == 0:
        return np.nan
    return np.max(last) / np.max(before)


def _stable(x, t, window, factor):
    """1 when the response has not grown by more than `factor` over the last window (_growth),
    0 when it has; nan as _growth.  A run that fails has no metrics: its status says unstable."""
    g = _growth(x, t, window)
    return np.nan if np.isnan(g) else float(g <= factor)


# name -> (function, number of positional numbers after the column)
FUNCTIONS = {
    "max_abs": (_max_abs, 0),
    "max": (lambda x, t: np.max(x), 0),
    "min": (lambda x, t: np.min(x), 0),
    "mean": (lambda x, t: np.mean(x), 0),
    "final": (_final, 0),
    "rms": (_rms, 0),
    "settling_time": (_settling_time, 1),
    "growth": (_growth, 1),
    "stable": (_stable, 2),
}


class Metric:
    """A parsed metric spec: ``Metric.parse("rms(beta_deg_1, after: 100)")``; ``m(result)``."""

    def __init__(self, spec, function, column, args, after):
        self.spec, self.function, self.column, self.args, self.after = spec, function, column, args, after

    @classmethod
    def parse(cls, spec):
        """Raises ValueError with the reason for a spec that is not ``function(column, ...)``."""
        m = _SPEC.match(spec)
        if not m:
            raise ValueError(f"`{spec}` is not function(column[, number][, after: t]); functions: "
                             + ", ".join(FUNCTIONS))
        name, column, rest = m.groups()
        if name not in FUNCTIONS:
            raise ValueError(f"unknown function `{name}` (known: {', '.join(FUNCTIONS)})")
        args, after = [], None
        for part in filter(None, (p.strip() for p in rest.split(","))):
            key, _, value = part.replace("=", ":").rpartition(":")
            try:
                number = float(value)
            except ValueError:
                raise ValueError(f"`{part}` in `{spec}` is not a number") from None
            if key.strip() == "after":
                after = number
            elif key:
                raise ValueError(f"unknown option `{key.strip()}` in `{spec}` (known: after)")
            else:
                args.append(number)
        if len(args) != FUNCTIONS[name][1]:
            raise ValueError(f"`{name}` takes the column and {FUNCTIONS[name][1]} number(s), "
                             f"`{spec}` gives {len(args)}")
        return cls(spec, name, column, args, after)

    @property
    def unit(self):
        """The metric's unit: the column's (docs/outputs.md), seconds for a settling time, none for a
        growth ratio or a verdict."""
        return {"settling_time": "s", "growth": "", "stable": ""}.get(self.function, column_unit(self.column))

    def __call__(self, result):
        x, t = result[self.column], result.t
        if self.after is not None:
            keep = t >= self.after
            x, t = x[keep], t[keep]
        if len(x) == 0:
            return np.nan
        return float(FUNCTIONS[self.function][0](x, t, *self.args))
