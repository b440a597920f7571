#!/usr/bin/python3
"""Draw the paper's panels (Caron et al., JGCD 1998, Figs. 4-8) from a flexsim run.

Usage:
    /usr/bin/python3 tools/plot.py RUN_DIR [--kind auto|case1|case2|maneuver|fig8|generic]
                                   [--compare RUN_DIR2] [--labels A,B] [--out OUT_DIR]

RUN_DIR holds timeseries.csv and run.json as written by `flexsim run SCENE --out RUN_DIR`.
PNG files are written to OUT_DIR (default RUN_DIR); their paths are printed on stdout.
Missing columns are skipped with a note on stderr. Exit status 2 on a missing or
malformed CSV.

Kinds:
  case1     Fig. 4: pitch, platform deflection at the base, joint deflection beta_1,
            tip deflection e_1, energy variation and energy-balance residual.
  case2     Fig. 5: end-effector x_e, y_e of RUN_DIR (flexible) against --compare (rigid).
  maneuver  Figs. 6-7: one figure of the maneuver (alpha_k, l_k, s) and one of the
            response (beta_k, e_k, pitch, platform deflection at +L/2).
  fig8      Fig. 8: control inputs u_* and vibration response (e_k, beta_k, platform
            deflection at +L/2, controlled errors err_*).
  generic   every column against time.
"""

import argparse
import csv
import json
import math
import os
import re
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

PROG = "plot.py"
ORBIT_AXIS_MIN = 0.05  # use orbits on the x axis when the run lasts longer than this
LINESTYLES = ["-", "--", ":", "-."]


def note(msg):
    print(f"{PROG}: note: {msg}", file=sys.stderr)


class InputError(Exception):
    """A missing or malformed CSV: reported with exit status 2."""


# --------------------------------------------------------------------------- reading


