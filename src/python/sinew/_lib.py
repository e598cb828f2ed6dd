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
JOINT, MUSCLE, BODY, SITE, CONTACT = 0, 1, 2, 3, 4

# sinew_input, sinew_output and sinew_record: read from the library's own tables at import
# (sinew_input_info, sinew_output_info, sinew_record_info; below), not mirrored here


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
                ("no_afferents", ctypes.c_int),
                ("path", ctypes.c_char_p)]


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
                ("cocontraction", ctypes.c_double),
                ("format", ctypes.c_int),
                ("compress", ctypes.c_int),
                ("outputs", ctypes.c_char_p),
                ("sto", ctypes.c_int),
                ("labels", ctypes.c_int),
                ("panel", ctypes.c_char_p),
                ("show", ctypes.c_char_p),
                ("controller", ctypes.c_char_p),
                ("path", ctypes.c_char_p)]


FORMAT_CSV, FORMAT_H5 = 0, 1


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
                ("camera", ctypes.c_char_p),
                ("labels", ctypes.c_int),
                ("panel", ctypes.c_char_p),
                ("show", ctypes.c_char_p),
                ("path", ctypes.c_char_p)]


class sinew_replay_result(ctypes.Structure):
    _fields_ = [("rows", ctypes.c_long),
                ("span", ctypes.c_double),
                ("plotted", ctypes.c_int * 2),
                ("rigid_mean", ctypes.c_double * 2),
                ("rigid_max", ctypes.c_double * 2),
                ("frames", ctypes.c_long)]


class sinew_reflex(ctypes.Structure):
    _fields_ = [("from_", ctypes.c_char_p),
                ("afferent", ctypes.c_char_p),
                ("to", ctypes.c_char_p),
                ("gain", ctypes.c_double),
                ("delay", ctypes.c_double),
                ("threshold", ctypes.c_double)]


class sinew_sweep_options(ctypes.Structure):
    _fields_ = [("limb", ctypes.c_char_p),
                ("params_csv", ctypes.c_char_p),
                ("out_dir", ctypes.c_char_p),
                ("jobs", ctypes.c_int),
                ("param_keys", ctypes.POINTER(ctypes.c_char_p)),
                ("param_values", c_double_p),
                ("n_params", ctypes.c_int),
                ("run", sinew_run_options),
                ("poll", ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_void_p)),
                ("user", ctypes.c_void_p),
                ("summary", ctypes.c_char_p)]


class sinew_sweep_result(ctypes.Structure):
    _fields_ = [("runs", ctypes.c_int),
                ("ok", ctypes.c_int),
                ("failed", ctypes.c_int),
                ("first_failed", ctypes.c_int)]


class sinew_hold_options(ctypes.Structure):
    _fields_ = [("cocontraction", ctypes.c_double),
                ("joint_torque", c_double_p),
                ("tolerance", ctypes.c_double),
                ("dt", ctypes.c_double),
                ("path", ctypes.c_char_p)]


class sinew_hold_result(ctypes.Structure):
    _fields_ = [("max_residual", ctypes.c_double),
                ("worst_joint", ctypes.c_int),
                ("iterations", ctypes.c_int)]


class sinew_muscle_params(ctypes.Structure):
    _fields_ = [("l0", ctypes.c_double),
                ("f0", ctypes.c_double),
                ("l0t", ctypes.c_double),
                ("lmt_max", ctypes.c_double),
                ("pennation", ctypes.c_double),
                ("mass", ctypes.c_double)]


# the commands' own runs (sinew_muscle_run, sinew_spindle_run, sinew_still), mirrored for the
# ABI check; the package itself runs them through the command
_progress = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, ctypes.c_void_p)


class sinew_muscle_run_options(ctypes.Structure):
    _fields_ = [("muscle", ctypes.c_char_p),
                ("drive", ctypes.c_char_p),
                ("dt", ctypes.c_double),
                ("out_dt", ctypes.c_double),
                ("out", ctypes.c_char_p),
                ("progress", _progress),
                ("user", ctypes.c_void_p),
                ("path", ctypes.c_char_p)]


class sinew_muscle_run_result(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char * 64),
                ("span", ctypes.c_double),
                ("f0", ctypes.c_double),
                ("lmax", ctypes.c_double)]


class sinew_spindle_run_options(ctypes.Structure):
    _fields_ = [("drive", ctypes.c_char_p),
                ("dt", ctypes.c_double),
                ("out_dt", ctypes.c_double),
                ("out", ctypes.c_char_p),
                ("progress", _progress),
                ("user", ctypes.c_void_p)]


