"""flexsim's exceptions."""


class FlexsimError(Exception):
    """Base of flexsim's own errors."""


class SceneError(FlexsimError, ValueError):
    """A scene that the parser refused: the same checks, and the same message, as the command line.

    Attributes: ``file`` (the file, ``<string>`` or ``<dict>``), ``key`` (the key path, e.g.
    ``units[0].joint.stiffness``; empty for the whole file), ``line`` (1-based, 0 when unknown)
    and ``reason``.
    """

    def __init__(self, message, file="", key="", line=0, reason=""):
        super().__init__(message)
        self.file, self.key, self.line, self.reason = file, key, line, reason


class SolverError(FlexsimError, RuntimeError):
    """The integrator failed.  Attributes: ``t`` (the failure time: where the integrator gave up,
    after the last row; for a controller's refusal, its time), ``last_step`` (s), ``component``
    (the state component that dominated the local error, when known) and ``result`` (a
    :class:`flexsim.Result` with the rows computed up to the failure)."""

    def __init__(self, message, t=0.0, last_step=0.0, component="", result=None):
        super().__init__(message)
        self.t, self.last_step, self.component, self.result = t, last_step, component, result


class FolderError(FlexsimError, OSError):
    """A folder that :meth:`flexsim.Result.save` refuses or cannot write: one that holds another run
    (``save(dir, force=True)`` replaces it), one that cannot be made or written.  Attribute:
    ``folder``.  Nothing of the result is written."""

    def __init__(self, message, folder=""):
        super().__init__(message)
        self.folder = folder


class FlexsimWarning(UserWarning):
    """A validity check that held in a run, or the error estimate's warning: the line that ``flexsim
    run`` prints after ``flexsim: warning:``, issued with :func:`warnings.warn` when a run ends.
    Attribute: ``kind`` (spin | slope | deflection | control_bandwidth | saturation | error_estimate,
    docs/outputs.md)."""

    def __init__(self, message, kind=""):
        super().__init__(message)
        self.kind = kind