def read_csv(path):
    """Return (column names, dict name -> float array) from a flexsim timeseries.csv."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{path}: cannot read: {e}")
    if not rows:
        raise InputError(f"{path}: empty file (no header row)")
    names = [c.strip() for c in rows[0]]
    if "t" not in names:
        raise InputError(f"{path}: header has no 't' column (header: {','.join(names)[:200]})")
    if len(set(names)) != len(names) or any(not n for n in names):
        raise InputError(f"{path}: header has empty or duplicated column names")
    body = rows[1:]
    # A run that died while writing may leave a truncated last line: drop it with a note.
    if body and len(body[-1]) != len(names):
        note(f"{path}: last line has {len(body[-1])} fields instead of {len(names)} (dropped)")
        body = body[:-1]
    if not body:
        raise InputError(f"{path}: no data rows")
    for i, row in enumerate(body):
        if len(row) != len(names):
            raise InputError(f"{path}: line {i + 2} has {len(row)} fields, header has {len(names)}")
    try:
        values = np.array(body, dtype=float)
    except ValueError:  # find the offending cell for the message
        for i, row in enumerate(body):
            for j, cell in enumerate(row):
                try:
                    float(cell)
                except ValueError:
                    raise InputError(f"{path}: line {i + 2}, column '{names[j]}': "
                                     f"not a number: {cell!r}")
        raise InputError(f"{path}: unreadable numbers")
    return names, {n: values[:, j] for j, n in enumerate(names)}


def read_meta(run_dir):
    path = os.path.join(run_dir, "run.json")
    try:
        with open(path) as f:
            meta = json.load(f)
        if not isinstance(meta, dict):
            raise ValueError("not a JSON object")
        return meta
    except FileNotFoundError:
        note(f"{path}: not found (scene name and status unknown)")
    except (OSError, ValueError) as e:
        note(f"{path}: unreadable ({e}); scene name and status unknown")
    return {}


class Run:
    def __init__(self, run_dir, label=None):
        self.dir = run_dir
        csv = os.path.join(run_dir, "timeseries.csv")
        if not os.path.exists(csv) and os.path.exists(csv + ".partial"):
            note(f"{csv}: not found; a killed run's whole rows are in {csv}.partial (read instead)")
            csv += ".partial"
        self.names, self.data = read_csv(csv)
        self.meta = read_meta(run_dir)
        self.scene = str(self.meta.get("scene_name") or os.path.basename(os.path.abspath(run_dir)))
        self.label = label or self.scene
        # every status but completed ends the run early (docs/outputs.md): say so on the figure
        self.status = str(self.meta.get("status", "")).lower()
        self.failed = self.status in ("failed", "refused", "interrupted", "running")
        self.x = self.data["t"]

    def has(self, col):
        return col in self.data

    def t_end(self):
        t = self.data["t"]
        t = t[np.isfinite(t)]
        return float(t[-1]) if t.size else float("nan")

    def failure_text(self):
        if not self.failed:
            return ""
        kind = {"refused": "REFUSED BY THE CONTROLLER", "interrupted": "INTERRUPTED",
                "running": "UNFINISHED (killed?)"}.get(self.status, "FAILED")
        s = f"{kind} at t = {self.t_end():.6g} s"
        if self.has("orbits") and np.isfinite(self.data["orbits"]).any():
            s += f" ({self.data['orbits'][np.isfinite(self.data['orbits'])][-1]:.4g} orbit)"
        why = next((self.meta[k] for k in ("failure", "interrupted_by", "message", "error", "reason")
                    if isinstance(self.meta.get(k), str) and self.meta[k].strip()), "")
        if why:
            why = " ".join(why.split())
            s += ": " + (why if len(why) <= 80 else why[:77] + "...")
        return s


def set_time_axis(runs):
    """Choose orbits or seconds from the first run; set run.x for all. Returns the x label."""
    first = runs[0]
    use_orbits = False
    period = None
    if first.has("orbits"):
        o, t = first.data["orbits"], first.data["t"]
        ok = np.isfinite(o) & np.isfinite(t)
        if ok.any() and np.nanmax(o[ok]) - np.nanmin(o[ok]) > ORBIT_AXIS_MIN:
            use_orbits = True
            k = np.argmax(np.abs(o[ok]))
            period = t[ok][k] / o[ok][k] if o[ok][k] != 0 else None
    for r in runs:
        if not use_orbits:
            r.x = r.data["t"]
        elif r.has("orbits"):
            r.x = r.data["orbits"]
        elif period:
            note(f"{r.dir}: no 'orbits' column; time converted with the period of {first.dir}")
            r.x = r.data["t"] / period
        else:
            r.x = r.data["t"]
    return "time (orbits)" if use_orbits else "time (s)"


# --------------------------------------------------------------------------- columns

UNIT_RE = re.compile(r"^(.*)_(\d+|k)$")  # "_k": a unit-column pattern with no match


def units(run, prefix):
    """Unit numbers k for which column PREFIX_k exists, sorted."""
    ks = set()
    for n in run.names:
        m = UNIT_RE.match(n)
        if m and m.group(1) == prefix and m.group(2) != "k":
            ks.add(int(m.group(2)))
    return sorted(ks)


def unit_cols(runs, prefix):
    """Columns PREFIX_k present in any of RUNS, by unit number; ["PREFIX_k"] if none
    (the panel then notes it missing)."""
    ks = sorted(set().union(*(units(r, prefix) for r in runs)))
    return [f"{prefix}_{k}" for k in ks] or [f"{prefix}_k"]


# Every column flexsim writes (docs/outputs.md, "Columns and units"; the spatial model's too) has a
# label here; its unit is column_unit()'s, the simulation library's one rule, which
# tests/python/test_plot_labels.py checks these against on every column of every scene.
FIXED = {  # column -> (legend label, physical unit)
    "t": ("t", "s"),
    "orbits": ("t / orbital period", "orbits"),
    "r": ("orbit radius r", "m"),
    "theta": (r"true anomaly $\theta$", "rad"),
    "pitch_deg": (r"pitch $\psi$", "deg"),
    "roll_deg": ("roll", "deg"),
    "yaw_deg": ("yaw", "deg"),
    "platform_defl_plus": ("platform deflection at +L/2", "m"),
    "platform_defl_minus": ("platform deflection at -L/2", "m"),
    "platform_defl_base": ("platform deflection at base", "m"),
    "platform_defl_w_plus": ("platform deflection w at +L/2", "m"),
    "platform_defl_w_minus": ("platform deflection w at -L/2", "m"),
    "platform_defl_w_base": ("platform deflection w at base", "m"),
    "x_e": (r"$x_e$", "m"),
    "y_e": (r"$y_e$", "m"),
    "z_e": (r"$z_e$", "m"),
    "H_x": (r"angular momentum $H_x$", "kg m^2/s"),
    "H_y": (r"angular momentum $H_y$", "kg m^2/s"),
    "H_z": (r"angular momentum $H_z$", "kg m^2/s"),
    "energy": ("total energy E", "J"),
    "energy_var_pct": (r"energy variation $\Delta E/E_0$", "%"),
    "energy_residual": (r"energy residual $E-E_0-W$", "J"),
    "s": ("base position s", "m"),
    "u_pitch": (r"$u_\psi$", "N m"),
    "u_roll": (r"$u_{roll}$", "N m"),
    "u_yaw": (r"$u_{yaw}$", "N m"),
    "u_s": (r"$u_s$", "N"),
    "err_pitch_deg": (r"$e_\psi$", "deg"),
    "err_roll_deg": (r"$e_{roll}$", "deg"),
    "err_yaw_deg": (r"$e_{yaw}$", "deg"),
    "err_s": (r"$e_s$", "m"),
}
PER_UNIT = {  # prefix -> (label template, physical unit)
    "alpha_deg": (r"$\alpha_{%s}$", "deg"),
    "beta_deg": (r"$\beta_{%s}$", "deg"),
    "length": (r"$l_{%s}$", "m"),
    "tip_defl": (r"$e_{%s}$", "m"),
    "tip_defl_w": (r"$e_{w,%s}$", "m"),
    "twist_deg": (r"tip twist $\tau_{%s}(L)$", "deg"),
    "joint_x": (r"joint $x_{%s}$", "m"),
    "joint_y": (r"joint $y_{%s}$", "m"),
    "joint_z": (r"joint $z_{%s}$", "m"),
    "u_alpha": (r"$u_{\alpha,%s}$", "N m"),
    "u_length": (r"$u_{l,%s}$", "N"),
    "err_alpha_deg": (r"$e_{\alpha,%s}$", "deg"),
    "err_length": (r"$e_{l,%s}$", "m"),
}


def describe(col):
    """(legend label, physical unit) of a column; unknown columns get their raw name and no unit."""
    if col in FIXED:
        return FIXED[col]
    m = UNIT_RE.match(col)
    if m and m.group(1) in PER_UNIT:
        tmpl, u = PER_UNIT[m.group(1)]
        return tmpl % m.group(2), u
    if col.startswith(("q_", "qd_")):  # --full's coordinates and rates (their coordinate's SI unit)
        name = col.split("_", 1)[1]
        return (f"{name} rate" if col.startswith("qd_") else name), ""
    return col, ""


def length_scale(ymax):
    """Display factor and unit for a panel in metres, so small deflections read in mm/um."""
    if not np.isfinite(ymax) or ymax == 0 or ymax >= 0.1:
        return 1.0, "m"
    if ymax >= 1e-4:
        return 1e3, "mm"
    return 1e6, r"$\mu$m"


# --------------------------------------------------------------------------- axis helper


def panel(ax, runs, cols, ylabel, unit=None, deviation=False, title=None, legend="above"):
    """Plot columns COLS of every run on AX and label the axis; returns the lines drawn.

    Missing columns are noted and skipped. With one column, each run gets its own colour;
    with several, each column gets a colour and each run a line style (the second run
    dashed). With DEVIATION the first value is subtracted and quoted in the legend.
    "%k" in YLABEL becomes the unit number when a single per-unit column is present,
    else "k". Lengths in metres switch to mm or um when small. The legend is drawn when
    it says something the y label does not (several lines, DEVIATION, or LEGEND
    "always"), above the axes (clear of dense oscillations) or, with LEGEND "inside",
    inside them; never with LEGEND "none".
    """
    present = [c for c in cols if any(r.has(c) for r in runs)]
    m = UNIT_RE.match(present[0]) if len(present) == 1 else None
    ylabel = ylabel.replace("%k", m.group(2) if m else "k")
    if unit is None:
        unit = describe(cols[0])[1] if cols else ""
    series = []  # (x, y, linestyle, colour, legend label)
    for ir, run in enumerate(runs):
        for col in cols:
            if not run.has(col):
                note(f"column '{col}' not in {run.dir}/timeseries.csv (skipped)")
                continue
            y = np.array(run.data[col], dtype=float)
            name, cunit = describe(col)
            label = name
            if deviation:
                fin = y[np.isfinite(y)]
                y0 = fin[0] if fin.size else 0.0
                y = y - y0
                label = f"{name.rstrip('$')}(0)$ = {y0:.6g} {cunit}"
            if len(runs) > 1 and len(present) == 1:
                label = f"{run.label}: {label}" if deviation else run.label
            color = f"C{(ir if len(present) == 1 else present.index(col)) % 10}"
            series.append((run.x, y, LINESTYLES[ir % len(LINESTYLES)], color, label))
    scale = 1.0
    if unit == "m" and series:
        ymax = max(np.nanmax(np.abs(y)) if np.isfinite(y).any() else 0.0
                   for _, y, _, _, _ in series)
        scale, unit = length_scale(ymax)
    handles = []
    for i, (x, y, ls, color, label) in enumerate(series):
        (line,) = ax.plot(x, y * scale, ls, color=color, lw=1.1, zorder=3 - 0.01 * i,
                          marker="o" if len(x) == 1 else None, label=label)
        if len(runs) == 1 or len(present) == 1 or ls == LINESTYLES[0]:
            handles.append(line)
    if len(runs) > 1 and len(present) > 1:  # compact legend: colours = columns, styles = runs
        handles = handles[:len(present)] + [
            Line2D([], [], color="0.3", ls=LINESTYLES[ir % len(LINESTYLES)], label=r.label)
            for ir, r in enumerate(runs)]
    ax.set_ylabel(f"{ylabel} ({unit})" if unit else ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
    if not series:
        ax.text(0.5, 0.5, "not in this run: " + ", ".join(cols),
                ha="center", va="center", transform=ax.transAxes, color="0.5", wrap=True)
        ax.set_yticks([])
    elif legend != "none" and (len(series) > 1 or deviation or legend == "always"):
        if legend == "inside":
            ax.legend(handles=handles, fontsize=7, loc="best", framealpha=0.8)
        else:
            ax.legend(handles=handles, fontsize=8.5, loc="lower right",
                      bbox_to_anchor=(1.0, 1.0), ncol=legend_columns(ax, handles),
                      frameon=False, borderaxespad=0.2, handlelength=1.8, columnspacing=1.2)
    return len(series)


def legend_columns(ax, handles):
    """As many legend columns as fit in the axes' width (rough estimate of text widths)."""
    width_in = ax.get_position().width * ax.figure.get_figwidth()
    chars = max(len(re.sub(r"\\[a-zA-Z]+|[$\\{}_^]", "", h.get_label())) for h in handles)
    per_entry = 0.065 * chars + 0.45  # inches at fontsize 8.5: text plus line handle
    return max(1, min(len(handles), int(width_in / per_entry)))


