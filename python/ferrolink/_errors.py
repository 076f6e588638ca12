"""The exceptions ferrolink raises (the native module creates them by name)."""


class FerrolinkError(Exception):
    """Base class of every ferrolink exception."""


class DiagramError(FerrolinkError, ValueError):
    """The diagram (or an override in ``set=``) has errors.

    ``str(e)`` is the whole message as ``ferrolink check`` prints it (every error with
    its source line and caret); ``file``, ``line`` and ``column`` locate the first one,
    ``message`` says what is wrong there, and ``errors`` lists every error as
    ``(file, line, column, message)``.
    """

    def __init__(self, rendered, file, line, column, errors):
        super().__init__(rendered)
        self.file = file
        self.line = line
        self.column = column
        self.errors = list(errors)
        self.message = self.errors[0][3] if self.errors else rendered


class LogError(FerrolinkError, OSError):
    """A log could not be read (not an MCAP file, damaged) or written."""


class SimulationError(FerrolinkError, RuntimeError):
    """The simulation stopped before its end (a non-finite value, ...).

    ``run`` holds the signals up to the failure, as the log would.
    """

    def __init__(self, message, run):
        super().__init__(message)
        self.run = run


class InternalError(FerrolinkError, RuntimeError):
    """A bug in ferrolink (a Rust panic, caught at the boundary)."""
