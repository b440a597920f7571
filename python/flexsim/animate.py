"""Animations of a run for papers and slides: ``flexsim animate DIR --out FILE.gif|.mp4``.

The frames are the run's own geometry (DIR/geometry.bin and geometry.json, docs/outputs.md):
nothing is re-derived here.  Drawn like ``flexsim view``: the local vertical up, the orbit
direction to the left, the elastic displacements magnified ``magnify`` times, the end effector in
red.  A spatial run (geometry.json ``dims: 3``): one fixed 3D view (matplotlib's mplot3d,
orthographic), the viewer's default camera (35 deg about the local vertical x, 25 deg from
above), the ground grid under the system and the frame's axes at D_1.  GIF through Pillow, MP4
through Debian's ffmpeg (/usr/bin/ffmpeg)::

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
    """(header, frames array [F, P, 2 dims], CSV columns, CSV data [rows, columns], run.json) of a run
    folder, refused (RuntimeError) unless its files are of one run (the check of flexsim view)."""
    _core.check_run_files(run_dir)
    with open(os.path.join(run_dir, "geometry.json")) as f:
        head = json.load(f)
    dims = head.get("dims", 2)
    geo = np.fromfile(os.path.join(run_dir, "geometry.bin"), dtype="<f4").reshape(head["frames"], head["points"], 2 * dims)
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
    dims = head.get("dims", 2)
    pts = geo[:, :, :dims] + magnify * geo[:, :, dims:]          # the drawn points of every frame
    if dims == 3:
        _save(_spatial(plt, animation, head, run, pts, pick, times, magnify, width, title), out, ext, fps)
        plt.close("all")
        return len(pick)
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


# the viewer's default camera (viewer/view3d.js's reset(): test_animate.py holds the two equal), in degrees:
# the azimuth about the local vertical x, the elevation
VIEW_AZIMUTH_DEG, VIEW_ELEVATION_DEG = 35.0, 25.0


def _spatial(plt, animation, head, run, pts, pick, times, magnify, width, title):
    """A spatial run's animation: a fixed orthographic 3D view of the drawn points `pts` [frames, points, 3],
    x (the local vertical) up as in the viewer; the ground grid (the y-z plane under the system, 1, 2 or
    5 x 10^k m apart) and the frame's axes at D_1."""
    members = head["members"]
    shown = pts[pick]
    lo, hi = shown.reshape(-1, 3).min(axis=0), shown.reshape(-1, 3).max(axis=0)
    centre, half = (lo + hi) / 2, max(0.55 * (hi - lo).max(), 0.5)
    dpi = 100
    fig = plt.figure(figsize=(width / dpi, 0.85 * width / dpi), dpi=dpi)
    ax = fig.add_axes([0, 0, 1, 0.92], projection="3d", proj_type="ortho")
    # matplotlib's vertical axis is its Z: plot (y, z, x) so that x is up; elev/azim as the viewer's camera
    ax.view_init(elev=VIEW_ELEVATION_DEG, azim=90 + VIEW_AZIMUTH_DEG)   # a = 0: from +z, y to the left
    P = lambda a: (a[..., 1], a[..., 2], a[..., 0])
    ax.set_xlim(centre[1] - half, centre[1] + half)
    ax.set_ylim(centre[2] - half, centre[2] + half)
    ax.set_zlim(centre[0] - half, centre[0] + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.35)   # the limits' cube fills more of the figure
    ax.set_axis_off()
    step = _grid_step(2 * half / 8)
    x0 = np.floor(lo[0] / step) * step
    ys = np.arange(np.floor(lo[1] / step), np.ceil(hi[1] / step) + 1) * step
    zs = np.arange(np.floor(lo[2] / step), np.ceil(hi[2] / step) + 1) * step
    for y in ys:
        ax.plot([y, y], [zs[0], zs[-1]], [x0, x0], color="#e3e3e3", lw=0.8)
    for z in zs:
        ax.plot([ys[0], ys[-1]], [z, z], [x0, x0], color="#e3e3e3", lw=0.8)
    L = 0.3 * half
    names = _axis_names(head)
    for i, name in enumerate(names):
        e = np.zeros(3)
        e[i] = L
        ax.plot(*[[0, v] for v in P(e)], color="#777", lw=1.5)
        ax.text(*P(1.15 * e), name, color="#555", fontsize=7)
    lines = []
    for m in members:
        if m["kind"] in COLORS:
            (ln,) = ax.plot([], [], [], color=COLORS[m["kind"]], lw=WIDTHS[m["kind"]], solid_capstyle="round")
            lines.append((m, ln))
    joints = [m["offset"] for m in members if m["kind"] in ("joint", "base")]
    (jdots,) = ax.plot([], [], [], "s", color="#444", ms=3)
    tip_point = _tip_point(members)
    (tdot,) = ax.plot([], [], [], "o", color=TIP, ms=6, zorder=10)
    name = title or run.get("scene_name", "")
    fig.text(0.03, 0.02, f"grid {step:g} {head['units']}, the y-z plane under the system; x up", fontsize=8, color="#555")
    label = fig.text(0.03, 0.94, "", fontsize=10)

    def draw(k):
        f = pick[k]
        for m, ln in lines:
            o, p = m["offset"], m["points"]
            ln.set_data_3d(*P(pts[f, o:o + p]))
        jdots.set_data_3d(*P(pts[f, joints]))
        if tip_point is not None:
            tdot.set_data_3d(*[[v] for v in P(pts[f, tip_point])])
        label.set_text(f"{name}   t = {times[f]:7.2f} s" + (f"   deflection \u00d7{magnify:g}" if magnify > 1 else ""))
        return [ln for _, ln in lines] + [jdots, tdot, label]

    return animation.FuncAnimation(fig, draw, frames=len(pick), blit=False)


def _grid_step(at_least):
    """1, 2 or 5 x 10^k, the first at least `at_least` (the viewer's niceStep)"""
    e = np.floor(np.log10(at_least))
    return next(m * 10.0 ** e for m in (1, 2, 5, 10) if m * 10.0 ** e >= at_least)


def _axis_names(head):
    """the frame's axes, as the viewer names them"""
    if head["frame"] == "lvlh":
        return ["x local vertical", "y orbit direction", "z orbit normal"]
    if head.get("environment") == "orbit":
        return ["x inertial", "y inertial", "z inertial (orbit normal)"]
    return ["x", "y", "z"]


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
