"""Animations of a run for papers and slides: ``flexsim animate DIR --out FILE.gif|.mp4``.

The frames are the run's own geometry (DIR/geometry.bin and geometry.json, docs/outputs.md):
nothing is re-derived here.  Drawn like ``flexsim view``: the local vertical up, the orbit
direction to the left, the elastic displacements magnified ``magnify`` times, the end effector in
red.  GIF through Pillow, MP4 through Debian's ffmpeg (/usr/bin/ffmpeg)::

    flexsim.animate("out/case3", "case3.gif", magnify=10, duration=12, fps=12)

    python3 -m flexsim animate DIR --out FILE [--magnify M] [--duration S] [--fps N] [--width PX]
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

from . import _core

COLORS = {"platform": "#335", "slewing": "#1565c0", "deployable": "#2e7d32"}
WIDTHS = {"platform": 4.0, "slewing": 3.0, "deployable": 1.8}
TIP = "#e0102a"


def load(run_dir):
    """(header, frames array [F, P, 4], CSV columns, CSV data [rows, columns], run.json) of a run
    folder, refused (RuntimeError) unless its files are of one run (the check of flexsim view)."""
    _core.check_run_files(run_dir)
    with open(os.path.join(run_dir, "geometry.json")) as f:
        head = json.load(f)
    if head.get("dims", 2) != 2:   # as flexsim view: the 3D drawing is issue 26's
        raise RuntimeError(f"{os.path.join(run_dir, 'geometry.json')}: dims: {head['dims']}: a spatial run's "
                           "geometry; the animation draws planar runs (dims 2) only")
    geo = np.fromfile(os.path.join(run_dir, "geometry.bin"), dtype="<f4").reshape(head["frames"], head["points"], 4)
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        reader = csv.reader(f)
        columns = next(reader)
        data = np.array([[float(v) for v in row] for row in reader])
    with open(os.path.join(run_dir, "run.json")) as f:
        run = json.load(f)
    return head, geo, columns, data, run


def animate(run_dir, out, magnify=1.0, duration=None, fps=15, width=640, title=None):
    """Writes the animation of the run in ``run_dir`` to ``out`` (.gif or .mp4): ``duration`` wall
    seconds (default: up to 20 s, one frame per output row if fewer), ``fps`` frames a second,
    ``width`` pixels.  Returns the number of frames written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation

    ext = os.path.splitext(out)[1].lower()
    if ext not in (".gif", ".mp4"):
        raise ValueError(f"{out}: the animation is a .gif or an .mp4")
    if not 1 <= magnify <= 1000:
        raise ValueError("magnify must be in [1, 1000]")
    head, geo, columns, data, run = load(run_dir)
    times = np.asarray(head["times"])
    pick = _picked_frames(head["frames"], duration, fps)
    pts = geo[:, :, :2] + magnify * geo[:, :, 2:]          # the drawn points of every frame
    fig, ax, xlim, ylim = _figure(plt, pts[pick], width)
    members = head["members"]
    tip_point = _tip_point(members)
    lines = []
    for m in members:
        if m["kind"] in COLORS:
            (ln,) = ax.plot([], [], color=COLORS[m["kind"]], lw=WIDTHS[m["kind"]], solid_capstyle="round")
            lines.append((m, ln))
    joints = [m["offset"] for m in members if m["kind"] in ("joint", "base")]
    (jdots,) = ax.plot([], [], "s", color="#444", ms=4)
    (tdot,) = ax.plot([], [], "o", color=TIP, ms=6)
    if head.get("environment") == "orbit" and head["frame"] == "lvlh":
        _frame_arrows(ax, xlim, ylim)
    name = title or run.get("scene_name", "")
    label = fig.text(0.03, 0.94, "", fontsize=10)

    def draw(k):
        f = pick[k]
        for m, ln in lines:
            o, p = m["offset"], m["points"]
            ln.set_data(-pts[f, o:o + p, 1], pts[f, o:o + p, 0])
        jdots.set_data(-pts[f, joints, 1], pts[f, joints, 0])
        if tip_point is not None:
            tdot.set_data([-pts[f, tip_point, 1]], [pts[f, tip_point, 0]])
        label.set_text(f"{name}   t = {times[f]:7.1f} s" + (f"   deflection \u00d7{magnify:g}" if magnify > 1 else ""))
        return [ln for _, ln in lines] + [jdots, tdot, label]

    _save(animation.FuncAnimation(fig, draw, frames=len(pick), blit=False), out, ext, fps)
    plt.close(fig)
    return len(pick)