def run_title(runs, what, width=100):
    """Figure title: what it shows; scene(s), integrator and rtol; failures (wrapped)."""
    head = runs[0]
    scenes = " vs ".join(dict.fromkeys(r.scene for r in runs))
    info = [str(head.meta["integrator"])] if "integrator" in head.meta else []
    if "rtol" in head.meta:
        info.append(f"rtol {head.meta['rtol']}")
    lines = [what, scenes + (f"  ({', '.join(info)})" if info else "")]
    for r in runs:
        ft = r.failure_text()
        if ft:
            lines.append(ft if r is head else f"{r.label}: {ft}")
    return "\n".join(textwrap.fill(line, width) for line in lines)


def figure(nrows, ncols, runs, xlabel, what, height=2.3, width=6.0):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows + 1.0),
                             sharex=True, squeeze=False, layout="constrained")
    title = run_title(runs, what, width=int(width * ncols * 9))
    fig.suptitle(title, fontsize=12, color="firebrick" if "FAILED" in title else "black")
    for ax in axes[-1]:
        ax.set_xlabel(xlabel)
    return fig, axes


def finish(fig, axes, runs, path):
    xs = [r.x[np.isfinite(r.x)] for r in runs]
    xs = [x for x in xs if x.size]
    if xs:
        lo, hi = min(x.min() for x in xs), max(x.max() for x in xs)
        if hi > lo:
            axes.flat[0].set_xlim(lo, hi)
    for ax in axes.flat:  # hidden unused cells of a grid
        if not ax.lines and not ax.texts and not ax.get_ylabel():
            ax.set_visible(False)
    fig.align_ylabels(axes)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------- kinds


