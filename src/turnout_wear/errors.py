"""Typed errors raised by turnout-wear.

Every error a user can provoke with bad input is one of these, so the CLI can print a one-line message
and exit with code 2 instead of a traceback.
"""

from __future__ import annotations


class TurnoutWearError(Exception):
    """Base class of every error turnout-wear raises on purpose."""


class ProfileFormatError(TurnoutWearError, ValueError):
    """A profile file (or text) cannot be read.

    Parameters
    ----------
    message : str
        What is wrong.
    path : str or None
        The file, if any.
    line : int or None
        1-based line number in the file, if the fault is on one line.
    point : int or None
        0-based index of the profile point at fault (in the points as given), if one is.
    """

    def __init__(self, message: str, path: str | None = None, line: int | None = None,
                 point: int | None = None):
        self.message = message
        self.path = None if path is None else str(path)
        self.line = line
        self.point = point
        super().__init__(self._format())

    def _format(self) -> str:
        if self.path is None and self.line is None:
            return self.message  # a Profile built from arrays: no file to name
        where = self.path or "<text>"
        if self.line is not None:
            where = f"{where}:{self.line}"
        return f"{where}: {self.message}"


class UnitError(TurnoutWearError, ValueError):
    """Values are of an implausible magnitude for the unit expected (e.g. metres given where mm are)."""

    def __init__(self, message: str, path: str | None = None, suggestion: str | None = None):
        self.message = message
        self.path = None if path is None else str(path)
        self.suggestion = suggestion
        text = message if self.path is None else f"{self.path}: {message}"
        if suggestion:
            text = f"{text} ({suggestion})"
        super().__init__(text)


class ScenarioError(TurnoutWearError, ValueError):
    """A scenario, design or parameter file has a bad field.

    Parameters
    ----------
    field : str
        Dotted name of the offending key (``"wear.model"``, ``"vehicle.car_body.mass_kg"``).
    message : str
        What is wrong with it.
    path : str or None
        The file, if any.
    """

    def __init__(self, field: str, message: str, path: str | None = None):
        self.field = field
        self.message = message
        self.path = None if path is None else str(path)
        prefix = f"{self.path}: " if self.path else ""
        super().__init__(f"{prefix}{field}: {message}")


class ConvergenceError(TurnoutWearError, RuntimeError):
    """An iterative solver did not converge (contact search, semi-Hertz load equilibrium, integrator)."""


class ContactLossError(TurnoutWearError, RuntimeError):
    """A wheel lost contact or climbed the flange during a dynamic run.

    Attributes
    ----------
    time : float
        Simulation time of the event (s).
    x : float
        Position along the route (m).
    wheel : str
        Wheel label such as ``"car1_ws1_left"``.
    """

    def __init__(self, message: str, time: float, x: float, wheel: str):
        self.time = time
        self.x = x
        self.wheel = wheel
        super().__init__(f"{message} (wheel {wheel}, t = {time:.4f} s, x = {x:.3f} m)")


class RunExistsError(TurnoutWearError, FileExistsError):
    """An output directory already holds results and ``--force`` was not given."""


class CheckpointError(TurnoutWearError, RuntimeError):
    """A checkpoint that cannot be trusted (damaged, incomplete, or written for another scenario):
    resuming is refused, and the message says what differs."""

    def __init__(self, path, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{path}: cannot resume: {reason}")


class RunLockedError(TurnoutWearError, RuntimeError):
    """Another process is writing the run directory."""


class RunOutputError(TurnoutWearError, OSError):
    """The run directory cannot be written: read-only, full, no permission, quota exceeded.

    Attributes
    ----------
    path : str
        The file or directory that could not be written.
    reason : str
        What the system said (``"No space left on device"``), with its errno.
    errno : int or None
        The errno of the underlying :class:`OSError` (28: disk full, 30: read-only file system).
    """

    def __init__(self, path, reason: str, errno: int | None = None, hint: str = ""):
        self.path = str(path)
        self.reason = reason
        self.hint = hint
        text = f"{self.path}: cannot write the run directory: {reason}"
        if hint:
            text = f"{text}; {hint}"
        self._text = text
        super().__init__(text)
        self.errno = errno
        self.filename = self.path

    def __str__(self) -> str:  # OSError's own str() would show only the errno and the file name
        return self._text

    def __reduce__(self):
        return (type(self), (self.path, self.reason, self.errno, self.hint))
