"""ctypes bindings of the C library libsinew-sim (the public API sinew/sinew.h).

This module finds and loads the shared library, declares the C structures and the
prototypes of every function of sinew.h, and turns a ``sinew_error`` into a message.
Nothing here is public API: use the classes of :mod:`sinew`.

The library is looked for, in order:

1. beside this file (``libsinew-sim.so``: the build tree's ``build/python/sinew``);
2. in ``_paths.LIBDIR`` when the module ``_paths`` exists (written by ``cmake --install``);
3. through ``ctypes.util.find_library("sinew-sim")`` (the system's library path).

The environment variable ``SINEW_LIBRARY`` (a path to the .so) overrides all three.

The library is loaded with :class:`ctypes.CDLL` (never ``PyDLL``), so the GIL is released
during every foreign call, ``sinew_step`` included.
"""

import ctypes
import ctypes.util
import os

from ._errors import Error

c_double_p = ctypes.POINTER(ctypes.c_double)

SINEW_PATH_MAX = 4096

# sinew_kind
JOINT, MUSCLE, BODY = 0, 1, 2

# sinew_input
INPUTS = ("excitation", "excitation_rate", "gamma_dynamic", "gamma_static", "joint_torque")
INPUT_PER_JOINT = {"joint_torque"}

# sinew_output
OUTPUTS = ("q", "qd", "lmt", "vmt", "lce", "vce", "ace", "force", "activation", "u_eff",
           "ia", "ii", "ib", "power", "energy", "excitation_used")
OUTPUT_PER_JOINT = {"q", "qd"}

# sinew_record
RECORD_KINEMATICS, RECORD_MUSCLES, RECORD_AFFERENTS, RECORD_STO = 1, 2, 4, 8


class sinew_error(ctypes.Structure):
    """struct sinew_error: file, line and message of what went wrong."""

    _fields_ = [("file", ctypes.c_char * SINEW_PATH_MAX),
                ("line", ctypes.c_int),
                ("msg", ctypes.c_char * 512)]

    def text(self):
        """The error as ``file:line: msg``, ``file: msg`` or ``msg`` (sinew's GCC style)."""
        f = self.file.decode("utf-8", "replace")
        m = self.msg.decode("utf-8", "replace")
        if f and self.line > 0:
            return f"{f}:{self.line}: {m}"
        if f:
            return f"{f}: {m}"
        return m


class sinew_options(ctypes.Structure):
    _fields_ = [("dt", ctypes.c_double),
                ("muscles_off", ctypes.c_int),
                ("no_damping", ctypes.c_int),
                ("no_afferents", ctypes.c_int)]


CONTROLLER = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)
POLL = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, ctypes.c_double, ctypes.c_void_p)


class sinew_run_options(ctypes.Structure):
    _fields_ = [("duration", ctypes.c_double),
                ("dt", ctypes.c_double),
                ("out_dt", ctypes.c_double),
                ("q0", c_double_p),
                ("excitation", ctypes.c_char_p),
                ("fusimotor", ctypes.c_char_p),
                ("reflex", ctypes.c_char_p),
                ("perturb", ctypes.c_char_p),
                ("out_dir", ctypes.c_char_p),
                ("muscles_off", ctypes.c_int),
                ("no_damping", ctypes.c_int),
                ("movie", ctypes.c_int),
                ("frames", ctypes.c_int),
                ("fps", ctypes.c_int),
                ("width", ctypes.c_int),
                ("height", ctypes.c_int),
                ("camera", ctypes.c_char_p),
                ("poll", POLL),
                ("user", ctypes.c_void_p),
                ("hold", ctypes.c_int),
                ("cocontraction", ctypes.c_double)]


class sinew_run_result(ctypes.Structure):
    _fields_ = [("rows", ctypes.c_long),
                ("frames", ctypes.c_long),
                ("steps", ctypes.c_long),
                ("wall_s", ctypes.c_double),
                ("movie", ctypes.c_int)]


class sinew_replay_options(ctypes.Structure):
    _fields_ = [("kinematics", ctypes.c_char_p),
                ("excitation", ctypes.c_char_p),
                ("fusimotor", ctypes.c_char_p),
                ("dt", ctypes.c_double),
                ("out_dt", ctypes.c_double),
                ("out_dir", ctypes.c_char_p),
                ("poll", POLL),
                ("user", ctypes.c_void_p),
                ("movie", ctypes.c_int),
                ("frames", ctypes.c_int),
                ("fps", ctypes.c_int),
                ("width", ctypes.c_int),
                ("height", ctypes.c_int),
                ("camera", ctypes.c_char_p)]


class sinew_replay_result(ctypes.Structure):
    _fields_ = [("rows", ctypes.c_long),
                ("span", ctypes.c_double),
                ("plotted", ctypes.c_int * 2),
                ("rigid_mean", ctypes.c_double * 2),
                ("rigid_max", ctypes.c_double * 2),
                ("frames", ctypes.c_long)]


def _candidates():
    env = os.environ.get("SINEW_LIBRARY")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    yield os.path.join(here, "libsinew-sim.so")
    try:
        from . import _paths  # written by cmake --install
    except ImportError:
        _paths = None
    if _paths is not None and getattr(_paths, "LIBDIR", None):
        yield os.path.join(_paths.LIBDIR, "libsinew-sim.so")
        yield os.path.join(_paths.LIBDIR, "libsinew-sim.so.0")
    found = ctypes.util.find_library("sinew-sim")
    if found:
        yield found


def _load_library():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(f"{path} (missing)")
            continue
        try:
            return ctypes.CDLL(path), path  # CDLL: every call releases the GIL
        except OSError as e:
            tried.append(f"{path} ({e})")
    raise ImportError("sinew: cannot find libsinew-sim; tried: " + "; ".join(tried or ["nothing"]))