def plot_case1(runs, xlabel, out):
    fig, ax = figure(3, 2, runs, xlabel,
                     "Fig. 4: one-unit manipulator, platform libration and vibration")
    panel(ax[0, 0], runs, ["pitch_deg"], r"pitch $\psi$")
    panel(ax[0, 1], runs, ["platform_defl_base"], "platform deflection at base")
    panel(ax[1, 0], runs, ["beta_deg_1"], r"joint deflection $\beta_1$")
    panel(ax[1, 1], runs, ["tip_defl_1"], r"tip deflection $e_1$")
    panel(ax[2, 0], runs, ["energy_var_pct"], r"energy variation $\Delta E/E_0$")
    panel(ax[2, 1], runs, ["energy_residual"], r"residual $E-E_0-W$")
    return [finish(fig, ax, runs, os.path.join(out, "case1.png"))]


def plot_case2(runs, xlabel, out):
    if len(runs) < 2:
        note("case2 without --compare: only the flexible run is drawn")
    fig, ax = figure(2, 1, runs, xlabel,
                     "Fig. 5: end-effector position, flexible vs rigid manipulator",
                     height=3.0, width=9.0)
    panel(ax[0, 0], runs, ["x_e"], r"$x_e - x_e(0)$", deviation=True)
    panel(ax[1, 0], runs, ["y_e"], r"$y_e - y_e(0)$", deviation=True)
    return [finish(fig, ax, runs, os.path.join(out, "case2.png"))]


