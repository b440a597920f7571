"""Tests of tools/plot.py on synthetic run folders and on short real runs of the paper's scenes.

Run with: /usr/bin/python3 -m pytest tests/test_plot.py
"""

import importlib.util
import json
import os
import struct
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "tools", "plot.py")
PYTHON = "/usr/bin/python3"
PERIOD = 92.56 * 60.0  # s, orbital period at 400 km
PNG_SIG = b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------- synthetic runs


def sine_ramp(t, t0, dt, q0, dq):
    """The paper's Eq. 38 profile: q0 -> q0 + dq over [t0, t0 + dt], constant outside."""
    tau = np.clip(t - t0, 0.0, dt)
    return q0 + dq / dt * (tau - dt / (2 * np.pi) * np.sin(2 * np.pi * tau / dt))


def write_run(folder, scene, cols, status="completed", meta_extra=None):
    """Write timeseries.csv (columns in the given order) and run.json into FOLDER."""
    os.makedirs(folder, exist_ok=True)
    names = list(cols)
    data = np.column_stack([np.asarray(cols[n], dtype=float) for n in names])
    with open(os.path.join(folder, "timeseries.csv"), "w") as f:
        f.write(",".join(names) + "\n")
        for row in data:
            f.write(",".join(f"{v:.12g}" for v in row) + "\n")
    meta = {"scene_name": scene, "status": status, "integrator": "dop853", "rtol": 1e-10}
    meta.update(meta_extra or {})
    with open(os.path.join(folder, "run.json"), "w") as f:
        json.dump(meta, f)
    return str(folder)


def orbit_cols(t, pitch_deg, defl_amp=1.0, w_p=0.8):
    """Columns common to orbit scenes, in the CSV order."""
    n = t / PERIOD
    return {
        "t": t, "orbits": n, "r": np.full_like(t, 6778.0e3), "theta": 2 * np.pi * n,
        "pitch_deg": pitch_deg,
        "platform_defl_plus": defl_amp * np.cos(w_p * t),
        "platform_defl_minus": -defl_amp * np.cos(w_p * t),
        "platform_defl_base": defl_amp * np.cos(w_p * t),
    }


def energy_cols(t, rng):
    e0 = -4.2e11
    var = 1e-12 * rng.standard_normal(t.size).cumsum() / np.sqrt(t.size)
    return {"energy": e0 * (1 + var / 100), "energy_var_pct": var,
            "energy_residual": 1e-3 * rng.standard_normal(t.size)}


def case1_cols(t_end=PERIOD, n=3000, seed=0):
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, t_end, n)
    c = orbit_cols(t, 30.0 * np.cos(np.sqrt(3) * 2 * np.pi * t / PERIOD))
    beta = 18.0 * np.sin(0.05 * t) * np.cos(2 * np.pi * t / PERIOD)
    c.update({"alpha_deg_1": np.full_like(t, 50.0), "beta_deg_1": beta,
              "length_1": np.full_like(t, 10.0), "tip_defl_1": 0.03 * np.sin(0.3 * t),
              "x_e": 60.0 + 10 * np.cos(np.radians(50 + beta)),
              "y_e": 10 * np.sin(np.radians(50 + beta))})
    c.update(energy_cols(t, rng))
    return c


def case2_cols(flexible=True, n=2000):
    t = np.linspace(0.0, 0.5 * PERIOD, n)
    c = orbit_cols(t, np.zeros_like(t))
    for k in range(1, 6):
        if flexible:
            c[f"alpha_deg_{k}"] = np.full_like(t, 30.0)
            c[f"beta_deg_{k}"] = 0.5 / k * np.sin(0.2 * k * t)
        else:
            c[f"alpha_deg_{k}"] = np.full_like(t, 30.0)
        c[f"length_{k}"] = np.full_like(t, 7.5)
        c[f"tip_defl_{k}"] = (0.01 / k * np.sin(0.5 * t)) if flexible else np.zeros_like(t)
    w = 2 * np.pi * 6 / PERIOD  # platform-driven oscillation, slow enough to see
    fast = 0.01 * np.sin(25 * w * t) if flexible else 0.0
    amp = 0.05 if flexible else 0.03
    c["x_e"] = 30.0 + amp * np.sin(w * t) + fast
    c["y_e"] = 25.0 + 2 * amp * (np.cos(w * t) - 1) + fast
    c.update(energy_cols(t, np.random.default_rng(1)))
    return c


