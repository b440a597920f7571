"""Scenes from Python: the C++ parser's validation, its messages, and the dict/YAML round trips."""

import json

import pytest

import flexsim
from conftest import SOURCE, cli, scene_path

BAD = sorted((SOURCE / "tests" / "scenes" / "bad").glob("*.yaml"))


def test_version():
    assert flexsim.__version__ and flexsim.__version__[0].isdigit()


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_scene_raises_the_command_lines_error(path):
    r = cli("check", path, check=False)
    assert r.returncode == 2
    with pytest.raises(flexsim.SceneError) as e:
        flexsim.Scene.load(path)
    # the command line prints "flexsim: MESSAGE"
    assert r.stderr.strip() == "flexsim: " + str(e.value)
    expect_key = path.read_text().splitlines()[0].split("expect-key:")[1].strip()
    assert e.value.key == ("" if expect_key == "(none)" else expect_key)
    assert e.value.file == str(path) and e.value.reason and str(e.value).endswith(e.value.reason)
    if e.value.line:
        assert str(e.value).startswith(f"{path}:{e.value.line}: ")


def test_bad_scene_from_text_and_dict_name_the_key_and_line():
    good = flexsim.Scene.load(scene_path("case1.yaml"))
    d = good.to_dict()
    d["units"][0]["joint"]["stiffness"] = -1
    with pytest.raises(flexsim.SceneError) as e:
        flexsim.Scene.from_dict(d)
    assert e.value.key == "units[0].joint.stiffness" and e.value.reason == "must be > 0"
    assert e.value.file == "<dict>"
    # the line is the key's line in the JSON text that from_dict hands to the parser
    assert '"stiffness": -1' in json.dumps(d, indent=1).splitlines()[e.value.line - 1]
    text = good.to_yaml().replace("stiffness: 1e4", "stiffnes: 1e4")
    with pytest.raises(flexsim.SceneError) as e:
        flexsim.Scene.from_yaml(text)
    assert e.value.key == "units[0].joint.stiffnes" and "did you mean `stiffness`" in e.value.reason
    assert e.value.file == "<string>"
    assert "stiffnes:" in text.splitlines()[e.value.line - 1]


def test_missing_file():
    with pytest.raises(flexsim.SceneError) as e:
        flexsim.Scene.load("/nonexistent/scene.yaml")
    assert e.value.reason == "cannot open the file"


@pytest.mark.parametrize("name", ["case1.yaml", "case3.yaml", "fig8.yaml", "cantilever.yaml"])
def test_round_trips(name):
    s = flexsim.Scene.load(scene_path(name))
    d = s.to_dict()
    assert flexsim.Scene.from_dict(d).to_dict() == d
    assert flexsim.Scene.from_yaml(s.to_yaml()).to_dict() == d


def test_to_dict_types():
    d = flexsim.Scene.load(scene_path("case1.yaml")).to_dict()
    assert d["environment"]["altitude"] == 400e3 and isinstance(d["environment"]["altitude"], float)
    assert d["platform"]["mass"] == 120000 and isinstance(d["platform"]["mass"], int)
    assert d["platform"]["deflection"]["initial"] == [1.0]
    assert d["simulation"]["integrator"] == "bdf"


def test_replace_changes_values_and_validates():
    s = flexsim.Scene.load(scene_path("case1.yaml"))
    r = s.replace({"units[0].payload.mass": 800, "simulation.t_end": 10, "units[0].payload.inertia": 5})
    d = r.to_dict()
    assert d["units"][0]["payload"] == {"mass": 800, "inertia": 5}
    assert d["simulation"]["t_end"] == 10
    assert s.to_dict()["units"][0]["payload"] == {"mass": 400}   # the original is unchanged
    assert "payload" not in s.replace({"units[0].payload": None}).to_dict()["units"][0]
    with pytest.raises(flexsim.SceneError) as e:
        s.replace({"units[3].payload.mass": 1})
    assert e.value.key == "units[3].payload.mass"
    with pytest.raises(flexsim.SceneError) as e:
        s.replace({"units[0].payload.mass": -1})
    assert e.value.key == "units[0].payload.mass" and e.value.reason == "must be >= 0"


def test_numpy_values_and_pickling():
    import pickle

    import numpy as np

    s = flexsim.Scene.load(scene_path("case1.yaml"))
    r = s.replace({"units[0].payload.mass": np.int64(800), "platform.deflection.initial": np.array([0.5])})
    assert r.to_dict()["units"][0]["payload"]["mass"] == 800
    assert r.to_dict()["platform"]["deflection"]["initial"] == [0.5]
    back = pickle.loads(pickle.dumps(r))
    assert back.to_dict() == r.to_dict() and back.path == r.path and back.text == r.text
    with pytest.raises(TypeError):
        s.replace({"units[0].payload.mass": object()})
