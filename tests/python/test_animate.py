"""flexsim animate: a GIF and an MP4 of a run folder's geometry, through the command line (which
runs python3 -m flexsim animate) and from Python; a folder whose geometry is of another run is
refused like flexsim view refuses it (_core.check_run_files, the one check)."""

import json
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

import flexsim.animate
from conftest import cli, scene_path


@pytest.fixture(scope="module")
def case3(tmp_path_factory):
    d = tmp_path_factory.mktemp("anim") / "case3"
    cli("run", scene_path("case3.yaml"), "--t-end", "60", "--out", d)   # the slew and deployment's start
    return d


def test_gif_has_the_frames_asked_for_and_shows_the_motion(case3, tmp_path):
    out = tmp_path / "c3.gif"
    r = cli("animate", case3, "--out", out, "--duration", "2", "--fps", "10", "--width", "320", "--magnify", "10")
    assert "20 frames" in r.stderr
    im = Image.open(out)
    assert im.n_frames == 20 and im.size[0] == 320
    im.seek(0)
    first = np.asarray(im.convert("RGB")).copy()
    im.seek(19)
    last = np.asarray(im.convert("RGB"))
    assert (first != last).any(axis=2).sum() > 50   # the arm has slewed and deployed
    # the end effector is drawn in red in every frame
    red = lambda a: ((a[..., 0] > 180) & (a[..., 1] < 90) & (a[..., 2] < 90)).sum()
    assert red(first) > 10 and red(last) > 10


def test_mp4_through_ffmpeg(case3, tmp_path):
    out = tmp_path / "c3.mp4"
    n = flexsim.animate.animate(str(case3), str(out), duration=1, fps=8)
    assert n == 8
    probe = subprocess.run(["/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=codec_name,nb_read_frames", "-of", "json", str(out)], capture_output=True, text=True,
                           check=True)
    s = json.loads(probe.stdout)["streams"][0]
    assert s["codec_name"] == "h264" and int(s["nb_read_frames"]) == 8
    assert not list(tmp_path.glob("*.partial*"))


def test_a_folder_mixing_two_runs_is_refused(case3, tmp_path):
    mixed = tmp_path / "mixed"
    shutil.copytree(case3, mixed)
    other = tmp_path / "other"
    cli("run", scene_path("case3.yaml"), "--t-end", "30", "--out", other)
    for f in ("geometry.json", "geometry.bin"):
        shutil.copy(other / f, mixed / f)
    r = cli("animate", mixed, "--out", tmp_path / "x.gif", check=False)
    assert r.returncode == 2
    assert "not of the run beside it" in r.stderr
    assert not (tmp_path / "x.gif").exists()
    r = cli("animate", case3, "--out", tmp_path / "x.png", check=False)
    assert r.returncode == 2 and ".gif or an .mp4" in r.stderr


def test_a_run_still_going_or_killed_is_refused_with_what_to_do(case3, tmp_path):
    # what a killed run leaves (run.json "running", the .partial files): flexsim view draws it so
    # far (tests/viewer_test.py), an animation waits for the whole run
    killed = tmp_path / "killed"
    shutil.copytree(case3, killed)
    for f in ("geometry.bin", "timeseries.csv"):
        (killed / f).rename(killed / (f + ".partial"))
    run = json.loads((killed / "run.json").read_text())
    run["status"] = "running"
    (killed / "run.json").write_text(json.dumps(run))
    r = cli("animate", killed, "--out", tmp_path / "x.gif", check=False)
    assert r.returncode == 2 and not (tmp_path / "x.gif").exists()
    assert "status running: the run is still going or was killed" in r.stderr and "--from" in r.stderr, r.stderr
    v = cli("view", killed)
    assert "partial" in v.stdout and (tmp_path / "killed.view.html").exists() and not (killed / "view.html").exists()


@pytest.fixture(scope="module")
def spatial(tmp_path_factory):
    d = tmp_path_factory.mktemp("anim3") / "free_arm_3"
    cli("run", scene_path("spatial/free_arm_3.yaml"), "--t-end", "30", "--out", d)   # the three joints turning
    return d


def test_a_spatial_run_as_a_3d_gif_with_its_grid_and_axes(spatial, tmp_path):
    # geometry.json dims 3: a fixed 3D view (the viewer's default camera), the grid under the system and the axes
    out = tmp_path / "s.gif"
    r = cli("animate", spatial, "--out", out, "--duration", "2", "--fps", "10", "--width", "320")
    assert "20 frames" in r.stderr
    im = Image.open(out)
    assert im.n_frames == 20 and im.size[0] == 320
    im.seek(0)
    first = np.asarray(im.convert("RGB")).copy()
    im.seek(19)
    last = np.asarray(im.convert("RGB"))
    assert (first != last).any(axis=2).sum() > 50   # the arm has turned
    red = lambda a: ((a[..., 0] > 180) & (a[..., 1] < 90) & (a[..., 2] < 90)).sum()
    assert red(first) > 10 and red(last) > 10
    grid = lambda a: (np.abs(a.astype(int) - 0xe3).max(axis=2) <= 6).sum()   # the grid's #e3e3e3
    assert grid(first) > 200
    blue = lambda a: ((a[..., 2] > 150) & (a[..., 0] < 60)).sum()   # the slewing segments' #1565c0
    assert blue(first) > 30


def test_a_spatial_run_as_an_mp4(spatial, tmp_path):
    out = tmp_path / "s.mp4"
    assert flexsim.animate.animate(str(spatial), str(out), duration=1, fps=8) == 8
    probe = subprocess.run(["/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=codec_name,nb_read_frames", "-of", "json", str(out)], capture_output=True, text=True,
                           check=True)
    s = json.loads(probe.stdout)["streams"][0]
    assert s["codec_name"] == "h264" and int(s["nb_read_frames"]) == 8
    assert not list(tmp_path.glob("*.partial*"))


def test_the_spatial_view_is_the_viewers_default_camera():
    # one camera for the page and the animation: viewer/view3d.js's reset() against animate.py's constants
    js = (pathlib.Path(__file__).parents[2] / "viewer" / "view3d.js").read_text()
    m = re.search(r"cam\.a = ([0-9.]+) \* Math\.PI / 180; cam\.e = ([0-9.]+) \* Math\.PI / 180;", js)
    assert m, "viewer/view3d.js: no default camera in reset()"
    assert (float(m[1]), float(m[2])) == (flexsim.animate.VIEW_AZIMUTH_DEG, flexsim.animate.VIEW_ELEVATION_DEG)