def plot_maneuver(runs, xlabel, out):
    fig, ax = figure(3, 1, runs, xlabel, "Maneuver (Figs. 6a/7a): specified coordinates",
                     width=8.0)
    panel(ax[0, 0], runs, unit_cols(runs, "alpha_deg"), r"slew angle $\alpha_{%k}$")
    panel(ax[1, 0], runs, unit_cols(runs, "length"), r"unit length $l_{%k}$")
    panel(ax[2, 0], runs, ["s"], "base position s")
    paths = [finish(fig, ax, runs, os.path.join(out, "maneuver_motion.png"))]

    fig, ax = figure(2, 2, runs, xlabel, "Response (Figs. 6b/7b)")
    panel(ax[0, 0], runs, unit_cols(runs, "beta_deg"), r"joint deflection $\beta_{%k}$")
    panel(ax[0, 1], runs, unit_cols(runs, "tip_defl"), r"tip deflection $e_{%k}$")
    panel(ax[1, 0], runs, ["pitch_deg"], r"pitch $\psi$")
    panel(ax[1, 1], runs, ["platform_defl_plus"], "platform deflection at +L/2")
    paths.append(finish(fig, ax, runs, os.path.join(out, "maneuver_response.png")))
    return paths


def columns_matching(runs, pattern):
    """Columns of any run whose name matches PATTERN, in the first run's order."""
    names = list(dict.fromkeys(n for r in runs for n in r.names))
    return [n for n in names if re.match(pattern, n)]


def plot_fig8(runs, xlabel, out):
    groups = [(["u_pitch"], r"attitude torque $u_\psi$", "N m"),
              (unit_cols(runs, "u_alpha"), r"joint torque $u_{\alpha,%k}$", "N m"),
              (unit_cols(runs, "u_length"), r"deployment force $u_{l,%k}$", "N")]
    if any(r.has("u_s") for r in runs):
        groups.append((["u_s"], r"base force $u_s$", "N"))
    others = columns_matching(runs, r"^u_(?!pitch$|s$|alpha_\d+$|length_\d+$)")
    if others:
        groups.append((others, "other control inputs", ""))
    fig, ax = figure(len(groups), 1, runs, xlabel, "Fig. 8a: FLT control inputs", width=8.0)
    for a, (cols, lab, unit) in zip(ax[:, 0], groups):
        panel(a, runs, cols, lab, unit=unit)
    paths = [finish(fig, ax, runs, os.path.join(out, "fig8_control.png"))]

    err_ang = columns_matching(runs, r"^err_(pitch_deg|alpha_deg_\d+)$") or \
        ["err_pitch_deg", "err_alpha_deg_k"]
    err_len = columns_matching(runs, r"^err_(length_\d+|s)$") or ["err_length_k"]
    fig, ax = figure(3, 2, runs, xlabel, "Fig. 8b: vibration response under FLT control")
    panel(ax[0, 0], runs, unit_cols(runs, "tip_defl"), r"tip deflection $e_{%k}$")
    panel(ax[0, 1], runs, unit_cols(runs, "beta_deg"), r"joint deflection $\beta_{%k}$")
    panel(ax[1, 0], runs, ["platform_defl_plus"], "platform deflection at +L/2")
    panel(ax[1, 1], runs, ["pitch_deg"], r"pitch $\psi$")
    panel(ax[2, 0], runs, err_ang, r"angle errors $q_d-q_c$", unit="deg", legend="always")
    panel(ax[2, 1], runs, err_len, r"length/position errors $q_d-q_c$", unit="m",
          legend="always")
    paths.append(finish(fig, ax, runs, os.path.join(out, "fig8_response.png")))
    return paths