class sinew_spindle_run_result(ctypes.Structure):
    _fields_ = [("rows", ctypes.c_long),
                ("span", ctypes.c_double)]


class sinew_still_options(ctypes.Structure):
    _fields_ = [("q", ctypes.POINTER(ctypes.c_double)),
                ("camera", ctypes.c_char_p),
                ("width", ctypes.c_int),
                ("height", ctypes.c_int),
                ("out", ctypes.c_char_p),
                ("stop", ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p)),
                ("user", ctypes.c_void_p)]


# the public structs in SINEW_ABI_STRUCTS' order (sinew.h): their sizes go to sinew_abi_check
ABI_STRUCTS = (sinew_error, sinew_options, sinew_run_options, sinew_run_result, sinew_replay_options,
               sinew_replay_result, sinew_sweep_options, sinew_sweep_result, sinew_hold_options, sinew_hold_result,
               sinew_muscle_params, sinew_reflex, sinew_muscle_run_options, sinew_muscle_run_result,
               sinew_spindle_run_options, sinew_spindle_run_result, sinew_still_options)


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
sinew_joint_is_slide = _proto("sinew_joint_is_slide", _I, _P, _I)

sinew_data_new = _proto("sinew_data_new", _P, _P, c_double_p, ctypes.POINTER(sinew_options), _E)
sinew_data_free = _proto("sinew_data_free", None, _P)
sinew_reset = _proto("sinew_reset", _I, _P, c_double_p, _E)
sinew_data_model = _proto("sinew_data_model", _P, _P)
sinew_time = _proto("sinew_time", _D, _P)
sinew_dt = _proto("sinew_dt", _D, _P)
sinew_failed = _proto("sinew_failed", _I, _P)
sinew_path_name = _proto("sinew_path_name", _S, _I)
sinew_path_available = _proto("sinew_path_available", _I, _I)


def env_path():
    """SINEW_VM_PATH, for the options' path field (the C library reads no environment): the
    name, encoded, if this build and CPU run that path, else None (the data's own choice)."""
    name = os.environ.get("SINEW_VM_PATH")
    k = 0
    while name:
        known = sinew_path_name(k)
        if known is None:
            return None
        if known.decode() == name:
            return name.encode() if sinew_path_available(k) else None
        k += 1
    return None
sinew_data_path = _proto("sinew_data_path", _S, _P)
sinew_set_path = _proto("sinew_set_path", _I, _P, _S, _E)
sinew_inputs = _proto("sinew_inputs", c_double_p, _P, _I)
sinew_outputs = _proto("sinew_outputs", c_double_p, _P, _I)
sinew_output_name = _proto("sinew_output_name", _S, _I)
sinew_output_unit = _proto("sinew_output_unit", _S, _I)
sinew_clamped_steps = _proto("sinew_clamped_steps", ctypes.c_long, _P)
sinew_input_unit = _proto("sinew_input_unit", _S, _I)
sinew_input_name = _proto("sinew_input_name", _S, _I)
_SP = ctypes.POINTER(ctypes.c_char_p)
_IP = ctypes.POINTER(ctypes.c_int)
sinew_input_count = _proto("sinew_input_count", _I)
sinew_input_info = _proto("sinew_input_info", _I, _I, _SP, _SP, _SP, _IP, _IP, _SP)
sinew_output_count = _proto("sinew_output_count", _I)
sinew_output_info = _proto("sinew_output_info", _I, _I, _SP, _SP, _SP, _IP, _IP, _SP)
sinew_record_count = _proto("sinew_record_count", _I)
sinew_record_info = _proto("sinew_record_info", _I, _I, _IP, _SP, _SP)


def _io_table(count, info):
    """sinew.h's SINEW_INPUT_TABLE or SINEW_OUTPUT_TABLE, row by row in enum order: (name,
    column, unit, kind, width, doc)."""
    rows = []
    for i in range(count()):
        name, column, unit, doc = (ctypes.c_char_p() for _ in range(4))
        kind, width = ctypes.c_int(), ctypes.c_int()
        if info(i, ctypes.byref(name), ctypes.byref(column), ctypes.byref(unit), ctypes.byref(kind),
                ctypes.byref(width), ctypes.byref(doc)):
            raise ImportError(f"sinew: {LIBRARY_PATH} has no row {i} of its input or output table")
        rows.append((name.value.decode(), column.value.decode(), unit.value.decode(), kind.value, width.value,
                     doc.value.decode()))
    return tuple(rows)


