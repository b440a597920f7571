#!/usr/bin/python3
"""The browser tests' harness (tests/viewer_test.py: the planar page, tests/viewer3d_test.py: the
3D page): Debian's chromium, headless, driven over the DevTools protocol on a pipe
(--remote-debugging-pipe: JSON messages ending in NUL on fds 3 and 4), with nothing but Python's
standard library; one tab's evaluation, screenshots and pixels (Test); a run's partial files; and
main(), which runs a test's scenarios on one tab and exits 1 if a check failed.  Chromium is
started and stopped here: it is closed over the protocol, then killed by its pid if it lingers.
"""
import base64
import csv
import json
import os
import pathlib
import select
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

CHROMIUM = "/usr/bin/chromium"


class Browser:
    """Chromium over --remote-debugging-pipe: send() a command, wait for its result; events kept."""

    def __init__(self, profile, gpu_flags=("--disable-gpu",)):
        r_in, w_in = os.pipe()     # we write commands -> chromium reads fd 3
        r_out, w_out = os.pipe()   # chromium writes fd 4 -> we read
        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", *gpu_flags, "--no-first-run", "--no-default-browser-check",
             "--disable-extensions", "--disable-background-networking", "--disable-sync", "--mute-audio",
             "--remote-debugging-pipe", f"--user-data-dir={profile}", "--window-size=1280,900", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            pass_fds=(3, 4), preexec_fn=lambda: (os.dup2(r_in, 3), os.dup2(w_out, 4)) and None)
        os.close(r_in)
        os.close(w_out)
        self.w, self.r = w_in, r_out
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, timeout):
        end = time.time() + timeout
        while b"\0" not in self.buf:
            left = end - time.time()
            if left <= 0 or not select.select([self.r], [], [], left)[0]:
                raise TimeoutError("no message from chromium")
            chunk = os.read(self.r, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.w, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._read_message(timeout)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, timeout=60):
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        while True:
            m = self._read_message(timeout)
            if m.get("method") == method:
                return m
            self.events.append(m)

    def close(self):
        try:
            self.send("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()   # this test's own chromium, by its pid
            self.proc.wait()
        os.close(self.w)
        os.close(self.r)


def png_pixels(data):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, (depth, ctype, interlace)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, rows, prev = zlib.decompress(idat), [], bytearray(w * bpp)
    stride = w * bpp
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


class Test:
    """One run of this test: the flexsim binary, the source tree, a scratch folder, the browser's
    page (one tab, its session) and the checks' failures."""

    def __init__(self, exe, src, tmp, gpu_flags=("--disable-gpu",)):
        self.exe, self.src, self.tmp = exe, src, tmp
        self.case1 = str(src / "scenes/case1.yaml")
        self.failures = []
        self.browser = Browser(tmp / "profile", gpu_flags)

    def check(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            self.failures.append(what)

    def open_tab(self):
        b = self.browser
        target = b.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.s = b.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            b.send(domain + ".enable", session=self.s)
        b.send("Emulation.setDeviceMetricsOverride",
               {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=self.s)
        # the texts drawn on the picture and the plots, as the canvas receives them (not as the page reports them)
        b.send("Page.addScriptToEvaluateOnNewDocument", {"source": """
            window.__texts = []; window.__plotTexts = [];
            const fillText = CanvasRenderingContext2D.prototype.fillText;
            CanvasRenderingContext2D.prototype.fillText = function (t, x, y) {
              if (this.canvas.id === "scene") window.__texts.push([String(t), x, y, this.textAlign]);
              if (this.canvas.dataset.column !== undefined)
                window.__plotTexts.push([this.canvas.dataset.column, String(t), x, y, this.textAlign]);
              return fillText.apply(this, arguments);
            };"""}, session=self.s)

    def navigate(self, page):   # the load events of earlier pages (a followed page reloads itself) are not this one's
        b = self.browser
        b.events = [e for e in b.events if e.get("method") != "Page.loadEventFired"]
        b.send("Page.navigate", {"url": pathlib.Path(page).resolve().as_uri()}, session=self.s)
        b.wait_event("Page.loadEventFired")

    def js(self, expr):
        r = self.browser.send("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True},
                              session=self.s)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expr}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def poll(self, expr, deadline, what):
        """the first true value of expr within `deadline` s (0.25 s apart; a page reloading meanwhile is
        asked again), else a failed check and None"""
        end = time.time() + deadline
        while time.time() < end:
            try:
                v = self.js(expr)
                if v:
                    return v
            except RuntimeError:   # its context went with a reload
                pass
            time.sleep(0.25)
        self.check(False, f"{what}: not within {deadline} s")
        return None

    def mouse(self, kind, x, y, **kw):   # Input.dispatchMouseEvent of `kind` at page coordinates (x, y)
        self.browser.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, **kw}, session=self.s)

    def save_screenshot(self, path):   # the whole page, as a PNG file
        r = self.browser.send("Page.captureScreenshot", {"format": "png"}, session=self.s)
        pathlib.Path(path).write_bytes(base64.b64decode(r["data"]))

    def screenshot(self, x, y, w, h):
        r = self.browser.send("Page.captureScreenshot", {"format": "png", "clip": {"x": x, "y": y, "width": w,
                                                                                 "height": h, "scale": 1}}, session=self.s)
        return base64.b64decode(r["data"])

    def pixel_at(self, px, py):   # the page's pixel at page coordinates (px, py), from a screenshot
        return png_pixels(self.screenshot(round(px), round(py), 1, 1))[2][0][0]

    def tip_color(self):
        return tuple(int(self.js("flexsimView.tipColor")[i:i + 2], 16) for i in (1, 3, 5))

    def flexsim(self, *args, **kw):
        return subprocess.run([str(self.exe), *map(str, args)], **kw)