def plot_generic(runs, xlabel, out):
    r = runs[0]
    skip = {"t", "orbits"} if xlabel.startswith("time (orbits") else {"t"}
    cols = [n for n in r.names if n not in skip]
    if not cols:
        note(f"{r.dir}: only a time column")
        cols = ["t"]
    ncols = 3 if len(cols) > 4 else min(2, len(cols))
    nrows = math.ceil(len(cols) / ncols)
    what = "All outputs"
    if len(runs) > 1:  # one key for the whole grid, in the title
        styles = ["blue solid", "orange dashed", "green dotted", "red dash-dot"]
        what += " — " + ", ".join(f"{r.label}: {styles[i % 4]}" for i, r in enumerate(runs))
    fig, ax = figure(nrows, ncols, runs, xlabel, what, height=2.0, width=4.6)
    for a, col in zip(ax.flat, cols):
        label, unit = describe(col)
        panel(a, runs, [col], label, unit=unit, legend="none")
        a.set_title(col, fontsize=9, family="monospace")
    for a in ax.flat[len(cols):]:
        a.set_visible(False)

    # with hidden cells, the last visible axis of each column carries the x label
    for j in range(ncols):
        vis = [ax[i, j] for i in range(nrows) if ax[i, j].get_visible()]
        if vis:
            vis[-1].set_xlabel(xlabel)
            vis[-1].xaxis.set_tick_params(labelbottom=True)
    return [finish(fig, ax, runs, os.path.join(out, "generic.png"))]


KINDS = {"case1": plot_case1, "case2": plot_case2, "maneuver": plot_maneuver,
         "fig8": plot_fig8, "generic": plot_generic}


def auto_kind(scene):
    s = scene.lower()
    for prefix, kind in (("case1", "case1"), ("case2", "case2"), ("case3", "maneuver"),
                         ("case4", "maneuver"), ("fig8", "fig8")):
        if s.startswith(prefix):
            return kind
    return "generic"


# --------------------------------------------------------------------------- main


def main(argv=None):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir")
    p.add_argument("--kind", default="auto", choices=["auto"] + list(KINDS))
    p.add_argument("--compare", metavar="RUN_DIR2")
    p.add_argument("--labels", metavar="A,B", help="legend labels of RUN_DIR and RUN_DIR2")
    p.add_argument("--out", metavar="OUT_DIR", help="output folder (default RUN_DIR)")
    a = p.parse_args(argv)

    try:
        runs = [Run(a.run_dir)]
        if a.compare:
            runs.append(Run(a.compare))
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2

    kind = a.kind if a.kind != "auto" else auto_kind(runs[0].scene)
    if a.labels:
        labels = [s.strip() for s in a.labels.split(",")]
    elif kind == "case2":
        labels = ["flexible", "rigid"]
    else:
        labels = [r.scene for r in runs]
        if len(runs) > 1 and labels[0] == labels[1]:
            labels = [os.path.basename(os.path.abspath(r.dir)) for r in runs]
    for r, lab in zip(runs, labels):
        if lab:
            r.label = lab

    out = a.out or a.run_dir
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        print(f"{PROG}: error: cannot create {out}: {e}", file=sys.stderr)
        return 1
    xlabel = set_time_axis(runs)
    for path in KINDS[kind](runs, xlabel, out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