lib, LIBRARY_PATH = _load_library()


def _proto(name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


_P = ctypes.c_void_p
_E = ctypes.POINTER(sinew_error)
_I = ctypes.c_int
_D = ctypes.c_double
_S = ctypes.c_char_p

sinew_load = _proto("sinew_load", _P, _S, _E)
sinew_load_overrides = _proto("sinew_load_overrides", _P, _S, ctypes.POINTER(ctypes.c_char_p), c_double_p, _I, _E)
sinew_model_free = _proto("sinew_model_free", None, _P)
sinew_model_count = _proto("sinew_model_count", _I, _P, _I)
sinew_model_name = _proto("sinew_model_name", _S, _P, _I, _I)
sinew_model_index = _proto("sinew_model_index", _I, _P, _I, _S)
sinew_model_title = _proto("sinew_model_title", _S, _P)
sinew_model_file = _proto("sinew_model_file", _S, _P)
sinew_model_dt = _proto("sinew_model_dt", _D, _P)
sinew_joint_range = _proto("sinew_joint_range", None, _P, _I, c_double_p, c_double_p, c_double_p)

sinew_data_new = _proto("sinew_data_new", _P, _P, c_double_p, ctypes.POINTER(sinew_options), _E)
sinew_data_free = _proto("sinew_data_free", None, _P)
sinew_reset = _proto("sinew_reset", _I, _P, c_double_p, _E)
sinew_data_model = _proto("sinew_data_model", _P, _P)
sinew_time = _proto("sinew_time", _D, _P)
sinew_dt = _proto("sinew_dt", _D, _P)
sinew_failed = _proto("sinew_failed", _I, _P)
sinew_path_name = _proto("sinew_path_name", _S, _I)
sinew_path_available = _proto("sinew_path_available", _I, _I)
sinew_data_path = _proto("sinew_data_path", _S, _P)
sinew_set_path = _proto("sinew_set_path", _I, _P, _S, _E)
sinew_inputs = _proto("sinew_inputs", c_double_p, _P, _I)
sinew_outputs = _proto("sinew_outputs", c_double_p, _P, _I)
sinew_output_name = _proto("sinew_output_name", _S, _I)
sinew_input_name = _proto("sinew_input_name", _S, _I)
sinew_step = _proto("sinew_step", _I, _P, _I, _E)
sinew_set_controller = _proto("sinew_set_controller", None, _P, CONTROLLER, _P)

sinew_load_excitation = _proto("sinew_load_excitation", _I, _P, _S, _E)
sinew_load_fusimotor = _proto("sinew_load_fusimotor", _I, _P, _S, _E)
sinew_load_perturbation = _proto("sinew_load_perturbation", _I, _P, _S, _E)
sinew_load_reflexes = _proto("sinew_load_reflexes", _I, _P, _S, _E)
sinew_reflex_min_delay = _proto("sinew_reflex_min_delay", _I, _P)

sinew_state_size = _proto("sinew_state_size", ctypes.c_size_t, _P)
sinew_get_state = _proto("sinew_get_state", _I, _P, _P, ctypes.c_size_t, _E)
sinew_set_state = _proto("sinew_set_state", _I, _P, _P, ctypes.c_size_t, _E)

sinew_set_kinematics = _proto("sinew_set_kinematics", _I, _P, c_double_p, c_double_p, _E)

sinew_recorder_open = _proto("sinew_recorder_open", _P, _P, _S, _I, ctypes.c_long, _E)
sinew_recorder_row = _proto("sinew_recorder_row", None, _P, _P)
sinew_recorder_commit = _proto("sinew_recorder_commit", _I, _P, _E)
sinew_recorder_free = _proto("sinew_recorder_free", None, _P)

sinew_run = _proto("sinew_run", _I, _P, ctypes.POINTER(sinew_run_options), ctypes.POINTER(sinew_run_result), _E)
sinew_replay = _proto("sinew_replay", _I, _P, ctypes.POINTER(sinew_replay_options),
                      ctypes.POINTER(sinew_replay_result), _E)


def check_names():
    """Check that the library's input and output names agree with this module's tables."""
    for i, n in enumerate(OUTPUTS):
        got = sinew_output_name(i)
        if got is None or got.decode() != n:
            raise Error(f"libsinew-sim output {i} is {got!r}, the package expects {n!r}: rebuild both")
    for i, n in enumerate(INPUTS):
        got = sinew_input_name(i)
        if got is None or got.decode() != n:
            raise Error(f"libsinew-sim input {i} is {got!r}, the package expects {n!r}: rebuild both")


check_names()


def fspath(p, what="path", none_ok=True):
    """A path (str, bytes or os.PathLike) as bytes for C; None stays None where none_ok.
    TypeError for anything else, ValueError for a NUL byte (C would cut the path there)."""
    if p is None:
        if none_ok:
            return None
        raise TypeError(f"{what} must be a str or os.PathLike, not None")
    if not isinstance(p, (str, bytes, os.PathLike)):
        raise TypeError(f"{what} must be a str or os.PathLike, not {type(p).__name__}")
    b = os.fsencode(os.fspath(p))
    if b"\0" in b:
        raise ValueError(f"{what} {p!r} contains a NUL byte")
    return b


def c_name(s, what):
    """A name or key (str without NUL) as bytes for C."""
    if not isinstance(s, str):
        raise TypeError(f"{what} must be a str, not {type(s).__name__}")
    if "\0" in s:
        raise ValueError(f"{what} {s!r} contains a NUL byte")
    return s.encode()