def near(c, color, by=40):
    return max(abs(a - b) for a, b in zip(c, color)) <= by


def scene_rect(t):   # the picture's element: page left, top, width and height
    return t.js("(() => { const r = document.getElementById('scene').getBoundingClientRect();"
                " return [r.left, r.top, r.width, r.height]; })()")


def frame_rate(t):
    """the frames the page draws a second over 2 s of play (it is playing), then paused"""
    n0, w0 = t.js("flexsimView.drawn"), time.time()
    time.sleep(2.0)
    n1, w1 = t.js("flexsimView.drawn"), time.time()
    t.js("flexsimView.pause()")
    return (n1 - n0) / (w1 - w0)


def tip_disc_check(t, p, label):
    """zoomed to 40 px/m about the CSV's tip p (the page's world coordinates: x, y or x, y, z): the pixel at the page's
    own projection of p has the tip's colour and those 14 px beside it have not; p's page coordinates"""
    at = ", ".join(map(str, p))
    t.js(f"flexsimView.setView({at}, 40)")
    px, py = t.js(f"flexsimView.worldToPage({at})")
    _, _, pix = png_pixels(t.screenshot(round(px) - 20, round(py) - 20, 41, 41))
    color = t.tip_color()
    t.check(near(pix[20][20], color), f"{label}: the pixel at the CSV's tip ({', '.join(f'{c:.3f}' for c in p)}) m -> "
                                      f"({px:.1f}, {py:.1f}) px has the tip's colour: {pix[20][20]}")
    t.check(not near(pix[20][34], color) and not near(pix[6][20], color),
            f"{label}: 14 px beside it has not: {pix[20][34]}, {pix[6][20]}")
    return px, py


def console_errors(t):
    errors = [e for e in t.browser.events
              if e.get("method") == "Runtime.exceptionThrown"
              or (e.get("method") == "Runtime.consoleAPICalled" and e["params"]["type"] in ("error", "assert"))
              or (e.get("method") == "Log.entryAdded" and e["params"]["entry"]["level"] == "error")]
    t.check(not errors, f"no console errors or exceptions ({json.dumps(errors)[:500]})")


def whole_rows(d):   # the lines of timeseries.csv.partial that end with a newline
    text = (d / "timeseries.csv.partial").read_text()
    return list(csv.DictReader(text[:text.rfind("\n") + 1].splitlines()))


def frame_bytes(d):
    return json.loads((d / "geometry.json").read_text())["frame_bytes"]


def killed_run_folder(t, scene, d, rows):
    """scene run into d (--t-end 100000) and SIGKILLed once it has written `rows` whole rows: its whole rows and
    the number of whole frames that have their row"""
    proc = subprocess.Popen([str(t.exe), "run", scene, "--t-end", "100000", "--out", str(d)], stderr=subprocess.DEVNULL)
    while proc.poll() is None and len(whole_rows(d) if (d / "run.json").exists() else []) < rows:
        time.sleep(0.05)
    proc.kill()   # SIGKILL: this test's own run, by its pid
    proc.wait()
    written = whole_rows(d)
    return written, min((d / "geometry.bin.partial").stat().st_size // frame_bytes(d), len(written))


def main(prefix, scenarios, gpu_flags=("--disable-gpu",)):
    """argv: FLEXSIM_BINARY SOURCE_DIR [--keep DIR] [--screenshot PNG]: scenarios(t, shot) on one tab of
    a fresh browser (its scratch folder DIR, kept, or a temporary one named from prefix), then the
    browser closed; exit 1 if a check failed."""
    exe, src = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    keep = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
    shot = sys.argv[sys.argv.index("--screenshot") + 1] if "--screenshot" in sys.argv else None
    tmp = pathlib.Path(keep or tempfile.mkdtemp(prefix=prefix))
    t = Test(exe, src, tmp, gpu_flags)
    try:
        t.open_tab()
        scenarios(t, shot)
    finally:
        t.browser.close()
        if not keep:
            shutil.rmtree(tmp, ignore_errors=True)
    t.check(t.browser.proc.poll() is not None, "chromium stopped")
    if t.failures:
        print(f"{len(t.failures)} check(s) failed")
        sys.exit(1)