def maneuver2_cols(n=3000):
    """Two-unit maneuver (case 4): slew both, translate the base, slew back."""
    t = np.linspace(0.0, 0.3 * PERIOD, n)
    c = orbit_cols(t, 0.5 * np.sin(2 * np.pi * t / PERIOD), defl_amp=0.002)
    a1 = sine_ramp(t, 0, 400, 0.0, 90.0) + sine_ramp(t, 900, 400, 0.0, -90.0)
    a2 = sine_ramp(t, 0, 400, 180.0, -180.0) + sine_ramp(t, 900, 400, 0.0, 90.0)
    for k, a in ((1, a1), (2, a2)):
        c[f"alpha_deg_{k}"] = a
        c[f"beta_deg_{k}"] = (0.3 / k) * np.sin(0.7 * t) * np.exp(-t / 2000)
        c[f"length_{k}"] = np.full_like(t, 7.5)
        c[f"tip_defl_{k}"] = (0.004 / k) * np.sin(0.4 * t)
    c["x_e"] = 7.5 * (np.cos(np.radians(a1)) + np.cos(np.radians(a1 + a2)))
    c["y_e"] = 7.5 * (np.sin(np.radians(a1)) + np.sin(np.radians(a1 + a2)))
    c.update(energy_cols(t, np.random.default_rng(2)))
    c["s"] = sine_ramp(t, 450, 400, -50.0, 40.0)
    return c


def ground_cols(n=800):
    """Ground scene: no orbit, pitch or platform columns; a deploying unit."""
    t = np.linspace(0.0, 40.0, n)
    c = {"t": t, "alpha_deg_1": sine_ramp(t, 0, 20, 0, 45),
         "beta_deg_1": 0.8 * np.sin(3 * t) * (t < 20),
         "length_1": sine_ramp(t, 0, 20, 7.5, 5.0),
         "tip_defl_1": 0.002 * np.sin(5 * t),
         "x_e": np.linspace(7.5, 9, n), "y_e": np.linspace(0, 8, n)}
    c.update(energy_cols(t, np.random.default_rng(3)))
    return c


def fig8_cols(n=1500):
    """FLT control at pitch -90 deg: 0.012 orbit, i.e. the x axis is in seconds."""
    t = np.linspace(0.0, 0.012 * PERIOD, n)
    w = 5.8335 / (0.004 * PERIOD)
    env = (1 + w * t) * np.exp(-w * t)  # critically damped decay of the errors
    c = orbit_cols(t, -90.0 + 1.0 * env, defl_amp=2e-4, w_p=1.1)
    c.update({"alpha_deg_1": 40.0 + 10 * (1 - env), "beta_deg_1": 0.05 * np.sin(2 * t) * env,
              "length_1": 10.0 + 2 * (1 - env), "tip_defl_1": 1e-3 * np.sin(3 * t) * env,
              "x_e": 60 + np.zeros(n), "y_e": 10 + np.zeros(n)})
    c.update(energy_cols(t, np.random.default_rng(4)))
    c.update({"u_pitch": -5e3 * env * np.cos(0.1 * t), "u_alpha_1": 80 * env * np.cos(0.2 * t),
              "u_length_1": 150 * env * np.cos(0.3 * t),
              "err_pitch_deg": -1.0 * env, "err_alpha_deg_1": 10 * env,
              "err_length_1": 2 * env})
    return c


# --------------------------------------------------------------------------- helpers


