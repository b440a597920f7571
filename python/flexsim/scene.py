"""Scenes: loaded, parsed and validated by flexsim's C++ scene parser (the command line's)."""

import json
import os
import re

from . import _core
from .errors import SceneError

_PART = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


class Scene:
    """A validated scene (docs/scenes.md).  Build one with :meth:`load`, :meth:`from_yaml` or
    :meth:`from_dict`; every one raises :class:`flexsim.SceneError` for a scene that
    ``flexsim check`` refuses, with the same message."""

    def __init__(self, core):
        self._core = core

    @classmethod
    def load(cls, path):
        return cls(_core.Scene.load(os.fspath(path)))

    @classmethod
    def from_yaml(cls, text, name="<string>"):
        return cls(_core.Scene.parse(text, name))

    @classmethod
    def from_dict(cls, d, name="<dict>"):
        # JSON text is YAML: the same parser, the same checks.  One key a line, so that
        # SceneError.line points at the key in this text (Scene.text).
        return cls(_core.Scene.parse(json.dumps(d, indent=1, default=_plain), name))

    @property
    def name(self):
        return self._core.name

    @property
    def path(self):
        """The file it came from (``<string>``, ``<dict>`` otherwise)."""
        return self._core.path

    @property
    def text(self):
        """The scene's text as parsed (for from_dict: the JSON text)."""
        return self._core.text

    def to_dict(self):
        """The scene as plain Python data (dicts, lists, numbers, strings), as written."""
        return self._core.tree()

    def to_yaml(self):
        """The scene as block-style YAML text (comments of the file are not kept)."""
        return self._core.yaml()

    def replace(self, changes):
        """A validated copy with changed values: ``{"units[0].payload.mass": 800, ...}``.  Missing
        mappings on the way are created; a value of None removes the key."""
        d = self.to_dict()
        for path, value in changes.items():
            _set(d, path, value, self.path)
        return Scene.from_dict(d, name=self.path if self.path.startswith("<") else self.path + " (replaced)")

    def __reduce__(self):
        # pickled as its text (for multiprocessing and Dask studies), parsed again on loading
        return (_core_scene, (self.text, self.path))

    def __repr__(self):
        return f"<flexsim.Scene {self.name!r} from {self.path}>"


def _core_scene(text, name):
    return Scene(_core.Scene.parse(text, name))


def _plain(v):
    """numpy scalars and arrays as the plain numbers and lists JSON takes."""
    if hasattr(v, "tolist"):
        return v.tolist()
    raise TypeError(f"{type(v).__name__} is not a scene value (numbers, strings, lists, dicts)")


def _set(d, path, value, file):
    def fail(reason):
        raise SceneError(f"{file}: {path}: {reason}", file, path, 0, reason)

    steps = []
    for part in path.split("."):
        m = _PART.match(part)
        if not m:
            fail("not a key path (write e.g. units[0].payload.mass)")
        steps.append(m.group(1))
        steps.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    node = d
    for i, step in enumerate(steps):
        last = i == len(steps) - 1
        if isinstance(step, int):
            if not isinstance(node, list) or step >= len(node):
                fail(f"no element [{step}] (a list of {len(node) if isinstance(node, list) else 0})")
            if last:
                node[step] = value
            else:
                node = node[step]
        else:
            if not isinstance(node, dict):
                fail(f"`{step}` is inside a value that is not a mapping")
            if last:
                if value is None:
                    node.pop(step, None)
                else:
                    node[step] = value
            else:
                if node.get(step) is None:
                    node[step] = [] if isinstance(steps[i + 1], int) else {}
                node = node[step]
