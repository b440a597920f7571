#!/usr/bin/python3
"""`flexsim view` of a spatial run (geometry.json dims 3) in a real browser: Debian's chromium,
headless, over the DevTools pipe as tests/viewer_test.py drives it (tests/devtools.py), with
WebGL from SwiftShader: `--use-angle=swiftshader --enable-unsafe-swiftshader` (chromium 139+
gives no software WebGL without the opt-in; docs/gpu/swiftshader.md of chromium).

    /usr/bin/python3 tests/viewer3d_test.py FLEXSIM_BINARY SOURCE_DIR [--keep DIR] [--screenshot PNG]

On 20 s of scenes/spatial/free_arm_flexible.yaml (a free platform, three flexible units; its
geometry in the inertial axes about D_1): the page loads without console errors and draws in
3D; at t = 0 and at the end the drawn tip is where the CSV's x_e, y_e, z_e put it (they are in
F_1: turned by C_1 = R_z(pitch) R_y(roll) R_x(yaw) into the geometry's axes): the pixel at the
page's own projection of that point, zoomed to 40 px/m, has the tip's colour and one 14 px away
has not, in the default view and in a camera turned by 60 deg and 40 deg (an orthographic
projection hides an error along the line of sight; no 1 m error hides along both); the turn
changes the picture; the ground grid's outermost lines are drawn at the metres
geometry.bin's extent gives, through the page's projection; a drag turns the camera, the wheel zooms, a double click resets; the
magnifier and play change the picture and time.  A run of scenes/spatial/arm_100.yaml SIGKILLed
after 30 rows is drawn to its last whole frame, beside its folder, saying so; the free arm's
100 s followed (flexsim view --follow) reloads itself with more frames and lands on the finished
run's page.  In a browser that gives no WebGL context the page says so.  The frame rate of the
100-unit arm while playing is printed as a BENCHMARK line (not asserted).
"""
import csv
import json
import math
import pathlib
import struct
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from devtools import (console_errors, frame_rate, killed_run_folder, main, near, png_pixels,  # noqa: E402
                      scene_rect, tip_disc_check)

