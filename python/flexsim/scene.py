"""Scenes: loaded, parsed and validated by flexsim's C++ scene parser (the command line's)."""

import json
import os

from . import _core
from .errors import SceneError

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
        # the C++ parser's key paths (flexsim/scene.hpp's set_key_paths, control.model's grammar)
        pairs = [(path, None if value is None else json.dumps(value, default=_plain)) for path, value in changes.items()]
        name = self.path if self.path.startswith("<") else self.path + " (replaced)"
        return Scene.from_yaml(self._core.set_key_paths(pairs, self.path), name=name)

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