def run_plot(*args):
    return subprocess.run([PYTHON, SCRIPT, *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def assert_png(path, min_bytes=15000):
    assert os.path.isfile(path), path
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == PNG_SIG, f"{path}: not a PNG"
    assert head[12:16] == b"IHDR"
    w, h = struct.unpack(">II", head[16:24])
    assert 400 <= w <= 5000 and 300 <= h <= 8000, (w, h)
    assert os.path.getsize(path) >= min_bytes, f"{path}: only {os.path.getsize(path)} bytes"
    import matplotlib.image
    img = matplotlib.image.imread(path)
    assert img.shape[:2] == (h, w)
    assert img[..., :3].std() > 0.01, "blank image"


def printed_paths(res):
    return [line for line in res.stdout.splitlines() if line.strip()]


def load_module():
    spec = importlib.util.spec_from_file_location("flexsim_plot", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# --------------------------------------------------------------------------- tests


def test_case1(tmp_path):
    d = write_run(tmp_path / "c1", "case1_one_unit", case1_cols())
    res = run_plot(d, "--kind", "case1")
    assert res.returncode == 0, res.stderr
    paths = printed_paths(res)
    assert paths == [os.path.join(d, "case1.png")]
    assert_png(paths[0])


def test_auto_kind_from_scene_name(tmp_path):
    d = write_run(tmp_path / "c1", "case1_one_unit", case1_cols(n=500))
    res = run_plot(d)
    assert res.returncode == 0, res.stderr
    assert [os.path.basename(p) for p in printed_paths(res)] == ["case1.png"]
    mod = load_module()
    assert mod.auto_kind("case2_flexible") == "case2"
    assert mod.auto_kind("case3_slew_deploy") == "maneuver"
    assert mod.auto_kind("case4_two_units") == "maneuver"
    assert mod.auto_kind("fig8_flt") == "fig8"
    assert mod.auto_kind("pendulum") == "generic"


def test_case2_compare(tmp_path):
    flex = write_run(tmp_path / "flex", "case2_flexible", case2_cols(True))
    rigid = write_run(tmp_path / "rigid", "case2_rigid", case2_cols(False))
    out = tmp_path / "figs"
    res = run_plot(flex, "--compare", rigid, "--out", out)  # auto -> case2
    assert res.returncode == 0, res.stderr
    assert printed_paths(res) == [os.path.join(out, "case2.png")]
    assert_png(printed_paths(res)[0])
    res = run_plot(flex, "--kind", "case2", "--compare", rigid, "--labels", "flex,stiff",
                   "--out", out)
    assert res.returncode == 0, res.stderr


def test_case2_without_compare(tmp_path):
    flex = write_run(tmp_path / "flex", "case2_flexible", case2_cols(True))
    res = run_plot(flex, "--kind", "case2")
    assert res.returncode == 0, res.stderr
    assert "compare" in res.stderr
    assert_png(printed_paths(res)[0])


def test_maneuver_two_units(tmp_path):
    d = write_run(tmp_path / "m", "case4_two_units", maneuver2_cols())
    res = run_plot(d)
    assert res.returncode == 0, res.stderr
    paths = printed_paths(res)
    assert [os.path.basename(p) for p in paths] == ["maneuver_motion.png", "maneuver_response.png"]
    for p in paths:
        assert_png(p)
    assert "skipped" not in res.stderr  # every column of the figures is present


def test_ground_generic_and_missing_columns(tmp_path):
    d = write_run(tmp_path / "g", "ground_deploy", ground_cols())
    res = run_plot(d)
    assert res.returncode == 0, res.stderr
    assert [os.path.basename(p) for p in printed_paths(res)] == ["generic.png"]
    assert_png(printed_paths(res)[0])
    # Orbit-only panels on a ground run are skipped with a note, not a crash; case 2 needs only
    # x_e, y_e (present) and notes the missing --compare run.
    missing = {"case1": "column 'pitch_deg' not in", "maneuver": "column 'pitch_deg' not in",
               "fig8": "column 'u_pitch' not in", "case2": "without --compare"}
    for kind, why in missing.items():
        res = run_plot(d, "--kind", kind, "--out", tmp_path / kind)
        assert res.returncode == 0, (kind, res.stderr)
        assert why in res.stderr, (kind, res.stderr)
        for p in printed_paths(res):
            assert_png(p, min_bytes=8000)


def test_fig8(tmp_path):
    d = write_run(tmp_path / "f8", "fig8_flt_control", fig8_cols())
    res = run_plot(d, "--kind", "fig8")
    assert res.returncode == 0, res.stderr
    paths = printed_paths(res)
    assert [os.path.basename(p) for p in paths] == ["fig8_control.png", "fig8_response.png"]
    for p in paths:
        assert_png(p)


def test_generic_on_orbit_run(tmp_path):
    d = write_run(tmp_path / "m", "something_else", maneuver2_cols(n=400))
    res = run_plot(d, "--kind", "generic")
    assert res.returncode == 0, res.stderr
    assert_png(printed_paths(res)[0])


def test_failed_run(tmp_path):
    cols = case1_cols(n=3000)
    cut = 1700
    cols = {k: v[:cut] for k, v in cols.items()}
    cols["beta_deg_1"][-5:] = np.nan  # a blow-up at the end
    d = write_run(tmp_path / "bad", "case1_one_unit", cols, status="failed")
    # a truncated last line, as left by a run killed while writing
    with open(os.path.join(d, "timeseries.csv"), "a") as f:
        f.write("3200.5,0.57,6778000")
    res = run_plot(d)
    assert res.returncode == 0, res.stderr
    assert_png(printed_paths(res)[0])
    mod = load_module()
    run = mod.Run(d)
    assert run.failed
    t_last = cols["t"][-1]
    assert f"FAILED at t = {t_last:.6g} s" in mod.run_title([run], "x")


def test_killed_and_interrupted_runs(tmp_path):
    """A killed run leaves timeseries.csv.partial and a "running" run.json (docs/outputs.md);
    an interrupted one says so: both are read and labelled, not taken for completed runs."""
    cols = {k: v[:900] for k, v in case1_cols(n=3000).items()}
    mod = load_module()
    d = write_run(tmp_path / "killed", "case1_one_unit", cols, status="running")
    os.rename(os.path.join(d, "timeseries.csv"), os.path.join(d, "timeseries.csv.partial"))
    run = mod.Run(d)
    assert run.failed and "UNFINISHED" in mod.run_title([run], "x")
    assert len(run.data["t"]) == 900
    d = write_run(tmp_path / "int", "case1_one_unit", cols, status="interrupted",
                  meta_extra={"interrupted_by": "SIGINT"})
    title = mod.run_title([mod.Run(d)], "x")
    assert "INTERRUPTED at t" in title and "SIGINT" in title


def test_failed_run_other_kinds(tmp_path):
    cols = {k: v[:700] for k, v in maneuver2_cols().items()}
    d = write_run(tmp_path / "bad", "case4_two_units", cols, status="failed")
    for kind in ("maneuver", "generic", "fig8"):
        res = run_plot(d, "--kind", kind, "--out", tmp_path / kind)
        assert res.returncode == 0, (kind, res.stderr)
        for p in printed_paths(res):
            assert_png(p, min_bytes=8000)


def test_missing_csv(tmp_path):
    d = tmp_path / "empty"
    d.mkdir()
    res = run_plot(d)
    assert res.returncode == 2
    assert "timeseries.csv" in res.stderr
    res = run_plot(tmp_path / "does_not_exist")
    assert res.returncode == 2


@pytest.mark.parametrize("content", [
    "",                                   # empty file
    "t,pitch_deg\n",                      # header only
    "time,pitch_deg\n0,1\n1,2\n",         # no t column
    "t,pitch_deg\n0,1\n1,abc\n2,3\n",     # non-numeric value
    "t,pitch_deg\n0,1\n1,2,3\n2,3\n",     # ragged row in the middle
    "\x00\x01\x02garbage",                # binary junk
])
def test_malformed_csv(tmp_path, content):
    d = tmp_path / "bad"
    d.mkdir()
    (d / "timeseries.csv").write_text(content)
    (d / "run.json").write_text(json.dumps({"scene_name": "case1_x", "status": "completed"}))
    res = run_plot(d)
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert "error" in res.stderr
    assert "Traceback" not in res.stderr


def test_missing_run_json_is_not_fatal(tmp_path):
    d = write_run(tmp_path / "g", "ground", ground_cols(n=200))
    os.remove(os.path.join(d, "run.json"))
    res = run_plot(d)
    assert res.returncode == 0, res.stderr
    assert "run.json" in res.stderr
    assert [os.path.basename(p) for p in printed_paths(res)] == ["generic.png"]


# --------------------------------------------------------------------------- real runs
# Short runs of the real binary on the paper's scenes: the figures must find every column they
# draw under the names the simulator writes (the synthetic runs above copy those names by hand).

FLEXSIM = os.environ.get("FLEXSIM_BINARY", os.path.join(ROOT, "build", "flexsim"))
REAL_RUNS = {  # name: (scene file, t_end in s)
    "case1": ("case1.yaml", 20), "case2": ("case2.yaml", 10), "case2_rigid": ("case2_rigid.yaml", 10),
    "case3": ("case3.yaml", 20), "case4": ("case4.yaml", 20), "fig8": ("fig8.yaml", 5),
}


@pytest.fixture(scope="module")
def real_runs(tmp_path_factory):
    assert os.access(FLEXSIM, os.X_OK), f"{FLEXSIM}: build flexsim first (or set FLEXSIM_BINARY)"
    base = tmp_path_factory.mktemp("real")
    out = {}
    for name, (scene, t_end) in REAL_RUNS.items():
        d = str(base / name)
        res = subprocess.run([FLEXSIM, "run", os.path.join(ROOT, "scenes", scene), "--out", d,
                              "--t-end", str(t_end)], capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, (scene, res.stderr)
        out[name] = d
    return out


@pytest.mark.parametrize("name, compare, expect", [
    ("case1", None, ["case1.png"]),
    ("case2", "case2_rigid", ["case2.png"]),
    ("case3", None, ["maneuver_motion.png", "maneuver_response.png"]),
    ("case4", None, ["maneuver_motion.png", "maneuver_response.png"]),
    ("fig8", None, ["fig8_control.png", "fig8_response.png"]),
])
def test_real_outputs(real_runs, tmp_path, name, compare, expect):
    d = real_runs[name]
    with open(os.path.join(d, "timeseries.csv")) as f:
        header = f.readline().strip().split(",")
    with open(os.path.join(d, "run.json")) as f:
        assert json.load(f)["columns"] == header
    args = [d] + (["--compare", real_runs[compare]] if compare else []) + ["--out", tmp_path]
    res = run_plot(*args)  # the kind from the real scene name
    assert res.returncode == 0, res.stderr
    assert [os.path.basename(p) for p in printed_paths(res)] == expect, res.stderr
    assert "skipped" not in res.stderr, res.stderr  # every column drawn is in the real CSV
    for p in printed_paths(res):
        assert_png(p)
    mod = load_module()
    run = mod.Run(d)
    assert run.names == header and not run.failed


if __name__ == "__main__":  # write the synthetic runs and their figures for inspection
    base = sys.argv[1] if len(sys.argv) > 1 else "/tmp/plot_samples"
    runs = {
        "c1": ("case1_one_unit", case1_cols(), []),
        "flex": ("case2_flexible", case2_cols(True), []),
        "m": ("case4_two_units", maneuver2_cols(), []),
        "g": ("ground_deploy", ground_cols(), []),
        "f8": ("fig8_flt_control", fig8_cols(), []),
    }
    for name, (scene, cols, _) in runs.items():
        write_run(os.path.join(base, name), scene, cols)
    write_run(os.path.join(base, "rigid"), "case2_rigid", case2_cols(False))
    bad = {k: v[:1700] for k, v in case1_cols().items()}
    write_run(os.path.join(base, "bad"), "case1_one_unit", bad, status="failed")
    print(base)
