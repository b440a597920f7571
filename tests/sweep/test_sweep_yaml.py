"""The sweep file is read by the scene files' reader (yaml-cpp, YAML 1.2's core schema through
flexsim._core.load_yaml): a value means the same in a sweep file as in a scene file."""

import pytest

from flexsim import Scene, SceneError
from flexsim.sweeps import Spec, SweepError, build_cases

from conftest import SOURCE

CANTILEVER = (SOURCE / "scenes" / "cantilever.yaml").read_text()


def scene_file(tmp_path, mass, full):
    """cantilever.yaml with the link's mass and output.full written as given."""
    text = CANTILEVER.replace("slewing: {mass: 200,", f"slewing: {{mass: {mass},") + f"output:\n  full: {full}\n"
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return Scene.load(path)


def sweep_file(tmp_path, mass, full):
    """A sweep of cantilever.yaml whose overrides write the same two values, block style."""
    path = tmp_path / "sweep.yaml"
    path.write_text(f"scene: {SOURCE / 'scenes' / 'cantilever.yaml'}\n"
                    "overrides:\n"
                    f"  units[0].slewing.mass: {mass}\n"
                    f"  output.full: {full}\n"
                    "metrics:\n"
                    "  peak: max_abs(tip_defl_1)\n")
    [case] = build_cases(Spec(path))
    return case.scene


def outcome(read, *args):
    """(mass, full) as the scene holds them, or "refused"."""
    try:
        d = read(*args).to_dict()
    except (SceneError, SweepError):
        return "refused"
    return d["units"][0]["slewing"]["mass"], d.get("output", {}).get("full")


# YAML 1.2 core schema: 5e3, .5 and 010 are numbers; 1_000 (YAML 1.1), 0x10 (the scene parser takes
# no hex), inf, yes/no/on (1.1 booleans) and quoted numbers are not numbers; the scene parser's
# booleans are true and false only (not the core schema's True, FALSE)
@pytest.mark.parametrize("mass", ["5e3", "5.0e3", "1e-3", ".5", "+7", "010", "200", "2.5E+2",
                                  "0x10", "1_000", "inf", ".inf", ".nan", "'200'", "yes", "-5"])
@pytest.mark.parametrize("full", ["true", "false", "True", "FALSE", "yes", "no", "on"])
def test_a_value_means_the_same_in_a_sweep_file_and_a_scene_file(tmp_path, mass, full):
    in_scene = outcome(scene_file, tmp_path, mass, full)
    assert outcome(sweep_file, tmp_path, mass, full) == in_scene
    if mass in ("5e3", "5.0e3") and full == "true":
        assert in_scene == (5000.0, True)       # what PyYAML's YAML 1.1 read as strings


def test_sweep_file_errors_carry_their_line(tmp_path):
    path = tmp_path / "sweep.yaml"
    path.write_text(f"scene: {SOURCE / 'scenes' / 'cantilever.yaml'}\n"
                    "metrics:\n"
                    "  peak: max_abs(tip_defl_1)\n"
                    "monte_carlo:\n"
                    "  samples: 5e2\n"
                    "  vary: {\"units[0].slewing.mass\": {normal: [200, 5]}}\n")
    with pytest.raises(SweepError) as e:
        Spec(path)
    assert str(e.value).startswith(f"{path}:5: monte_carlo.samples: the number of samples, an integer")
    path.write_text("metrics: [1, 2\nscene: x\n")
    with pytest.raises(SweepError) as e:
        Spec(path)
    assert str(e.value).startswith(f"{path}:2: YAML syntax error") and e.value.line == 2


def test_scene_values_that_are_not_numbers_stay_strings_through_replace():
    # Scene.to_dict (the tree a sweep's replace edits) read numbers with strtod: `0x10` became
    # 16.0, so a scene named 0x10 was renamed 16.0 by any replace; `+-5` was -5
    scene = Scene.from_yaml(CANTILEVER.replace("name: cantilever", "name: 0x10"))
    assert scene.to_dict()["name"] == "0x10"
    assert scene.replace({"simulation.t_end": 1}).name == "0x10"
    named_true = Scene.from_yaml(CANTILEVER.replace("name: cantilever", "name: True"))
    assert named_true.replace({"simulation.t_end": 1}).name == "True"


@pytest.mark.parametrize("setting, reason", [("save_runs: yes", "true or false, found 'yes'"),
                                             ("case_timeout: 0", "a number > 0, found 0"),
                                             ("case_timeout: 1 min", "a number > 0, found '1 min'")])
def test_settings_are_checked_with_their_line(tmp_path, setting, reason):
    path = tmp_path / "sweep.yaml"
    path.write_text(f"scene: {SOURCE / 'scenes' / 'cantilever.yaml'}\n"
                    "metrics: {peak: max_abs(tip_defl_1)}\n"
                    f"settings:\n  {setting}\n")
    with pytest.raises(SweepError) as e:
        Spec(path)
    assert str(e.value).startswith(f"{path}:4: settings.{setting.split(':')[0]}: ") and reason in str(e.value)