WEBGL = ("--use-angle=swiftshader", "--enable-unsafe-swiftshader")


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    return {"x": [[1, 0, 0], [0, c, -s], [0, s, c]], "y": [[c, 0, s], [0, 1, 0], [-s, 0, c]],
            "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]


def mul(A, v):
    return [sum(A[i][j] * v[j] for j in range(3)) for i in range(3)]


def tip_in_frame(row):
    """the CSV's tip x_e, y_e, z_e (D_1 relative, in F_1) in the geometry's axes: C_1 = R_z(pitch) R_y(roll) R_x(yaw)"""
    e = [float(row[k]) for k in ("x_e", "y_e", "z_e")]
    for axis, col in (("x", "yaw_deg"), ("y", "roll_deg"), ("z", "pitch_deg")):
        e = mul(rot(axis, math.radians(float(row[col]))), e)
    return e


def tip_pixel_check(t, row, label):
    """zoomed to 40 px/m about the CSV's tip: its 10 px disc bounds the error on the screen at 0.12 m, the
    14 px test at 0.35 m"""
    p = tip_in_frame(row)
    tip_disc_check(t, p, label)
    color = t.tip_color()
    cx, cy = t.js(f"flexsimView.worldToCanvas({p[0]}, {p[1]}, {p[2]})")
    t.check(near(t.js(f"flexsimView.pixel({cx}, {cy})")[:3], color), f"{label}: and so has the page's own pixel() there")
    drawn = t.js("flexsimView.tipWorld()")
    t.check(len(drawn) == 3 and math.dist(drawn, p) < 1e-4, f"{label}: the drawn tip {drawn} is the CSV's within 1e-4 m")


def free_arm_page(t):
    """The free flexible arm's page: 3D, its tip on the CSV's at t = 0 and the end, in two camera directions."""
    run = t.tmp / "free_arm"
    t.flexsim("run", t.src / "scenes/spatial/free_arm_flexible.yaml", "--t-end", "20", "--geometry-points", "16",
              "--out", run, "--force", check=True, stderr=subprocess.DEVNULL)
    r = t.flexsim("view", run, capture_output=True, text=True)
    t.check(r.returncode == 0 and (run / "view.html").exists(), f"flexsim view of a spatial run: exit 0, a page: {r.stderr!r}")
    with open(run / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    t.navigate(run / "view.html")
    t.check(t.js("flexsimView.dims") == 3 and t.js("flexsimView.frames") == len(rows) and
            t.js("!document.getElementById('scene3d').hidden"), f"the page draws 3D, the run's {len(rows)} frames")
    rect = scene_rect(t)
    for k, label in ((0, "t = 0"), (len(rows) - 1, "the end")):
        t.js(f"flexsimView.fit(); flexsimView.setFrame({k})")
        before = t.screenshot(*rect)
        a, e, _ = t.js("flexsimView.camera")
        tip_pixel_check(t, rows[k], label)
        t.js(f"flexsimView.fit(); flexsimView.setFrame({k}); flexsimView.setCamera({a + 60}, {e - 40})")
        t.check(t.screenshot(*rect) != before, f"{label}: turning the camera changes the picture")
        tip_pixel_check(t, rows[k], f"{label}, the camera turned by 60 and -40 deg")
    return run, rows, rect


def grid_check(t, run):
    """the ground grid in metres: its step 1, 2 or 5 x 10^k m, said on the picture; its outermost lines of constant y
    and z (under the lowest point of the run, at multiples of the step beyond the run's extent, from geometry.bin here)
    drawn where the page's projection puts them (a grid-coloured pixel within 1 px)"""
    raw = (run / "geometry.bin").read_bytes()
    vals = struct.unpack(f"<{len(raw) // 4}f", raw)
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for k in range(0, len(vals), 6):   # x0 + dx, y0 + dy, z0 + dz of every point of every frame
        for i in range(3):
            v = vals[k + i] + vals[k + 3 + i]
            lo[i], hi[i] = min(lo[i], v), max(hi[i], v)
    t.js("flexsimView.fit(); flexsimView.setFrame(0)")
    step = t.js("flexsimView.gridStep")
    m = step / 10 ** math.floor(math.log10(step) + 1e-9)
    said = [s for s, *_ in t.js("window.__texts") if s.startswith("grid ")]
    t.check(any(round(m, 9) == v for v in (1, 2, 5)) and said and said[-1].startswith(f"grid {step:g} m"),
            f"the grid's step {step} m is 1, 2 or 5 x 10^k and said: {said[-1:] if said else said}")
    x0 = math.floor(lo[0] / step) * step
    ylo, yhi = math.floor(lo[1] / step) * step, math.ceil(hi[1] / step) * step
    zlo, zhi = math.floor(lo[2] / step) * step, math.ceil(hi[2] / step) * step
    grey = (227, 227, 227)
    for name, y, z in (("y", ylo, (zlo + zhi) / 2), ("y", yhi, (zlo + zhi) / 2), ("z", (ylo + yhi) / 2, zlo),
                       ("z", (ylo + yhi) / 2, zhi)):
        px, py = t.js(f"flexsimView.worldToPage({x0}, {y}, {z})")
        _, _, pix = png_pixels(t.screenshot(round(px) - 1, round(py) - 1, 3, 3))
        t.check(any(near(c, grey, 12) for row in pix for c in row),
                f"the grid line {name} = {y if name == 'y' else z:g} m at x = {x0:g} m is drawn at ({px:.1f}, {py:.1f}) px: {pix[1][1]}")


def controls(t, rect):
    """a drag turns the camera, the wheel zooms, a double click resets; the magnifier and play"""
    t.js("flexsimView.fit(); flexsimView.setFrame(0)")
    cam0, shot0 = t.js("flexsimView.camera"), t.screenshot(*rect)
    x, y = rect[0] + rect[2] / 2, rect[1] + rect[3] / 2
    t.mouse("mousePressed", x, y, button="left", clickCount=1)
    t.mouse("mouseMoved", x + 80, y + 30, button="left")
    t.mouse("mouseReleased", x + 80, y + 30, button="left", clickCount=1)
    cam1 = t.js("flexsimView.camera")
    t.check(abs(cam1[0] - cam0[0] + math.degrees(0.8)) < 1e-6 and abs(cam1[1] - cam0[1] - math.degrees(0.3)) < 1e-6
            and t.screenshot(*rect) != shot0, f"a drag of (80, 30) px turns the camera by (-0.8, 0.3) rad: {cam0} -> {cam1}")
    t.mouse("mouseWheel", x, y, deltaX=0, deltaY=-200)
    cam2 = t.js("flexsimView.camera")
    t.check(abs(cam2[2] / cam1[2] - math.exp(0.3)) < 1e-9, f"the wheel zooms: {cam1[2]:.4g} -> {cam2[2]:.4g} px/m")
    t.check("view=" in t.js("location.hash"), f"the camera is kept in the address: {t.js('location.hash')}")
    t.mouse("mousePressed", x, y, button="left", clickCount=2)
    t.mouse("mouseReleased", x, y, button="left", clickCount=2)
    t.check(t.js("flexsimView.camera") == cam0 and t.screenshot(*rect) == shot0, "a double click resets the view")
    t.js("flexsimView.setMagnification(100)")
    t.check(t.screenshot(*rect) != shot0, "the deflections magnified 100 times change the picture")
    t.js("flexsimView.setMagnification(1); flexsimView.setSpeed(10); flexsimView.play()")
    t1 = t.poll("flexsimView.time", 10, "play advances time")   # a frame or more, on a busy machine
    t.js("flexsimView.pause()")
    t.check(t1 and t1 > 0, f"play advances time: t = {t1} s at 10x")


def benchmark(t, shot):
    """the 100-unit arm's frame rate while playing (BENCHMARK), and --screenshot's picture of the free arm"""
    run = t.tmp / "arm_100"
    t.flexsim("run", t.src / "scenes/spatial/arm_100.yaml", "--out", run, "--force", check=True, stderr=subprocess.DEVNULL)
    t.flexsim("view", run, check=True, stderr=subprocess.DEVNULL)
    t.navigate(run / "view.html")
    t.js("flexsimView.setSpeed(0.5); flexsimView.play()")
    time.sleep(0.5)
    rate = frame_rate(t)
    print(f"BENCHMARK viewer 3D frame rate, arm_100 ({t.js('flexsimView.points')} points, "
          f"{t.js('flexsimView.segments')} segments a frame): {rate:.1f} frames/s headless (SwiftShader)")
    if shot:
        t.navigate(t.tmp / "free_arm" / "view.html")
        t.js("flexsimView.setFrame(Math.round(flexsimView.frames * 0.6)); flexsimView.setMagnification(50)")
        t.save_screenshot(shot)


def killed_run(t):
    """arm_100 SIGKILLed after 30 rows: its page, beside the folder, draws its whole frames with rows and says so"""
    d = t.tmp / "killed"
    _, frames = killed_run_folder(t, t.src / "scenes/spatial/arm_100.yaml", d, 30)
    r = t.flexsim("view", d, capture_output=True, text=True)
    page = d.parent / "killed.view.html"
    t.check(r.returncode == 0 and "partial" in r.stdout and page.exists() and not (d / "view.html").exists(),
            f"killed: flexsim view exits 0, says partial, the page beside the folder: {r.stdout.strip()!r}")
    t.navigate(page)
    note = t.js("document.getElementById('partial').textContent")
    t.check(t.js("flexsimView.partial") is True and t.js("flexsimView.dims") == 3 and t.js("flexsimView.frames") == frames
            and "Partial run" in note, f"killed: the 3D page draws the {frames} whole frames and says so: {note!r}")


def follow_run(t):
    """flexsim view --follow of a spatial run: the page reloads itself with more frames, keeping the camera a drag turned, and lands
    on the finished run's page"""
    d, live = t.tmp / "follow", t.tmp / "follow.view.html"
    # the free flexible arm's 100 s: some 7 s of wall time, 201 frames (arm_100's 100 s at its 0.02 s: a 270 MB page)
    proc = subprocess.Popen([str(t.exe), "run", t.src / "scenes/spatial/free_arm_flexible.yaml",
                             "--geometry-points", "16", "--out", str(d)], stderr=subprocess.DEVNULL)
    end = time.time() + 60
    while not (d / "run.json").exists() and time.time() < end:
        time.sleep(0.05)
    fa = subprocess.Popen([str(t.exe), "view", "--follow", str(d)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not live.exists() and time.time() < end:
        time.sleep(0.05)
    t.navigate(live)
    n0 = t.poll("window.flexsimView && flexsimView.frames", 60, "follow: the live page")   # it may reload meanwhile
    turned = None
    for _ in range(20):   # a drag turns the camera (the page may reload meanwhile: then again)
        try:
            x, y, w, h = scene_rect(t)
            t.mouse("mousePressed", x + w / 2, y + h / 2, button="left", clickCount=1)
            t.mouse("mouseMoved", x + w / 2 - 60, y + h / 2 + 20, button="left")
            t.mouse("mouseReleased", x + w / 2 - 60, y + h / 2 + 20, button="left", clickCount=1)
            turned = t.js("flexsimView.saveState(), window.__notReloaded = true, flexsimView.camera")
            break
        except RuntimeError:
            time.sleep(0.25)
    n1 = t.poll(f"window.__notReloaded === undefined && window.flexsimView && flexsimView.frames > {n0} && flexsimView.frames",
                60, "follow: a reload with more frames")   # a reload may bring the same frames: the run writes every second
    if n1:
        kept = t.js("flexsimView.camera")
        t.check(n1 > n0 and t.js("flexsimView.dims") == 3 and turned and kept == turned and turned[0] != 35,
                f"follow: reloaded by itself with more frames ({n0} -> {n1}), the turned camera kept: {turned} -> {kept}")
    fa.communicate(timeout=300)
    proc.wait()
    here = t.poll("location.pathname.endsWith('/follow/view.html') && window.flexsimView && flexsimView.partial === false"
                  " && flexsimView.frames", 60, "follow: the open page leads to the finished run's page")
    status = json.loads((d / "run.json").read_text())["status"]
    t.check(fa.returncode == 0 and here and t.js("flexsimView.dims") == 3 and status == "completed",
            f"follow: the run {status}, the follower exits 0 ({fa.returncode}), the open page is the finished run's ({here} frames)")


def no_webgl(t, run):
    """a browser that gives no WebGL context: the page says so (a new tab whose canvases have none)"""
    t.open_tab()
    t.browser.send("Page.addScriptToEvaluateOnNewDocument", {"source": """
        const getContext = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
          return kind === "webgl" ? null : getContext.call(this, kind, ...rest);
        };"""}, session=t.s)
    t.navigate(run / "view.html")
    note = t.js("document.getElementById('partial').hidden ? '' : document.getElementById('partial').textContent")
    t.check("gives no WebGL context" in note, f"no WebGL: the page says so: {note!r}")


def scenarios(t, shot):
    run, _, rect = free_arm_page(t)
    grid_check(t, run)
    controls(t, rect)
    benchmark(t, shot)
    killed_run(t)
    follow_run(t)
    console_errors(t)
    no_webgl(t, run)   # after the console's check: its page throws


if __name__ == "__main__":
    main("flexsim_view3d_", scenarios, WEBGL)