# every input and output, described once in sinew.h: the enums' order is the index
INPUT_TABLE = _io_table(sinew_input_count, sinew_input_info)
OUTPUT_TABLE = _io_table(sinew_output_count, sinew_output_info)
INPUTS = tuple(r[0] for r in INPUT_TABLE)
OUTPUTS = tuple(r[0] for r in OUTPUT_TABLE)
INPUT_PER_JOINT = {r[0] for r in INPUT_TABLE if r[3] == JOINT}
OUTPUT_PER_JOINT = {r[0] for r in OUTPUT_TABLE if r[3] == JOINT}
# outputs of the ground contacts: per contact (x y z for the force), per body x y z
OUTPUT_PER_CONTACT = {r[0]: r[4] for r in OUTPUT_TABLE if r[3] == CONTACT}
OUTPUT_PER_BODY = {r[0]: r[4] for r in OUTPUT_TABLE if r[3] == BODY}
# the unit of every output and input ("1": dimensionless) and its line of doc
UNITS = {**{r[0]: r[2] for r in OUTPUT_TABLE}, **{r[0]: r[2] for r in INPUT_TABLE}}
DOCS = {**{r[0]: r[5] for r in OUTPUT_TABLE}, **{r[0]: r[5] for r in INPUT_TABLE}}


def _record_table():
    rows = []
    for i in range(sinew_record_count()):
        flag, name, doc = ctypes.c_int(), ctypes.c_char_p(), ctypes.c_char_p()
        sinew_record_info(i, ctypes.byref(flag), ctypes.byref(name), ctypes.byref(doc))
        rows.append((name.value.decode(), flag.value, doc.value.decode()))
    return tuple(rows)


# sinew_record: RECORD_KINEMATICS = 1, RECORD_MUSCLES = 2, ... as the library numbers them
RECORD_TABLE = _record_table()
for _name, _flag, _doc in RECORD_TABLE:
    globals()["RECORD_" + _name.upper()] = _flag
del _name, _flag, _doc
sinew_step = _proto("sinew_step", _I, _P, _I, _E)
sinew_set_controller = _proto("sinew_set_controller", None, _P, CONTROLLER, _P)

sinew_load_excitation = _proto("sinew_load_excitation", _I, _P, _S, _E)
sinew_load_fusimotor = _proto("sinew_load_fusimotor", _I, _P, _S, _E)
sinew_load_perturbation = _proto("sinew_load_perturbation", _I, _P, _S, _E)
sinew_load_reflexes = _proto("sinew_load_reflexes", _I, _P, _S, _E)
sinew_reflex_min_delay = _proto("sinew_reflex_min_delay", _I, _P)
sinew_load_controller = _proto("sinew_load_controller", _I, _P, _S, _E)
sinew_controller_phase_count = _proto("sinew_controller_phase_count", _I, _P)
sinew_controller_phase_name = _proto("sinew_controller_phase_name", _S, _P, _I)
sinew_controller_phase = _proto("sinew_controller_phase", _I, _P)
sinew_controller_phase_time = _proto("sinew_controller_phase_time", ctypes.c_double, _P)

sinew_state_size = _proto("sinew_state_size", ctypes.c_size_t, _P)
sinew_get_state = _proto("sinew_get_state", _I, _P, _P, ctypes.c_size_t, _E)
sinew_set_state = _proto("sinew_set_state", _I, _P, _P, ctypes.c_size_t, _E)

sinew_set_kinematics = _proto("sinew_set_kinematics", _I, _P, c_double_p, c_double_p, _E)

sinew_recorder_open = _proto("sinew_recorder_open", _P, _P, _S, _I, ctypes.c_long, _E)
sinew_recorder_open_outputs = _proto("sinew_recorder_open_outputs", _P, _P, _S, _I, ctypes.c_long, _S, _E)
sinew_recorder_attr = _proto("sinew_recorder_attr", _I, _P, _S, _S, _E)
sinew_recorder_row = _proto("sinew_recorder_row", None, _P, _P)
sinew_recorder_commit = _proto("sinew_recorder_commit", _I, _P, _E)
sinew_recorder_free = _proto("sinew_recorder_free", None, _P)

sinew_run = _proto("sinew_run", _I, _P, ctypes.POINTER(sinew_run_options), ctypes.POINTER(sinew_run_result), _E)
sinew_replay = _proto("sinew_replay", _I, _P, ctypes.POINTER(sinew_replay_options),
                      ctypes.POINTER(sinew_replay_result), _E)

