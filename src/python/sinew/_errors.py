"""The exceptions of the sinew package."""


class Error(Exception):
    """Base class of every error the sinew package raises.

    ``str(e)`` is the message (sinew's GCC style ``file:line: message`` where the error is
    tied to a file); the attributes ``file`` and ``line`` hold the parts (``""`` and ``0``
    when absent) and ``msg`` the bare sentence.
    """

    def __init__(self, message="", file="", line=0, msg=None):
        super().__init__(message)
        self.file = file
        self.line = line
        self.msg = message if msg is None else msg

    def __reduce__(self):  # pickles (a sweep's worker sends it back) with its parts
        return (type(self), (str(self), self.file, self.line, self.msg))


class LoadError(Error):
    """Bad input: a limb, table or reflex file that cannot be used.

    The message is sinew's GCC style ``file:line: message`` (``file: message`` when the
    problem is not tied to a line). The attributes ``file`` and ``line`` hold the parts
    (``""`` and ``0`` when absent) and ``msg`` the bare sentence.
    """


class SimulationError(Error):
    """A step failed: the message names the time and the muscle or body (numerical failure
    or runaway), or says why the step was refused (a non-finite input, a stopping
    controller). After a numerical failure the data is failed until ``reset()`` or
    ``set_state()``; the process goes on.
    """


class Stopped(Error):
    """A whole run (:func:`sinew.run_cli`) was stopped by its ``poll`` callback."""


class HoldError(Error):
    """A pose that cannot be held (:func:`sinew.hold`, :meth:`sinew.Data.hold`): no
    excitations in [cocontraction, 1] balance it within the tolerance. The message names the
    joint and its residual torque; ``joint`` (its name), ``result`` (the best
    :class:`sinew.Hold` found: excitation, residual, ...) are attributes.
    """

    def __init__(self, message="", file="", line=0, msg=None, joint=None, result=None):
        super().__init__(message, file, line, msg)
        self.joint = joint
        self.result = result

    def __reduce__(self):
        return (type(self), (str(self), self.file, self.line, self.msg, self.joint, self.result))


def from_c(cls, err):
    """An exception of class cls from a filled sinew_error structure."""
    return cls(err.text(), err.file.decode("utf-8", "replace"), err.line, err.msg.decode("utf-8", "replace"))
