"""A sweep's plots (matplotlib PNG): each metric against each grid parameter (a line for each value
of the other grid parameters); for Monte Carlo the histogram of each metric and a scatter matrix of
the dispersed parameters and the metrics.  A
metric's axis carries its unit (the output column's, docs/outputs.md); an axis whose values are
far from 1 is scaled by a power of ten named in its label ("final_pitch_err (1e-11 deg)"), never
by an offset text that would overlap its neighbours."""

import math
import os
import re

# The unit of a scene key path (docs/scenes.md's tables), for a parameter's axis: patterns of the
# whole path, the first that matches; tests/sweep/test_sweep_plots.py checks them against every
# numeric key of those tables and every coordinate key.
_UNIT = r"units\[\d+\]"
PARAMETER_UNITS = (
    (rf"(platform|base|{_UNIT}\.(joint|slewing|deployable|payload))\.mass", "kg"),
    (rf"({_UNIT}\.joint\.rotor_inertia|{_UNIT}\.payload\.inertia)", "kg m²"),
    (rf"{_UNIT}\.joint\.stiffness", "N m/rad"), (rf"{_UNIT}\.joint\.damping", "N m s/rad"),
    (rf"(platform|{_UNIT}\.(slewing|deployable))\.length", "m"),
    (rf"(platform|{_UNIT}\.(slewing|deployable))\.EI", "N m²"),
    (rf"(platform|{_UNIT}\.(slewing|deployable))\.EA", "N"),
    (rf"(platform\.pitch|{_UNIT}\.alpha)\.initial_deg|{_UNIT}\.beta\.initial_deg", "deg"),
    (rf"(platform\.pitch|{_UNIT}\.alpha)\.rate_deg|{_UNIT}\.beta\.rate_deg", "deg/s"),
    (rf"(platform\.pitch|{_UNIT}\.alpha)\.torque", "N m"),
    (rf"(base\.s|{_UNIT}\.length)\.initial", "m"), (rf"(base\.s|{_UNIT}\.length)\.rate", "m/s"),
    (rf"(base\.s|{_UNIT}\.length)\.force", "N"),
    (r"environment\.(altitude|earth_radius)", "m"), (r"environment\.g", "m/s²"),
    (r"environment\.true_anomaly_deg", "deg"), (r"environment\.mu", "m³/s²"),
    (r"simulation\.(t_end|output_dt|max_step)|control\.(settling_time|sample_period|delay)", "s"),
)


def parameter_unit(path):
    """The unit of a scene value by its key path: ``parameter_unit("units[0].payload.mass") ==
    "kg"`` (docs/scenes.md); "" for one without a unit or not known."""
    for pattern, unit in PARAMETER_UNITS:
        if re.fullmatch(pattern, path):
            return unit
    return ""


def plot_sweep(df, spec, directory):
    """Writes the PNGs into directory; returns their paths.  The metrics are the cases with status
    ok; a case without a value (a metric that is nan: never settled) or not ok is counted and
    marked, never dropped silently, and a metric no case has is said so, not an error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    if df.empty:
        return []
    os.makedirs(directory, exist_ok=True)
    written = []

    def save(fig, name, dpi=110):
        path = os.path.join(directory, name)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        written.append(path)

    metrics = [m for m in spec.metrics if pd.api.types.is_numeric_dtype(df[m])]
    for key in spec.grid:
        if not pd.api.types.is_numeric_dtype(df[key]):
            continue
        for m in metrics:
            fig, ax = plt.subplots(figsize=(5.5, 3.8))
            _against(ax, df, key, m, spec)
            save(fig, f"{m}_vs_{_file(key)}.png")
    if spec.vary:
        for m in metrics:
            fig, ax = plt.subplots(figsize=(5, 3.5))
            _histogram(ax, df, m, spec)
            save(fig, f"hist_{m}.png")
        fig = _scatter_matrix(df[df["status"] == "ok"], spec, metrics, pd)
        if fig is not None:
            save(fig, "scatter_matrix.png", dpi=80)
    return written


def _unit(spec, m):   # a callable metric has no known unit
    return getattr(spec.metrics.get(m), "unit", "")


def _name(spec, m):
    return f"{m} = {getattr(spec.metrics[m], 'spec', m)}"


def _none(spec, m):
    """What a case without a value of m is: a settling time's never settled."""
    return "never settled" if getattr(spec.metrics[m], "function", "") == "settling_time" else "without a value"