sinew_muscle_get_params = _proto("sinew_muscle_get_params", _I, _P, _I, ctypes.POINTER(sinew_muscle_params))
sinew_muscle_fibre_count = _proto("sinew_muscle_fibre_count", _I, _P, _I)
sinew_muscle_fibre = _proto("sinew_muscle_fibre", _I, _P, _I, _I, ctypes.POINTER(ctypes.c_char_p),
                            ctypes.POINTER(ctypes.c_double))
sinew_steps = _proto("sinew_steps", ctypes.c_long, _P)

sinew_version = _proto("sinew_version", _S)
sinew_abi_check = _proto("sinew_abi_check", _I, _I, _I, _I, ctypes.POINTER(ctypes.c_size_t), _E)

sinew_state_save = _proto("sinew_state_save", _I, _P, _S, _E)
sinew_state_load = _proto("sinew_state_load", _I, _P, _S, _E)

sinew_pose_geometry = _proto("sinew_pose_geometry", _I, _P, c_double_p, c_double_p, c_double_p, c_double_p, _E)
sinew_body_pose = _proto("sinew_body_pose", _I, _P, _I, c_double_p, c_double_p, _E)
sinew_point = _proto("sinew_point", _I, _P, _I, c_double_p, c_double_p, c_double_p, _E)
sinew_point_jacobian = _proto("sinew_point_jacobian", _I, _P, c_double_p, _I, c_double_p, c_double_p, _E)
sinew_moment_arms = _proto("sinew_moment_arms", _I, _P, c_double_p, _E)
sinew_site = _proto("sinew_site", _I, _P, _I, c_double_p, c_double_p, _E)
sinew_site_frame = _proto("sinew_site_frame", _I, _P, _I, ctypes.POINTER(_I), c_double_p)
sinew_site_jacobian = _proto("sinew_site_jacobian", _I, _P, c_double_p, _I, c_double_p, _E)
sinew_set_reflexes = _proto("sinew_set_reflexes", _I, _P, ctypes.POINTER(sinew_reflex), _I, _E)

sinew_hold = _proto("sinew_hold", _I, _P, c_double_p, ctypes.POINTER(sinew_hold_options), c_double_p, c_double_p,
                    ctypes.POINTER(sinew_hold_result), _E)
sinew_reset_held = _proto("sinew_reset_held", _I, _P, c_double_p, c_double_p, _E)
sinew_write_excitation = _proto("sinew_write_excitation", _I, _P, c_double_p, _S, _E)

sinew_renderer_new = _proto("sinew_renderer_new", _P, _P, _S, _I, _I, _E)
sinew_renderer_free = _proto("sinew_renderer_free", None, _P)
sinew_renderer_size = _proto("sinew_renderer_size", _I, _P, ctypes.POINTER(_I), ctypes.POINTER(_I))
sinew_render = _proto("sinew_render", ctypes.POINTER(ctypes.c_ubyte), _P, _P, _E)
sinew_renderer_overlay = _proto("sinew_renderer_overlay", _I, _P, _I, _S, _S, _E)
sinew_render_png = _proto("sinew_render_png", _I, _P, _P, _S, _E)
sinew_movie_open = _proto("sinew_movie_open", _P, _S, _I, _I, _I, _E)
sinew_movie_frame = _proto("sinew_movie_frame", _I, _P, _P, _E)
sinew_movie_close = _proto("sinew_movie_close", _I, _P, _E)
sinew_movie_free = _proto("sinew_movie_free", None, _P)


def version():
    """The library's version string (sinew_version)."""
    return sinew_version().decode()


def abi_check(structs=ABI_STRUCTS, ver=None):
    """sinew_abi_check with this module's struct mirrors: ImportError with the library's
    message if the library's public structs differ from the package's (a mismatched build),
    so that no call writes past a mirrored struct."""
    ver = version() if ver is None else ver
    try:
        major, minor = (int(x) for x in ver.split(".")[:2])
    except ValueError:
        raise ImportError(f"sinew: libsinew-sim reports the version {ver!r}, not MAJOR.MINOR.PATCH") from None
    sizes = (ctypes.c_size_t * len(structs))(*(ctypes.sizeof(s) for s in structs))
    err = sinew_error()
    if sinew_abi_check(major, minor, len(structs), sizes, ctypes.byref(err)):
        raise ImportError(f"sinew: the package does not match {LIBRARY_PATH}: {err.text()}")


abi_check()


def check_names():
    """Check that the library's name lookups agree with the tables read from it (both come
    from sinew.h's SINEW_INPUT_TABLE and SINEW_OUTPUT_TABLE)."""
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