def _picked_frames(n, duration, fps):
    """The frames drawn: duration * fps of the n (at least 2), else up to 20 s of them, evenly spread."""
    count = n if duration is None else max(2, int(round(duration * fps)))
    count = min(n, count if duration is not None else min(n, 20 * fps))
    return np.unique(np.linspace(0, n - 1, count).round().astype(int))


def _figure(plt, pts, width):
    """(figure, axes, xlim, ylim) that hold the drawn points `pts` [frames, points, 2] of every
    frame: X = -y (orbit direction to the left), Y = x (local vertical up)."""
    X, Y = -pts[:, :, 1], pts[:, :, 0]
    pad = 0.08 * max(np.ptp(X), np.ptp(Y), 1.0)
    xlim, ylim = (X.min() - pad, X.max() + pad), (Y.min() - pad, Y.max() + pad)
    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])
    dpi = 100
    fig = plt.figure(figsize=(width / dpi, max(2.0, min(1.2 * width / dpi, width / dpi * aspect + 0.5))), dpi=dpi)
    ax = fig.add_axes([0.02, 0.02, 0.96, 0.88])
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for s in ax.spines.values():
        s.set_color("#ccc")
    return fig, ax, xlim, ylim


def _tip_point(members):
    """The end effector's point: the last unit's payload, else its deployable segment's tip, else
    its slewing segment's (None without units)."""
    last_unit = max(m["unit"] for m in members)
    tip = None
    for m in members:
        if m["unit"] == last_unit and m["kind"] in ("payload", "deployable", "slewing"):
            if tip is None or m["kind"] == "payload" or (m["kind"] == "deployable" and members[tip]["kind"] == "slewing"):
                tip = members.index(m)
    return members[tip]["offset"] + members[tip]["points"] - 1 if tip is not None else None


def _frame_arrows(ax, xlim, ylim):
    """The local vertical frame's fixed directions, in the lower left corner."""
    L = 0.07 * max(xlim[1] - xlim[0], ylim[1] - ylim[0])
    x0, y0 = xlim[0] + 1.3 * L, ylim[0] + 0.4 * L
    kw = dict(head_width=0.18 * L, head_length=0.25 * L, length_includes_head=True, color="#999")
    ax.arrow(x0, y0, 0, L, **kw)
    ax.text(x0 + 0.15 * L, y0 + 0.8 * L, "local\nvertical", color="#777", fontsize=7)
    ax.arrow(x0, y0, -L, 0, **kw)
    ax.text(x0 - L, y0 + 0.2 * L, "orbit", color="#777", fontsize=7)


def _save(anim, out, ext, fps):
    """Writes FILE.partial.EXT (the writers pick the format by the extension), then renames it."""
    import matplotlib
    from matplotlib import animation

    tmp = out + ".partial" + ext
    if ext == ".gif":
        anim.save(tmp, writer=animation.PillowWriter(fps=fps))
    else:
        matplotlib.rcParams["animation.ffmpeg_path"] = "/usr/bin/ffmpeg"
        anim.save(tmp, writer=animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"]))
    os.replace(tmp, out)


def main(argv=None):
    p = argparse.ArgumentParser(prog="flexsim animate", description="Writes an animation of a run folder.")
    p.add_argument("run_dir")
    p.add_argument("--out", required=True, help="FILE.gif or FILE.mp4")
    p.add_argument("--magnify", type=float, default=1.0, help="deflection magnification, 1 to 1000 (default 1)")
    p.add_argument("--duration", type=float, default=None, help="wall seconds (default: up to 20)")
    p.add_argument("--fps", type=int, default=15, help="frames a second (default 15)")
    p.add_argument("--width", type=int, default=640, help="pixels (default 640)")
    a = p.parse_args(argv)
    try:
        n = animate(a.run_dir, a.out, magnify=a.magnify, duration=a.duration, fps=a.fps, width=a.width)
    except (RuntimeError, ValueError, OSError) as e:
        print(f"flexsim animate: {e}", file=sys.stderr)
        return 2
    print(f"flexsim animate: {n} frames -> {a.out}", file=sys.stderr)
    return 0