def _against(ax, df, key, m, spec):
    """m against the grid parameter key: a line (with Monte Carlo: the samples and their mean) for
    each combination of the other grid parameters, in its own colour, not averaged over them; at
    the bottom the cases without a value (v) and those not ok (x)."""
    import matplotlib.transforms as transforms

    others = [k for k in spec.grid if k != key and df[k].nunique() > 1]
    ok = df[df["status"] == "ok"]
    groups = ok.groupby(others[0] if len(others) == 1 else others, sort=True) if others else [((), ok)]
    for i, (values, g) in enumerate(groups):
        values = values if isinstance(values, tuple) else (values,)
        label = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}" for k, v in zip(others, values))
        if spec.vary:   # every sample, and the mean of those with a value per grid value
            ax.plot(g[key], g[m], ".", alpha=0.3, color=f"C{i % 10}")
            mean = g.groupby(key)[m].mean()
            ax.plot(mean.index, mean.values, "o-", color=f"C{i % 10}", label=label or "mean")
        else:
            s = g.sort_values(key)
            ax.plot(s[key], s[m], "o-", color=f"C{i % 10}", label=label or None)
    bottom = transforms.blended_transform_factory(ax.transData, ax.transAxes)
    none, failed = ok[ok[m].isna()], df[df["status"] != "ok"]
    if len(none):
        ax.plot(none[key], [0.03] * len(none), "v", color="0.4", transform=bottom,
                label=f"{_none(spec, m)} ({len(none)})")
    if len(failed):
        ax.plot(failed[key], [0.03] * len(failed), "x", color="red", transform=bottom,
                label=f"not ok ({len(failed)}: {', '.join(sorted(set(failed['status'])))})")
    if others or spec.vary or len(none) or len(failed):
        ax.legend(fontsize=7)
    ax.set_xlabel(key + (f" ({parameter_unit(key)})" if parameter_unit(key) else ""))
    ax.set_ylabel(_name(spec, m) + (f" ({_unit(spec, m)})" if _unit(spec, m) else ""))
    ax.ticklabel_format(axis="y", useOffset=False)
    ax.grid(True, alpha=0.3)


def _histogram(ax, df, m, spec):
    """The values of m over the cases that have one; the title counts those that have none."""
    ok = df[df["status"] == "ok"]
    values = ok[m].dropna()
    factor, label = _scale(values, _unit(spec, m))
    if len(values):
        ax.hist(values / factor, bins="auto")
    else:
        ax.text(0.5, 0.5, "no case has a value", transform=ax.transAxes, ha="center", va="center")
    ax.set_xlabel(f"{_name(spec, m)}{label}")
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.set_ylabel("cases")
    u = f" {_unit(spec, m)}" if _unit(spec, m) else ""
    title = f"{len(values)} of {len(df)} cases"
    if len(values):
        title += f", mean {values.mean():.4g}{u}, sd {values.std():.3g}{u}"
    if len(ok) > len(values):
        title += f"; {len(ok) - len(values)} {_none(spec, m)}"
    if len(df) > len(ok):
        title += f"; {len(df) - len(ok)} not ok"
    ax.set_title(title, fontsize=8)


def _scatter_matrix(ok, spec, metrics, pd):
    """The dispersed parameters and the metrics of the ok cases, each against each; a metric no
    case has is left out (named in the title)."""
    import warnings

    from matplotlib.ticker import ScalarFormatter

    empty = [m for m in metrics if ok[m].isna().all()]
    if ok.empty:
        return None
    table = {}
    for c in list(spec.vary) + [m for m in metrics if m not in empty]:
        factor, label = _scale(ok[c], _unit(spec, c) if c in metrics else parameter_unit(c))
        table[_wrap(f"{c}{label}")] = ok[c] / factor
    size = min(2.0 * len(table), 11.0)   # inches: 880 px at most
    with warnings.catch_warnings():   # a constant column's "identical low and high xlims"
        warnings.filterwarnings("ignore", message="Attempting to set identical")
        axes = pd.plotting.scatter_matrix(pd.DataFrame(table), figsize=(max(size, 3.0), max(size, 3.0)), s=4,
                                          alpha=0.5, diagonal="hist")
    for ax in axes.flatten():
        for axis in (ax.xaxis, ax.yaxis):   # the outer axes' tick labels (the inner have none)
            if isinstance(axis.get_major_formatter(), ScalarFormatter):
                axis.get_major_formatter().set_useOffset(False)
        ax.xaxis.label.set_size(7)
        ax.yaxis.label.set_size(7)
    fig = axes.flatten()[0].get_figure()
    if empty:
        fig.suptitle(f"no case has a value of {', '.join(empty)}", fontsize=8)
    return fig


def _scale(values, unit):
    """(factor, label): values / factor below 1e5 in magnitude and, unless all are 0, at least
    1e-3 at their largest (what matplotlib writes without an offset text); label
    " (1e-11 deg)", " (m)", " (1e6)" or "" for the axis name."""
    big = values.abs().max()
    e = math.floor(math.log10(big)) if big > 0 and math.isfinite(big) else 0
    if -3 <= e <= 4:
        return 1.0, f" ({unit})" if unit else ""
    return 10.0 ** e, f" (1e{e} {unit})" if unit else f" (1e{e})"


def _wrap(label, width=18):
    """A long axis name on two lines, broken after a '.' or before a ' (': in the scatter matrix
    the names of neighbouring panels would overlap."""
    if len(label) <= width:
        return label
    cuts = [i + 1 for i, ch in enumerate(label) if ch == "."] + [i for i, ch in enumerate(label) if ch == " "]
    cut = min(cuts, key=lambda i: abs(i - len(label) / 2), default=None)
    return label if cut is None else label[:cut] + "\n" + label[cut:].lstrip()


def _file(key):
    return "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in key).strip("_")
