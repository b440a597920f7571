#!/usr/bin/python3
"""`flexsim view` in a real browser: Debian's chromium, headless, driven over the DevTools
protocol on a pipe (tests/devtools.py, the harness tests/viewer3d_test.py shares).

    /usr/bin/python3 tests/viewer_test.py FLEXSIM_BINARY SOURCE_DIR [--keep DIR] [--screenshot PNG]

On a short run of case 1 (600 s): the page loads without console errors or exceptions; at t = 0
the drawn tip of the last unit is where the CSV's x_e, y_e put it (the pixel at the page's own
transform of that point, zoomed to 40 px/m, has the tip's colour, one 14 px away has not); scrubbing to the end
changes the picture (and the tip is where the CSV's last row puts it); play advances time.  The
frame rate while playing is printed as a benchmark figure (not asserted).  Each scenario is a function,
called in turn by main() on one browser tab (Test).

Runs still going or killed (run.json says running; geometry.bin.partial, timeseries.csv.partial):
a run SIGKILLed after some frames is drawn up to its last whole frame that has its row (counted
here from the files' sizes and lines), its page says so and goes beside the folder, which stays
as it was; the same run with its last frame cut in half and half a row appended is drawn to the
frame before; a run viewed again and again while it runs is drawn so far each time, and ends
with the files of an undisturbed run, byte for byte; once it has ended, its DIR.view.html leads
to DIR/view.html.

The subtitle and table say the step control that applies: rtol for a bdf run, "fixed step of at
most 0.008 s" and max_step (no rtol) for an exp-adams one.  The table's numbers are run.json's to
6 significant digits.  Every column's plot names both axes with their units (docs/outputs.md's
table, which tests/python/test_simulation.py checks against column_unit) and labels at least three
ticks on each, 1, 2 or 5 x 10^k apart on linear scales, and the cursor's dot is where those ticks
put the CSV's value at the cursor's time.  A partial page's table gives its last frame's time as
t_reached; a followed page's grows with its frames.  The grid: its axes named in metres,
and each labelled line drawn (a grid-coloured pixel) where the label's value falls at the scale
and place measured from two CSV points drawn where the page puts them (the tip and the joint).

flexsim view --follow on a real run of case 1 (8000 s, about 10 s of wall time): the open page
reloads itself with more frames, keeping its magnification, plots and newest frame (polled, 60 s
deadlines), and when the run ends the follower exits 0 and the page lands on the finished run's,
byte for byte what flexsim view writes of it; a second follower stopped by SIGINT (exit 130), a
page whose follower stopped without a word (written 60 s back) and a killed run (exit 1) each
leave a page that says why and does not reload.
"""
import csv
import json
import math
import re
import shutil
import signal
import subprocess
import time

from devtools import (console_errors, frame_bytes, frame_rate, killed_run_folder, main, near, png_pixels, scene_rect,
                      tip_disc_check, whole_rows)


def in_lvlh(row, x, y):   # a point of the CSV in F_1 (x_e, y_e; joint_x_k, joint_y_k), turned by the pitch into the local vertical frame
    p = math.radians(float(row["pitch_deg"]))
    xe, ye = float(row[x]), float(row[y])
    return math.cos(p) * xe - math.sin(p) * ye, math.sin(p) * xe + math.cos(p) * ye


def tip_in_lvlh(row):
    return in_lvlh(row, "x_e", "y_e")


def tip_pixel_check(t, row, label):
    # zoomed to 40 px/m about the CSV's tip: the tip's disc (5 px) then bounds the error at
    # 0.12 m, the 14 px test at 0.35 m (a tip drawn without its 1 m deflection would be 40 px off)
    x, y = tip_in_lvlh(row)
    tip_disc_check(t, (x, y), label)
    drawn = t.js("flexsimView.tipWorld()")
    t.check(math.hypot(drawn[0] - x, drawn[1] - y) < 1e-4,
            f"{label}: the drawn tip {drawn} is the CSV's within 1e-4 m (float32 geometry)")
    t.js("flexsimView.fit()")


