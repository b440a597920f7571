#!/usr/bin/python3
"""How smoothly `flexsim view` plays large runs: for each run folder, the page's size, its load
time, the drawing time of one frame (every frame drawn in turn by setFrame, synchronously: the
cost of a frame without the display's cap) and the frame rate while playing, in headless
chromium (the DevTools pipe of tests/devtools.py).

    /usr/bin/python3 bench/viewer_bench.py build/flexsim DIR...     (each DIR a run folder with geometry)

docs/outputs.md lists the figures for a 1000-unit arm and ten orbits of case 1.
"""
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from devtools import Browser  # noqa: E402


def main():
    exe, dirs = sys.argv[1], sys.argv[2:]
    profile = pathlib.Path(tempfile.mkdtemp(prefix="flexsim_view_bench_"))
    browser = Browser(profile)
    try:
        for d in dirs:
            subprocess.run([exe, "view", d], check=True, stderr=subprocess.DEVNULL)
            page = (pathlib.Path(d) / "view.html").resolve()
            target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
            s = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            browser.send("Page.enable", session=s)
            browser.send("Emulation.setDeviceMetricsOverride",
                         {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=s)
            t0 = time.time()
            browser.send("Page.navigate", {"url": page.as_uri()}, session=s)
            browser.wait_event("Page.loadEventFired", timeout=300)
            load = time.time() - t0

            def js(expr):
                return browser.send("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True},
                                    session=s, timeout=600)["result"].get("value")

            frames, points = js("flexsimView.frames"), js("flexsimView.points")
            segments = js("flexsimView.segments")
            n = min(frames, 2000)
            ms = js(f"(() => {{ const t = performance.now(); for (let i = 0; i < {n}; ++i) "
                    f"flexsimView.setFrame(Math.floor(i * flexsimView.frames / {n})); "
                    f"return (performance.now() - t) / {n}; }})()")
            js("flexsimView.setFrame(0); flexsimView.setSpeed(flexsimView.tEnd / 30); flexsimView.play()")   # 30 s a run
            n0, w0 = js("flexsimView.drawn"), time.time()
            time.sleep(3)
            n1, w1 = js("flexsimView.drawn"), time.time()
            js("flexsimView.pause()")
            print(f"{d}: {page.stat().st_size / 1e6:.1f} MB page, {frames} frames of {points} points; load {load:.1f} s; "
                  f"{segments} line segments drawn; {ms:.2f} ms a frame drawn; {(n1 - n0) / (w1 - w0):.0f} frames/s playing")
            browser.send("Target.closeTarget", {"targetId": target})
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    main()
