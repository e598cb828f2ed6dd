"""The exceptions of the sinew package."""


class Error(Exception):
    """Base class of every error the sinew package raises."""


class LoadError(Error):
    """Bad input: a limb, table or reflex file that cannot be used.

    The message is sinew's GCC style ``file:line: message`` (``file: message`` when the
    problem is not tied to a line). The attributes ``file`` and ``line`` hold the parts
    (``""`` and ``0`` when absent) and ``msg`` the bare sentence.
    """

    def __init__(self, message, file="", line=0, msg=None):
        super().__init__(message)
        self.file = file
        self.line = line
        self.msg = message if msg is None else msg


class SimulationError(Error):
    """A step failed: the message names the time and the muscle or body (numerical failure
    or runaway), or says why the step was refused (a non-finite input, a stopping
    controller). After a numerical failure the data is failed until ``reset()`` or
    ``set_state()``; the process goes on.
    """

    def __init__(self, message, file="", line=0, msg=None):
        super().__init__(message)
        self.file = file
        self.line = line
        self.msg = message if msg is None else msg


class Stopped(Error):
    """A whole run (:func:`sinew.run_cli`) was stopped by its ``poll`` callback."""


def from_c(cls, err):
    """An exception of class cls from a filled sinew_error structure."""
    return cls(err.text(), err.file.decode("utf-8", "replace"), err.line, err.msg.decode("utf-8", "replace"))