def case1_page(t):
    """A short run of case 1 viewed: the page holds its frames; the tip at t = 0 is the CSV's."""
    run = t.tmp / "case1"
    t.flexsim("run", t.case1, "--t-end", "600", "--out", run, "--force", check=True, stderr=subprocess.DEVNULL)
    t.flexsim("view", run, check=True, stderr=subprocess.DEVNULL)
    with open(run / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    page = run / "view.html"
    print(f"view.html: {page.stat().st_size / 1e6:.2f} MB, {len(rows)} frames")
    t.navigate(page)
    t.check(t.js("flexsimView.frames") == len(rows), f"the page holds the run's {len(rows)} frames")
    tip_pixel_check(t, rows[0], "t = 0")
    return run, rows


def subtitle_check(t, label, want, not_want, rows_want, rows_not):
    sub = t.js("document.getElementById('subtitle').textContent")
    keys = t.js("[...document.querySelectorAll('#metatable tr')].map((r) => r.cells[0].textContent)")
    t.check(want in sub and not_want not in sub, f"{label}: the subtitle says {want!r}, not {not_want!r}: {sub!r}")
    t.check(all(k in keys for k in rows_want) and not any(k in keys for k in rows_not),
            f"{label}: the table shows {rows_want}, not {rows_not}: {keys}")


def step_control(t, run):
    """The subtitle and table say the step control that applies: rtol for bdf, the step for exp-adams."""
    run_json = json.loads((run / "run.json").read_text())
    t.check(run_json["integrator"] == "bdf" and run_json["max_step"] == 0, "case 1 runs bdf without a max_step")
    subtitle_check(t, "bdf", f"bdf, rtol {run_json['rtol']:g},", "fixed step", ["rtol"], ["max_step"])
    # exp-adams takes fixed steps (docs/numerics.md): its max_step is its step, it has no tolerance
    ea = t.tmp / "exp_adams"
    t.flexsim("run", t.case1, "--t-end", "100", "--integrator", "exp-adams", "--max-step", "0.008", "--out", ea,
              check=True, stderr=subprocess.DEVNULL)
    t.flexsim("view", ea, check=True, stderr=subprocess.DEVNULL)
    t.navigate(ea / "view.html")
    subtitle_check(t, "exp-adams", "exp-adams, fixed step of at most 0.008 s,", "rtol", ["max_step"], ["rtol"])
    t.navigate(run / "view.html")


def number(text):   # a label's value, or None if it is not a plain number
    try:
        return float(text)
    except ValueError:
        return None


def scene_box(t):   # the picture's canvas: page left and top of its content, its width and height
    return t.js("(() => { const c = document.getElementById('scene'), r = c.getBoundingClientRect();"
                " return [r.left + c.clientLeft, r.top + c.clientTop, c.width, c.height]; })()")


def grid(t, rows):
    """The grid: its axes named in metres, and each labelled line drawn (a grid-coloured pixel) where the
    label's value falls at the scale and place measured from two CSV points drawn where the page puts them."""
    tip, joint = tip_in_lvlh(rows[0]), in_lvlh(rows[0], "joint_x_1", "joint_y_1")
    t.js("flexsimView.setFrame(0); flexsimView.fit(); window.__texts = []; flexsimView.fit()")
    tp, jp = t.js(f"flexsimView.worldToPage({tip[0]}, {tip[1]})"), t.js(f"flexsimView.worldToPage({joint[0]}, {joint[1]})")
    t.check(near(t.pixel_at(*tp), t.tip_color()) and near(t.pixel_at(*jp), (0x44, 0x44, 0x44)),
            f"the whole-run view: the CSV's tip and joint are drawn at {tp} and {jp} (red, dark grey)")
    ppm = math.hypot(tp[0] - jp[0], tp[1] - jp[1]) / math.hypot(tip[0] - joint[0], tip[1] - joint[1])
    texts = t.js("window.__texts")
    c0 = scene_box(t)
    titles = [s for s, *_ in texts if "(m)" in s]
    t.check(any(s.startswith("\u2191 x (m), local vertical") for s in titles) and
            any(s.startswith("\u2190 y (m), orbit direction") for s in titles),
            f"the axes are named, in metres, as geometry.json's lvlh frame is: {titles}")
    step = t.js("flexsimView.gridStep")
    t.check(any(s.endswith(f"grid {step:g} m") for s in titles) and 60 <= step * ppm < 150,
            f"the grid's step, {step:g} m, is said and is {step * ppm:.0f} px at the {ppm:.2f} px/m of the drawn points")
    # a label is drawn 1.5 px above (x) or right of (y) its line, on the left and bottom edges
    left = [(number(s), round(y + 1.5)) for s, x, y, a in texts if x == 3 and number(s) is not None]
    bottom = [(number(s), round(x - 2.5)) for s, x, y, a in texts if y == c0[3] - 4 and number(s) is not None]
    t.check(len(left) >= 3 and len(bottom) >= 3, f"{len(left)} labels of x on the left edge, {len(bottom)} of y at the bottom")
    lines = {(0xe3, 0xe3, 0xe3), (0xc4, 0xc4, 0xc4)}
    tp0 = t.js(f"flexsimView.worldToCanvas({tip[0]}, {tip[1]})")
    bad = []
    for v, row in left:   # the line labelled x = v: where the drawn points put x = v (ppm from the tip), drawn there
        want = tp0[1] - (v - tip[0]) * ppm
        line = t.pixel_at(c0[0] + 40, c0[1] + row)
        if abs(row + 0.5 - want) > 1.5 or line not in lines:
            bad.append(("x", v, row, round(want, 1), line))
    for v, col in bottom:
        want = tp0[0] - (v - tip[1]) * ppm
        line = t.pixel_at(c0[0] + col, c0[1] + c0[3] - 36)
        if abs(col + 0.5 - want) > 1.5 or line not in lines:
            bad.append(("y", v, col, round(want, 1), line))
    t.check(not bad, f"each labelled grid line is drawn at its coordinate (within 1.5 px) in metres: {bad}")
    between = t.pixel_at(c0[0] + 40, c0[1] + left[-1][1] + round(step * ppm / 2))   # below the top line
    t.check(between == (255, 255, 255), f"half a step from a grid line, the background: {between}")


def documented_units(src):
    """docs/outputs.md's table of the columns' units (tests/python/test_simulation.py checks it against
    column_unit, the C++ rule the page's units come from), k = 1, 2, ... read as the unit numbers 1 to 5"""
    text = (src / "docs" / "outputs.md").read_text().split("### Columns and units", 1)[1]
    units = {}
    for cells in re.findall(r"^\| (.+) \| (.+) \|$", text.split("\n## ", 1)[0], re.M)[1:]:
        for name in re.findall(r"`(\w+)`", cells[0]):
            for k in "12345":
                units[name.replace("_k", "_" + k)] = cells[1]
    return units


def linear_fit(pairs):   # (value, pixel) pairs -> pixel = a + b value, and the largest residual (px)
    n = len(pairs)
    mv, mp = sum(v for v, _ in pairs) / n, sum(p for _, p in pairs) / n
    b = sum((v - mv) * (p - mp) for v, p in pairs) / sum((v - mv) ** 2 for v, _ in pairs)
    a = mp - b * mv
    return a, b, max(abs(a + b * v - p) for v, p in pairs)


def tick_problems(values):   # what is wrong with a scale's tick values: too few, uneven, or not 1, 2, 5 x 10^k apart
    if len(values) < 3:
        return f"{len(values)} ticks"
    steps = [b - a for a, b in zip(values, values[1:])]
    step = steps[0]
    mantissa = step / 10 ** math.floor(math.log10(step) + 1e-9) if step > 0 else 0
    if any(abs(d - step) > 1e-6 * step for d in steps) or not any(abs(mantissa - m) < 1e-6 for m in (1, 2, 5)):
        return f"steps {steps}"
    return ""


def plot_axes(t, name, unit, row, frame):
    """One plot of column `name`: both axes titled with their units, at least three numeric ticks on each,
    1, 2 or 5 x 10^k apart and drawn where their values fall, which the cursor at the CSV's (t, value) of
    `frame` (row) shows: its dot is where the ticks put that point.  What is wrong, or ""."""
    t.js(f"window.__plotTexts = []; flexsimView.setPlots([{json.dumps(name)}]); flexsimView.setFrame({frame})")
    texts = [(s, x, y, a) for c, s, x, y, a in t.js("window.__plotTexts") if c == name]
    titles = [s for s, x, y, a in texts if number(s) is None]
    # NAME (UNIT), or NAME - (OFFSET) (UNIT) for a column drawn less a round offset (r, energy)
    title = [m for s in titles for m in [re.fullmatch(re.escape(name) + r"(?: - \((\S+)\))?" +
                                                     (re.escape(f" ({unit})") if unit else ""), s)] if m]
    if not title or "t (s)" not in titles:
        return f"axis titles {titles}, not {name!r} ({unit}) and 't (s)'"
    offset = float(title[0].group(1) or 0)
    ys = sorted((number(s), y) for s, x, y, a in texts if a == "right" and number(s) is not None)
    xs = sorted((number(s), x) for s, x, y, a in texts if a == "center" and number(s) is not None)
    wrong = tick_problems([v for v, _ in ys]) or tick_problems([v for v, _ in xs])
    if wrong:
        return f"ticks: {wrong}: {ys} {xs}"
    (ay, by, ry), (ax, bx, rx) = linear_fit(ys), linear_fit(xs)
    if ry > 0.01 or rx > 0.01 or not by < 0 < bx:
        return f"tick labels not on linear scales ({ry:.3g}, {rx:.3g} px off): {ys} {xs}"
    left, top = t.js(f"(() => {{ const c = document.querySelector('canvas[data-column={json.dumps(name)}]'), "
                     "r = c.getBoundingClientRect(); return [r.left + c.clientLeft, r.top + c.clientTop]; })()")
    px, py = left + ax + bx * float(row["t"]), top + ay + by * (float(row[name]) - offset)
    # the dot (3 px radius) in the page's column 2 px right of the cursor's line: its red pixels centred on py
    red, x = t.tip_color(), round(px + 2)
    column = [c[0] for c in png_pixels(t.screenshot(x, round(py) - 15, 1, 31))[2]]
    reds = [round(py) - 15 + i for i, c in enumerate(column) if near(c, red, 80)]
    beside = png_pixels(t.screenshot(x + 5, round(py) - 15, 1, 31))[2]
    if not reds or abs(sum(reds) / len(reds) + 0.5 - py) > 1.5 or any(near(c[0], red, 80) for c in beside):
        return f"the cursor's dot is not where the ticks put (t, {name}) = ({row['t']}, {row[name]}): at {py:.1f} px, red at {reds}"
    return ""


def plots(t, rows):
    """Every column's plot: axes with units and tick values (plot_axes)."""
    units = documented_units(t.src)
    columns = [c for c in t.js("flexsimView.columns") if c != "t"]
    t.check(all(c in units for c in columns), f"every column of case 1 has a unit: {[c for c in columns if c not in units]}")
    frame = round(len(rows) * 0.37)
    bad = {c: w for c in columns for w in [plot_axes(t, c, units.get(c, ""), rows[frame], frame)] if w}
    t.check(not bad, f"the plots of {len(columns)} columns: axes titled with their units ('t (s)', e.g. 'pitch_deg (deg)'), "
                     f"3 or more ticks a axis at 1, 2, 5 x 10^k, drawn where their values are: {bad}")
    t.navigate(t.tmp / "case1" / "view.html")   # its default plots again


def significant_digits(text):   # of a plain or exponent number's text
    mantissa = re.sub(r"[eE].*", "", text.lstrip("-")).replace(".", "").lstrip("0")
    return len(mantissa.rstrip("0")) if "." not in text else len(mantissa)


def table_cells(t):
    return dict(t.js("[...document.querySelectorAll('#metatable tr')].map((r) => [r.cells[0].textContent, r.cells[1].textContent])"))


def table(t, run):
    """The table's numbers: run.json's, to 6 significant digits (integers as they are)."""
    run_json = json.loads((run / "run.json").read_text())
    cells = table_cells(t)
    numeric = {k: v for k, v in cells.items() if isinstance(run_json.get(k), (int, float)) and not isinstance(run_json[k], bool)}
    bad = {k: v for k, v in numeric.items()
           if number(v) is None or significant_digits(v) > 6 or
           (number(v) != float(f"{run_json[k]:.6g}") if isinstance(run_json[k], float) else v != str(run_json[k]))}
    t.check(len(numeric) >= 8 and "wall_time_s" in numeric and "max_abs_energy_residual_J" in numeric and not bad,
            f"the table's {len(numeric)} numbers are run.json's to 6 significant digits: {bad or numeric}")


def scrub_and_play(t, rows, shot):
    """Scrubbing to the end changes the picture, the tip is the CSV's last; play advances time; the frame
    rate while playing is printed (a benchmark figure, not a timed test); --screenshot's picture."""
    rect = scene_rect(t)
    first = t.screenshot(*rect)
    t.js("flexsimView.setFrame(flexsimView.frames - 1)")
    t.check(t.js("flexsimView.time") == float(rows[-1]["t"]), "scrubbed to the last frame")
    t.check(t.screenshot(*rect) != first, "scrubbing to the end changes the picture")
    tip_pixel_check(t, rows[-1], "the end")
    t.js("flexsimView.setFrame(0)")
    t.js("flexsimView.setSpeed(10); flexsimView.play()")
    time.sleep(0.5)
    t1 = t.js("flexsimView.time")
    t.check(t.js("flexsimView.playing") and t1 > 0, f"play advances time: t = {t1} s after 0.5 s at 10x")
    rate = frame_rate(t)
    print(f"BENCHMARK viewer frame rate, case 1 ({t.js('flexsimView.points')} points a frame): "
          f"{rate:.1f} frames/s headless")
    if shot:
        t.js("flexsimView.setFrame(Math.round(flexsimView.frames * 0.3)); flexsimView.setMagnification(20)")
        t.save_screenshot(shot)


def folder_state(d):
    return sorted((p.name, p.stat().st_size, p.stat().st_mtime_ns) for p in d.iterdir())


def t_reached_check(t, label, t_last):
    """a partial page's table: t_reached is its last whole frame's time, not run.json's (its last checkpoint's)"""
    cell = table_cells(t).get("t_reached", "")
    t.check(cell.startswith(f"{t_last:g} (the last whole frame so far"),
            f"{label}: the table's t_reached is the last frame's, {t_last:g} s: {cell!r}")


def view_partial(t, d, label, expect_frames, expect_rows):
    """flexsim view on a partial run: exit 0, partial on stdout, the page beside the folder,
    drawing `expect_frames` frames, the last at the tip of expect_rows[-1]."""
    before = folder_state(d)
    r = t.flexsim("view", d, capture_output=True, text=True)
    page = d.parent / (d.name + ".view.html")
    t.check(r.returncode == 0 and "partial" in r.stdout and "killed" in r.stdout,
            f"{label}: flexsim view exits 0 and says on stdout the run is partial: {r.stdout.strip()!r} {r.stderr.strip()!r}")
    t.check(folder_state(d) == before and page.exists(),
            f"{label}: nothing written into the run folder; the page is {page.name} beside it")
    t.navigate(page)
    t.check(t.js("flexsimView.partial") is True and t.js("flexsimView.frames") == expect_frames,
            f"{label}: the page holds the {expect_frames} whole frames with their rows: {t.js('flexsimView.frames')}")
    note = t.js("document.getElementById('partial').hidden ? '' : document.getElementById('partial').textContent")
    t_last = float(expect_rows[-1]["t"])
    t.check("Partial run" in note and "still going or was killed" in note and f"t = {t_last:g} s" in note,
            f"{label}: the page says plainly it is partial, to t = {t_last:g} s: {note!r}")
    t_reached_check(t, label, t_last)
    t.js("flexsimView.setFrame(flexsimView.frames - 1)")
    t.check(t.js("flexsimView.time") == t_last, f"{label}: its last frame is at the last row's t = {t_last:g} s")
    tip_pixel_check(t, expect_rows[-1], f"{label}, the last frame")


def killed_run(t):
    """A run SIGKILLed after some frames: drawn to its last whole frame with its row; the same with its last
    frame cut in half and half a row appended: to the frame before.  Returns the folder and its frames."""
    killed = t.tmp / "killed"
    # no --checkpoint-every: geometry.json counts the first frame only, the frames follow in 64 KiB of rows
    rows_k, frames_k = killed_run_folder(t, t.case1, killed, 200)
    t.check(json.loads((killed / "run.json").read_text())["status"] == "running" and
            json.loads((killed / "geometry.json").read_text())["frames"] < frames_k,
            f"killed: run.json says running, its header counts fewer frames than the {frames_k} written")
    view_partial(t, killed, "killed", frames_k, rows_k[:frames_k])
    cut = t.tmp / "cut"
    shutil.copytree(killed, cut)
    with open(cut / "geometry.bin.partial", "r+b") as f:
        f.truncate((frames_k - 1) * frame_bytes(cut) + frame_bytes(cut) // 2)
    with open(cut / "timeseries.csv.partial", "a") as f:
        f.write("123456,0.5")
    view_partial(t, cut, "a half frame and a half row", frames_k - 1, rows_k[:frames_k - 1])
    return killed, frames_k


def view_while_running(t, live):
    """flexsim view again and again while a run goes on: its frames so far each time (beyond its header's
    first one).  Returns the frames seen, the last partial page's and whether a view found the run ended."""
    proc = subprocess.Popen([str(t.exe), "run", t.case1, "--t-end", "2000", "--out", str(live)], stderr=subprocess.DEVNULL)
    seen = []
    last_page = None   # the frames of the last live.view.html written (a view that read the run as partial)
    overtaken = False  # a view that found the run ended: live.view.html then leads to live/view.html
    while proc.poll() is None:
        try:
            started = (live / "run.json").exists() and whole_rows(live)
        except FileNotFoundError:   # the run ended between the two: its rows are timeseries.csv now
            started = False
        if started:
            r = t.flexsim("view", live, capture_output=True, text=True)
            frames_said = int(r.stdout.split(" frames")[0].rsplit(" ", 1)[1]) if "partial" in r.stdout else None
            if frames_said is not None:   # also a view that the run's end overtook: its page is the newest
                last_page = frames_said
            overtaken = overtaken or "now leads to" in r.stdout
            if proc.poll() is None:   # still running when the view ended
                t.check(r.returncode == 0 and frames_said is not None and r.stderr.strip() == str(live) + ".view.html",
                        f"live: flexsim view while running: {r.stdout.strip()!r} {r.stderr.strip()!r}")
                if frames_said is not None:
                    seen.append(frames_said)
        time.sleep(0.2)
    t.check(proc.returncode == 0 and len(seen) >= 2 and seen == sorted(seen) and seen[-1] > 1,
            f"live: viewed {len(seen)} times while running, frames {seen} so far each time")
    return last_page, overtaken


def live_run(t):
    """A run viewed while it runs is undisturbed (its files an undisturbed run's, byte for byte), its last page
    drawn so far; once it has ended, flexsim view makes DIR.view.html lead to DIR/view.html."""
    live, ref = t.tmp / "live", t.tmp / "live_ref"
    last_page, overtaken = view_while_running(t, live)
    t.flexsim("run", t.case1, "--t-end", "2000", "--out", ref, check=True, stderr=subprocess.DEVNULL)
    for name in ("timeseries.csv", "geometry.bin", "geometry.json"):
        t.check((live / name).read_bytes() == (ref / name).read_bytes(), f"live: its {name} is an undisturbed run's, byte for byte")
    with open(ref / "timeseries.csv") as f:
        rows_ref = list(csv.DictReader(f))
    t.navigate(live.parent / "live.view.html")
    if overtaken:   # the last view read the run ended, wrote its page and made live.view.html lead there
        n = t.poll("location.pathname.endsWith('/live/view.html') && window.flexsimView && flexsimView.partial === false"
                   " && flexsimView.frames", 30, "live: live.view.html leads to live/view.html")
        t.check(n == len(rows_ref), f"live: a view found the run ended: live.view.html leads to its page, {len(rows_ref)} frames: {n}")
    else:
        n = t.js("flexsimView.frames")
        t.check(t.js("flexsimView.partial") is True and n == last_page,
                f"live: the last page written while running holds {last_page} frames: {n}")
    t.js("flexsimView.setFrame(flexsimView.frames - 1)")
    tip_pixel_check(t, rows_ref[n - 1], "live, the last frame of the last page")
    # the page of the run while it ran, once the run has ended: flexsim view replaces it by one that leads to the run's own
    r = t.flexsim("view", live, capture_output=True, text=True)
    t.check(r.returncode == 0 and f"{live}.view.html: the page of the run while it ran, now leads to {live}/view.html" in r.stdout,
            f"ended: flexsim view of the finished run says the page beside it now leads to its own: {r.stdout.strip()!r}")
    t.navigate(live.parent / "live.view.html")
    here = t.poll("location.pathname.endsWith('/live/view.html') && window.flexsimView && flexsimView.partial === false"
                  " && flexsimView.frames", 30, "ended: live.view.html leads to live/view.html")
    t.check(here == len(rows_ref), f"ended: live.view.html leads to the finished run's page, {len(rows_ref)} frames: {here}")


def start_following(t, follow):
    """A real run of case 1 (8000 s, about 10 s of wall time: some rewrites of the page at 2 s) and two followers
    of it; the second (--out b.html) stopped by SIGINT: exit 130, said.  Returns the run and the first follower."""
    proc = subprocess.Popen([str(t.exe), "run", t.case1, "--t-end", "8000", "--out", str(follow)], stderr=subprocess.DEVNULL)
    end = time.time() + 60
    while not (follow / "run.json").exists() and time.time() < end:
        time.sleep(0.05)
    fa = subprocess.Popen([str(t.exe), "view", "--follow", str(follow)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    fb = subprocess.Popen([str(t.exe), "view", "--follow", str(follow), "--out", str(t.tmp / "b.html")],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    end = time.time() + 60
    while not ((t.tmp / "follow.view.html").exists() and (t.tmp / "b.html").exists()) and time.time() < end:
        time.sleep(0.05)
    fb.send_signal(signal.SIGINT)   # this test's own follower, by its pid
    out_b, _ = fb.communicate(timeout=60)
    t.check(fb.returncode == 130 and "following stopped by SIGINT" in out_b and "no longer reloads" in out_b,
            f"follow, Ctrl-C: exit 130, said on stdout: {fb.returncode} {out_b.strip()!r}")
    return proc, fa


def follow_run(t):
    """flexsim view --follow: the open page reloads itself with more frames, keeping its magnification, plots and
    newest frame, its table's t_reached growing with them (polled, 60 s deadlines); when the run ends the follower
    exits 0 and the page lands on the finished run's, byte for byte what flexsim view writes of it."""
    follow, live_page = t.tmp / "follow", t.tmp / "follow.view.html"
    proc, fa = start_following(t, follow)
    t.navigate(live_page)
    t.check(t.js("flexsimView.following") is True and t.js("flexsimView.frame") == t.js("flexsimView.frames") - 1,
            "follow: the page follows the run, at its newest frame")
    n0, reached0 = t.js("flexsimView.frames"), table_cells(t).get("t_reached", "")
    t.js("flexsimView.setMagnification(20); flexsimView.setPlots(['pitch_deg', 'beta_deg_1']); flexsimView.saveState();"
         " window.__notReloaded = true")
    n1 = t.poll("window.__notReloaded === undefined && window.flexsimView && flexsimView.frames", 60, "follow: a reload")
    reached1 = table_cells(t).get("t_reached", "") if n1 else ""
    if n1:
        t.check(n1 > n0 and t.js("flexsimView.magnification") == 20 and t.js("flexsimView.plots") == ["pitch_deg", "beta_deg_1"]
                and t.js("flexsimView.frame") == n1 - 1,
                f"follow: reloaded by itself with more frames ({n0} -> {n1}), the magnification, plots and newest frame kept")
    out_a, err_a = fa.communicate(timeout=300)
    proc.wait()
    t.check(fa.returncode == 0 and "following: " in out_a and "the run has ended (completed" in out_a and
            f"{live_page} leads there" in out_a and err_a.strip() == f"{follow}/view.html",
            f"follow: exit 0 when the run ended, said on stdout: {fa.returncode} {out_a.strip()!r} {err_a.strip()!r}")
    with open(follow / "timeseries.csv") as f:
        final = list(csv.DictReader(f))
    # t_reached as it grew: the time of each page's last frame (the finished run's rows n0 and n1)
    want = [f"{float(final[n - 1]['t']):g} (the last whole frame so far" for n in (n0, n1 or n0 + 1)]
    t.check(reached0.startswith(want[0]) and reached1.startswith(want[1]) and n1 > n0,
            f"follow: the table's t_reached grows with the frames, {want[0].split()[0]} then {want[1].split()[0]} s: "
            f"{reached0!r}, {reached1!r}")
    # the open page ends on the finished run's page, the same as flexsim view of the finished run writes
    here = t.poll("location.pathname.endsWith('/follow/view.html') && window.flexsimView && flexsimView.partial === false"
                  " && flexsimView.frames", 60, "follow: the open page leads to the finished run's page")
    t.check(here == len(final) and t.js("flexsimView.magnification") == 20 and t.js("flexsimView.frame") == len(final) - 1,
            f"follow: the open page is the finished run's ({here} frames of {len(final)}), magnification and last frame kept")
    t.flexsim("view", follow, "--out", t.tmp / "again.html", check=True, capture_output=True)
    t.check((follow / "view.html").read_bytes() == (t.tmp / "again.html").read_bytes(),
            "follow: its final page is byte for byte flexsim view's of the finished run")


def follow_stopped(t, killed, frames_k):
    """The Ctrl-C'd follower's page and a page whose follower stopped without a word (its written time put 60 s
    back): neither reloads itself (their interval is 2 s), and each says why; a killed run, followed: exit 1,
    its page says so; no run: exit 2."""
    text = (t.tmp / "b.html").read_text()
    m = re.search(r'<script id="flexsim-data" type="application/json">(.*?)</script>', text, re.S)
    data = json.loads(m.group(1))   # the page's data, as the page reads it
    data["follow"].update(written=data["follow"]["written"] - 60, ended=None)
    stale = json.dumps(data).replace("</", "<\\/")
    (t.tmp / "stale.html").write_text(text[:m.start(1)] + stale + text[m.end(1):])
    for name, flag, said in (("b.html", "following", "Following stopped by SIGINT"),
                             ("stale.html", "stale", "No longer followed: flexsim view --follow last wrote this page")):
        t.navigate(t.tmp / name)
        t.js("window.__notReloaded = true")
        note = t.js("document.getElementById('partial').textContent")
        t.check(t.js("flexsimView.following") is False and (flag == "following" or t.js("flexsimView.stale") is True) and
                said in note, f"follow, {name}: the page no longer follows, and says why: {note!r}")
        time.sleep(5)
        t.check(t.js("window.__notReloaded") is True, f"follow, {name}: the page has not reloaded itself in 5 s")
    r = t.flexsim("view", "--follow", killed, capture_output=True, text=True, timeout=120)
    t.check(r.returncode == 1 and "it was killed" in r.stdout, f"follow, a killed run: exit 1, said: {r.stdout.strip()!r}")
    t.navigate(killed.parent / "killed.view.html")
    note = t.js("document.getElementById('partial').textContent")
    t.check(t.js("flexsimView.following") is False and "no process writes the run: it was killed" in note and
            t.js("flexsimView.frames") == frames_k, f"follow, a killed run: the page keeps its {frames_k} frames and says why: {note!r}")
    r = t.flexsim("view", "--follow", t.tmp / "nothing", capture_output=True, text=True, timeout=60)
    t.check(r.returncode == 2 and "nothing/run.json: cannot read" in r.stderr, f"follow, no run: exit 2, {r.stderr.strip()!r}")


def scenarios(t, shot):
    run, rows = case1_page(t)
    step_control(t, run)
    grid(t, rows)
    table(t, run)
    plots(t, rows)
    scrub_and_play(t, rows, shot)
    killed, frames_k = killed_run(t)
    live_run(t)
    follow_run(t)
    follow_stopped(t, killed, frames_k)
    console_errors(t)


if __name__ == "__main__":
    main("flexsim_view_", scenarios)
