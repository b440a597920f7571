"""docs/python.md's sample numbers are the code's: its snippets and the command it shows are run and
their printed numbers compared with the page's text, to the digits shown."""

import contextlib
import io
import os
import re

import flexsim
from conftest import SOURCE, cli, scene_path

DOC = (SOURCE / "docs" / "python.md").read_text()


def blocks_after(marker, n=1):
    """The texts of the n fenced blocks that start after `marker` (their fence lines left out)."""
    at, blocks = DOC.index(marker), []
    for _ in range(n):
        start = DOC.index("```", at)
        body = DOC.index("\n", start) + 1
        at = DOC.index("```", body)
        blocks.append(DOC[body:at])
        at += 3
    return blocks


def test_the_study_snippet_prints_the_pages_numbers():
    code, shown = blocks_after("A study is a loop over validated copies", 2)
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(SOURCE)   # the snippet's scenes/case1.yaml
    try:
        with contextlib.redirect_stdout(out):
            exec(code, {"flexsim": flexsim})
    finally:
        os.chdir(cwd)
    assert out.getvalue() == shown


def test_the_modes_command_prints_the_pages_table():
    lines = blocks_after("with every digit:")[0].splitlines()
    assert lines[0] == "$ build/flexsim modes scenes/case1.yaml"
    printed = cli("modes", scene_path("case1.yaml")).stdout
    assert [x.rstrip() for x in printed.splitlines()] == [x.rstrip() for x in lines[1:]]


def test_the_bytes_of_a_geometry_row_of_case1():
    said = int(re.search(r"16 bytes a point: (\d+) B a row of case 1", " ".join(DOC.split())).group(1))
    res = flexsim.Simulation(flexsim.Scene.load(scene_path("case1.yaml")), t_end=2).run()
    assert res.geometry[0].nbytes == said == 16 * res.geometry.shape[1]
