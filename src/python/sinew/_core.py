"""Model, Data and Recorder: the objects of the C API (sinew/sinew.h) as Python classes."""

import ctypes
import math
import numbers
import weakref
from collections import namedtuple
from collections.abc import Mapping

import numpy as np

from . import _lib as L
from ._errors import Error, HoldError, LoadError, SimulationError, from_c

DEG = math.pi / 180.0  # the CLI's degrees-to-radians factor, bit for bit (CLI_DEG)


def _as_c_doubles(values, n, what, finite=True):
    a = np.ascontiguousarray(values, dtype=np.float64)
    if a.shape != (n,):
        raise ValueError(f"{what} needs {n} values, got shape {a.shape}")
    if finite and not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be finite")
    return a


def _real(x, what):
    """x as a finite float: TypeError unless a real number (not a bool, not a str)."""
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"{what} must be a real number, not {type(x).__name__}")
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v!r}")
    return v


_UNITS = {"deg": DEG, "rad": 1.0}


def _angle(value, what):
    """(rad, text) from a number in degrees or a string "<number>deg" / "<number>rad"."""
    if isinstance(value, str):
        text = value.strip()
        unit = text[-3:]
        if unit not in _UNITS:
            raise TypeError(f"{what} must be a real number (degrees), or a string with its unit ('90deg', "
                            f"'1.571rad'), not {value!r}")
        try:
            if "_" in text:  # float() would take 1_0
                raise ValueError
            x = float(text[:-3])
        except ValueError:
            raise ValueError(f"{what}: {value!r} is not an angle (a number in degrees, or '90deg', "
                             f"'1.571rad')") from None
        if not math.isfinite(x):
            raise ValueError(f"{what} must be finite, got {value!r}")
        return (x * DEG if unit == "deg" else x), text
    return _real(value, what) * DEG, f"{value} deg"


def _mapping(x, what):
    if not isinstance(x, Mapping):
        raise TypeError(f"{what} must be a dict, not {type(x).__name__}")
    return x


def _dp(a):
    """A float64 array as a C double*."""
    return a.ctypes.data_as(L.c_double_p)


def _readonly(a):
    a.flags.writeable = False
    return a


MuscleParams = namedtuple("MuscleParams", "l0 f0 l0t lmt_max pennation mass")
MuscleParams.__doc__ = """Muscle parameters as loaded (SI): optimal fascicle length ``l0`` [m], maximal
isometric force ``f0`` [N], tendon length at F0 ``l0t`` [m], longest path over the joint ranges
``lmt_max`` [m], pennation at L0 ``pennation`` [rad], ``mass`` [kg]."""

Hold = namedtuple("Hold", "excitation residual max_residual worst_joint iterations q cocontraction")
Hold.__doc__ = """The constant excitations that hold a pose (:func:`sinew.hold`):

- ``excitation``: per muscle, in [cocontraction, 1] (NumPy array, model order);
- ``residual``: per joint, the torque left unbalanced [N m];
- ``max_residual``: its largest magnitude [N m], at joint ``worst_joint`` (a name);
- ``iterations``: linearised solves taken;
- ``q``: the pose held [rad], per joint; ``cocontraction``: the floor used."""


# steps per call of sinew_step: each call's n fits C's int, and Python handles a pending
# signal (Ctrl-C: KeyboardInterrupt) between calls, with the data between two steps
_STEP_CHUNK = 10000


def _view(ptr, n, owner, writeable):
    """A NumPy array of n doubles over C memory at ptr; its base keeps owner alive."""
    if n == 0 or not ptr:
        a = np.zeros(0)
    else:
        carr = (ctypes.c_double * n).from_address(ctypes.addressof(ptr.contents))
        carr._sinew_owner = owner  # the C memory lives as long as any view of it
        a = np.ctypeslib.as_array(carr)
    a.flags.writeable = writeable
    return a


# ---------------------------------------------------------------------------
# models

class _ModelHandle:
    """Owns one sinew_model* (freed when the last Model, Data or view goes)."""

    __slots__ = ("ptr", "_fin", "__weakref__")

    def __init__(self, ptr):
        self.ptr = ptr
        self._fin = weakref.finalize(self, L.sinew_model_free, ptr)


def paths():
    """The muscle core's implementations as (name, available) pairs: the scalar step and the
    SIMD lane steps ("sse2", "avx2", ...); available says whether this CPU runs it."""
    out = []
    k = 0
    while True:
        name = L.sinew_path_name(k)
        if name is None:
            return out
        out.append((name.decode(), bool(L.sinew_path_available(k))))
        k += 1


def load(path, overrides=None):
    """Load a limb file (``limbs/*.xml``) and return its :class:`Model`.

    ``overrides`` is an optional dict of parameter overrides ``"key" -> float`` applied as if
    they were in the file (keys ``"<muscle>.<attribute>"``, ``"<muscle>.fibers.<type>.<attribute>"``,
    ``"<joint>.<attribute>"``, ``"<body>.<attribute>"``; see ``sinew_load_overrides``).

    Raises :class:`sinew.LoadError` (message ``file:line: message``) on a bad file or a
    refused override; the process goes on.
    """
    return Model(path, overrides)


class Model:
    """An immutable limb model: bodies, joints, muscles with their spindles and tendon organs.

    Make one with :func:`sinew.load`. A model may serve any number of :class:`Data`, in one
    thread or many. Its C memory is freed when the model and every data made from it are
    gone (or at :meth:`close`, which must then be the last use).

    Attributes: ``name`` (the limb's own name), ``file``, ``dt`` (the default step, s),
    ``joint_names``, ``muscle_names``, ``body_names``, ``site_names`` (lists of str, model
    order), ``njoint``, ``nmuscle``, ``nbody``, ``nsite``, ``joint_lo``, ``joint_hi``, ``joint_init`` (NumPy
    arrays, rad, the model's named coordinates), ``joint_range`` (dict name -> (lo, hi) rad).
    """

    def __init__(self, path, overrides=None):
        err = L.sinew_error()
        p = L.fspath(path, "the limb path", none_ok=False)
        if overrides is not None:
            _mapping(overrides, "overrides")
        if overrides:
            keys = [L.c_name(k, "an override key") for k in overrides]
            vals = [_real(v, f"override {k!r}") for k, v in overrides.items()]
            n = len(keys)
            karr = (ctypes.c_char_p * n)(*keys)
            varr = (ctypes.c_double * n)(*vals)
            ptr = L.sinew_load_overrides(p, karr, varr, n, ctypes.byref(err))
        else:
            ptr = L.sinew_load(p, ctypes.byref(err))
        if not ptr:
            raise from_c(LoadError, err)
        self._h = _ModelHandle(ptr)
        self._ptr = ptr
        names = []
        for kind in (L.JOINT, L.MUSCLE, L.BODY):
            cnt = L.sinew_model_count(ptr, kind)
            names.append([L.sinew_model_name(ptr, kind, i).decode() for i in range(cnt)])
        self.joint_names, self.muscle_names, self.body_names = names
        self.njoint, self.nmuscle, self.nbody = (len(x) for x in names)
        self.name = L.sinew_model_title(ptr).decode()
        self.file = L.sinew_model_file(ptr).decode()
        self.dt = L.sinew_model_dt(ptr)
        lo, hi, init = (np.zeros(self.njoint) for _ in range(3))
        for j in range(self.njoint):
            a, b, c = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
            L.sinew_joint_range(ptr, j, ctypes.byref(a), ctypes.byref(b), ctypes.byref(c))
            lo[j], hi[j], init[j] = a.value, b.value, c.value
        for a in (lo, hi, init):
            a.flags.writeable = False
        self.joint_lo, self.joint_hi, self.joint_init = lo, hi, init
        self.joint_range = {n: (lo[j], hi[j]) for j, n in enumerate(self.joint_names)}
        # slides (a support's pelvis_x, pelvis_y) have q in metres; hinges in radians
        self.joint_is_slide = tuple(L.sinew_joint_is_slide(ptr, j) == 1 for j in range(self.njoint))
        self.joint_lo_deg, self.joint_hi_deg, self.joint_init_deg = (_readonly(a / DEG) for a in (lo, hi, init))
        self.joint_range_deg = {n: (lo[j] / DEG, hi[j] / DEG) for j, n in enumerate(self.joint_names)}
        self._jidx = {n: j for j, n in enumerate(self.joint_names)}
        self._midx = {n: i for i, n in enumerate(self.muscle_names)}
        self._bidx = {n: i for i, n in enumerate(self.body_names)}
        self.site_names = [L.sinew_model_name(ptr, L.SITE, i).decode() for i in range(L.sinew_model_count(ptr, L.SITE))]
        self.nsite = len(self.site_names)
        self._sidx = {n: i for i, n in enumerate(self.site_names)}
        self.contact_names = [L.sinew_model_name(ptr, L.CONTACT, i).decode()
                              for i in range(L.sinew_model_count(ptr, L.CONTACT))]
        self.ncontact = len(self.contact_names)
        params = []
        for i in range(self.nmuscle):
            mp = L.sinew_muscle_params()
            if L.sinew_muscle_get_params(ptr, i, ctypes.byref(mp)):
                raise Error(f"{self.file}: no parameters for muscle {i}")
            params.append(MuscleParams(*(getattr(mp, f) for f in MuscleParams._fields)))
        self._params = params
        self._fibres = []
        for i in range(self.nmuscle):
            groups = {}
            for k in range(L.sinew_muscle_fibre_count(ptr, i)):
                name, frac = ctypes.c_char_p(), ctypes.c_double()
                L.sinew_muscle_fibre(ptr, i, k, ctypes.byref(name), ctypes.byref(frac))
                groups[name.value.decode()] = frac.value
            self._fibres.append(groups)
        for k, f in enumerate(MuscleParams._fields):
            setattr(self, f, _readonly(np.array([p[k] for p in params], dtype=np.float64)))

    def muscle_params(self, muscle):
        """Muscle ``muscle``'s (a name or an index) parameters as loaded: a
        :class:`MuscleParams` (l0 [m], f0 [N], l0t [m], lmt_max [m], pennation [rad],
        mass [kg]). The same values, per muscle in model order, are the arrays ``l0``, ``f0``,
        ``l0t``, ``lmt_max``, ``pennation`` and ``mass`` of the model."""
        return self._params[self._muscle(muscle)]

    def fibres(self, muscle):
        """Muscle ``muscle``'s (a name or an index) fibre groups as loaded: a dict of fibre-type
        name -> share of the muscle's PCSA (the fractions sum to 1)."""
        return dict(self._fibres[self._muscle(muscle)])

    def _index(self, x, n, what, name_index):
        if isinstance(x, str):
            return name_index(x)
        if isinstance(x, bool) or not isinstance(x, numbers.Integral):
            raise TypeError(f"a {what} is a name or an index, not {type(x).__name__}")
        if not 0 <= x < n:
            raise IndexError(f"{what} index {x} is out of range: {self.file} has {n} {what}s")
        return int(x)

    def site_index(self, name):
        """The index of site name (KeyError if the model has none)."""
        try:
            return self._sidx[name]
        except KeyError:
            sites = ", ".join(self.site_names) or "none"
            raise KeyError(f"{self.file} has no site {name!r} (sites: {sites})") from None

    def _site(self, x):
        return self._index(x, self.nsite, "site", self.site_index)

    def site_frame(self, site):
        """Where site ``site`` (a name or an index) is fixed: (its body's name, its place on
        the body: (3,) [m], body frame), as the limb file's ``<site pos>`` gives it."""
        b = ctypes.c_int()
        local = np.empty(3)
        L.sinew_site_frame(self._handle().ptr, self._site(site), ctypes.byref(b), _dp(local))
        return self.body_names[b.value], _readonly(local)

    def site_jacobian(self, q, site):
        """The Jacobian of site ``site``'s world position with respect to the joint angles at
        pose q (see :meth:`pose`): (3, njoint) [m/rad], as :meth:`point_jacobian` gives it."""
        qa = self.pose(q)
        jac = np.empty((3, self.njoint))
        err = L.sinew_error()
        if L.sinew_site_jacobian(self._handle().ptr, _dp(qa), self._site(site), _dp(jac), ctypes.byref(err)):
            raise from_c(Error, err)
        return jac

    def _muscle(self, x):
        return self._index(x, self.nmuscle, "muscle", self.muscle_index)

    def _body(self, x):
        return self._index(x, self.nbody, "body", self.body_index)

    def pose(self, pose=None):
        """Joint angles [rad] from ``pose``: None (the model's init), a dict joint name ->
        DEGREES (others at the init, as ``init=``), or all the angles in rad (a sequence)."""
        if pose is None or isinstance(pose, Mapping):
            return self.q0(pose)
        return _as_c_doubles(pose, self.njoint, "the pose (rad)").copy()

    def _geometry(self, q, lmt=False, arms=False, grav=False):
        qa = self.pose(q)
        a = np.empty(self.nmuscle) if lmt else None
        r = np.empty((self.nmuscle, self.njoint)) if arms else None
        g = np.empty(self.njoint) if grav else None
        err = L.sinew_error()
        if L.sinew_pose_geometry(self._handle().ptr, _dp(qa), None if a is None else _dp(a),
                                 None if r is None else _dp(r), None if g is None else _dp(g), ctypes.byref(err)):
            raise from_c(Error, err)
        return a, r, g

    def moment_arms(self, q=None):
        """Every muscle's moment arms about every joint at pose q (see :meth:`pose`):
        r[m, j] = -d lmt_m / d q_j [m], shape (nmuscle, njoint), what ``sinew moment-arms``
        prints. No data or step is involved."""
        return self._geometry(q, arms=True)[1]

    def path_lengths(self, q=None):
        """Every muscle's path length lmt [m] at pose q (see :meth:`pose`), without stepping."""
        return self._geometry(q, lmt=True)[0]

    def gravity_torque(self, q=None):
        """Gravity's torque about each joint at pose q [N m], positive along increasing q."""
        return self._geometry(q, grav=True)[2]

    def point_jacobian(self, q, body, local=(0.0, 0.0, 0.0)):
        """The Jacobian of a point's world position with respect to the joint angles at pose q
        (see :meth:`pose`): the point fixed on ``body`` (a name or an index) at ``local`` (body
        frame, m). Shape (3, njoint), jac[i, j] = d pos_i / d q_j [m/rad]."""
        qa = self.pose(q)
        b = self._body(body)
        loc = _as_c_doubles(local, 3, "local")
        jac = np.empty((3, self.njoint))
        err = L.sinew_error()
        if L.sinew_point_jacobian(self._handle().ptr, _dp(qa), b, _dp(loc), _dp(jac), ctypes.byref(err)):
            raise from_c(Error, err)
        return jac

    def write_excitation(self, excitation, path):
        """Write constant excitations (per muscle, in [0, 1]) as an excitation table (header
        t,<muscle>..., one row at t = 0) for ``sinew run --excitation`` and
        :meth:`Data.load_excitation`; staged (complete or not at all), as ``sinew hold --out``."""
        u = _as_c_doubles(excitation, self.nmuscle, "excitation")
        err = L.sinew_error()
        if L.sinew_write_excitation(self._handle().ptr, _dp(u), L.fspath(path, "path", none_ok=False),
                                    ctypes.byref(err)):
            raise from_c(Error, err)

    def hold(self, pose=None, cocontraction=0.0, torque=None, tolerance=None, dt=None):
        """The constant excitations that hold this limb at ``pose`` at rest: see :func:`sinew.hold`."""
        return hold(self, pose, cocontraction, torque, tolerance, dt)

    def joint_index(self, name):
        """The index of joint name (KeyError if the model has none)."""
        try:
            return self._jidx[name]
        except KeyError:
            raise KeyError(f"{self.file} has no joint {name!r} (joints: {', '.join(self.joint_names)})") from None

    def muscle_index(self, name):
        """The index of muscle name (KeyError if the model has none)."""
        try:
            return self._midx[name]
        except KeyError:
            raise KeyError(f"{self.file} has no muscle {name!r} (muscles: {', '.join(self.muscle_names)})") from None

    def body_index(self, name):
        """The index of body name (KeyError if the model has none)."""
        try:
            return self._bidx[name]
        except KeyError:
            raise KeyError(f"{self.file} has no body {name!r}") from None

    def q0(self, init=None):
        """Initial joint angles [rad]: the model's init, with ``init`` (a dict joint name ->
        angle) applied. An angle is a number in DEGREES, converted exactly as ``sinew run
        --init`` does, or a string with its unit: ``"90deg"``, ``"1.571rad"``. A slide (a
        support's ``pelvis_x``, ``pelvis_y``: :attr:`joint_is_slide`) takes metres."""
        q = np.array(self.joint_init, dtype=np.float64)
        for name, value in _mapping(init if init is not None else {}, "init").items():
            j = self.joint_index(name)
            if self.joint_is_slide[j]:
                x = _real(value, f"init {name!r} (metres: the joint slides)")
                if not (math.isfinite(x) and self.joint_lo[j] - 1e-12 <= x <= self.joint_hi[j] + 1e-12):
                    raise ValueError(f"{name} = {x} m is outside the joint's range "
                                     f"[{self.joint_lo[j]:.17g}, {self.joint_hi[j]:.17g}] m")
                q[j] = x
                continue
            rad, shown = _angle(value, f"init {name!r}")
            if not (math.isfinite(rad) and self.joint_lo[j] - 1e-9 <= rad <= self.joint_hi[j] + 1e-9):
                raise ValueError(f"{name} = {shown} is outside the joint's range "
                                 f"[{self.joint_lo[j] / DEG:.17g}, {self.joint_hi[j] / DEG:.17g}] deg")
            q[j] = rad
        return q

    def _handle(self):
        if self._h is None:
            raise Error(f"this sinew.Model ({self.file}) is closed")
        return self._h

    def close(self):
        """Let the C model go: it is freed now, or when the last :class:`Data` of it goes
        (a data holds its model). A closed model makes no more data."""
        self._h = None

    def __repr__(self):
        return (f"<sinew.Model {self.name!r} from {self.file!r}: {self.njoint} joints, "
                f"{self.nmuscle} muscles, {self.nbody} bodies>")


# ---------------------------------------------------------------------------
# held postures

def _per_joint(model, value, what):
    """A per-joint vector from None (zeros), a dict joint name -> value or a sequence."""
    if value is None:
        return np.zeros(model.njoint)
    if isinstance(value, Mapping):
        v = np.zeros(model.njoint)
        for k, x in value.items():
            v[model.joint_index(k)] = _real(x, f"{what} {k!r}")
        return v
    return _as_c_doubles(value, model.njoint, what).copy()


def hold(model, pose=None, cocontraction=0.0, torque=None, tolerance=None, dt=None):
    """The constant excitations that hold ``model`` at ``pose`` at rest (sinew_hold).

    Static optimisation on Virtual Muscle's own steady state: the least sum of squared
    steady-state activations such that every joint's moment balance holds against gravity and
    ``torque``, with every excitation in [cocontraction, 1]; as ``sinew hold`` finds them.

    - ``pose``: a dict joint name -> DEGREES (others at the model's init, as ``init=``), all
      the joint angles in rad (a sequence), or None (the model's init);
    - ``cocontraction``: the floor on every excitation, in [0, 1);
    - ``torque``: external joint torques held against [N m], positive along increasing q (a
      dict joint name -> N m or a per-joint sequence; None: none);
    - ``tolerance``: the largest residual torque accepted [N m] (None: 1e-6);
    - ``dt``: the muscle core's step while settling [s] (None: 1 ms).

    Returns a :class:`Hold` (excitation, residual, max_residual, worst_joint, iterations, q,
    cocontraction). Raises :class:`sinew.HoldError` naming the joint and its residual torque
    when the pose cannot be held (its ``result`` is the best found), :class:`sinew.Error` for
    bad input (a pose outside a joint's range, a co-contraction outside [0, 1)).
    """
    if not isinstance(model, Model):
        raise TypeError(f"hold needs a sinew.Model, not {type(model).__name__}")
    q = model.pose(pose)
    tau = _per_joint(model, torque, "torque")
    opt = L.sinew_hold_options(cocontraction=_real(cocontraction, "cocontraction"), joint_torque=_dp(tau),
                               tolerance=0.0 if tolerance is None else _real(tolerance, "tolerance"),
                               dt=0.0 if dt is None else _real(dt, "dt"), path=L.env_path())
    if tolerance is not None and not opt.tolerance > 0:
        raise ValueError(f"tolerance must be positive, got {tolerance!r} (None: 1e-6 N m)")
    if dt is not None and not opt.dt > 0:
        raise ValueError(f"dt must be positive, got {dt!r} (None: 1 ms)")
    u = np.empty(model.nmuscle)
    res = np.empty(model.njoint)
    hr = L.sinew_hold_result()
    err = L.sinew_error()
    rc = L.sinew_hold(model._handle().ptr, _dp(q), ctypes.byref(opt), _dp(u), _dp(res), ctypes.byref(hr),
                      ctypes.byref(err))
    if rc < 0:
        raise from_c(Error, err)
    worst = model.joint_names[hr.worst_joint] if 0 <= hr.worst_joint < model.njoint else None
    out = Hold(_readonly(u), _readonly(res), hr.max_residual, worst, hr.iterations, _readonly(q), opt.cocontraction)
    if rc > 0:
        raise HoldError(err.text(), err.file.decode("utf-8", "replace"), err.line, err.msg.decode("utf-8", "replace"),
                        joint=worst, result=out)
    return out


# ---------------------------------------------------------------------------
# data

def _free_data(ptr, model_handle):
    L.sinew_data_free(ptr)
    del model_handle  # held until now: a model outlives its data


class _DataHandle:
    """Owns one sinew_data* and keeps its model alive; the views of its arrays keep it."""

    __slots__ = ("ptr", "model_handle", "_fin", "__weakref__")

    def __init__(self, ptr, model_handle):
        self.ptr = ptr
        self.model_handle = model_handle
        # the finalizer holds the model handle: the model is freed after its data
        self._fin = weakref.finalize(self, _free_data, ptr, model_handle)

    @property
    def alive(self):
        return self._fin.alive


def _closed_error():
    return Error("this sinew.Data is closed")


def _output_property(name, idx):
    def get(self):
        if self._h is None:
            raise _closed_error()
        return self._out[idx]
    get.__name__ = name
    unit = L.UNITS[name]
    per = ("per joint" if name in L.OUTPUT_PER_JOINT else "per contact" if name in L.OUTPUT_PER_CONTACT
           else "per body" if name in L.OUTPUT_PER_BODY else "per muscle")
    return property(get, doc=f"Output {name!r} [{unit}], {per}: {L.DOCS[name]}. A read-only NumPy view of C "
                             f"memory, updated in place by every step, reset and restore.")


def _input_property(name, idx):
    def get(self):
        if self._h is None:
            raise _closed_error()
        return self._in[idx]

    def set_(self, value):
        if self._h is None:
            raise _closed_error()
        self._in[idx][...] = value
    unit = L.UNITS[name] + (", in [0, 1]" if name == "excitation" else "")
    per = "per joint" if name in L.INPUT_PER_JOINT else "per muscle"
    return property(get, set_, doc=f"Input {name!r} [{unit}], {per}: {L.DOCS[name]}. A writable NumPy view of "
                                   f"C memory that the next step reads (assigning copies into it).")


class Data:
    """One simulation of a :class:`Model`: its mutable state, inputs and outputs.

    ``Data(model, init=None, dt=None, muscles_off=False, no_damping=False, no_afferents=False, q0=None)``

    - ``init``: dict joint name -> angle in DEGREES, or a string with its unit (``"90deg"``,
      ``"1.571rad"``) (others at the model's init), or ``q0``: all joint angles in rad;
    - ``dt``: the step [s] (default: the model's, 1 ms), within [1e-6, 0.01];
    - ``muscles_off``: no muscle forces; ``no_damping``: no joint damping; ``no_afferents``:
      skip spindles, tendon organs and energetics;
    - ``hold``: start at the held state of the initial angles (as ``sinew run --hold``: see
      :meth:`hold`), with ``cocontraction`` the floor on every excitation; a pose that cannot
      be held raises :class:`sinew.HoldError` naming the joint.

    Inputs (writable NumPy float64 views of C memory, read by the next step; assigning an
    array copies into the view): ``excitation``, ``excitation_rate``, ``gamma_dynamic``,
    ``gamma_static`` (per muscle) and ``joint_torque`` (per joint, N m).

    Outputs (read-only views updated in place): ``q``, ``qd`` (per joint), and per muscle
    ``lmt vmt lce vce ace force activation u_eff ia ii ib power energy excitation_used``;
    ``time`` (s). A limb on the ground adds ``contact_force`` (ncontact x 3, N, world frame),
    ``contact_depth`` (m), ``contact_on`` (1 touching, else 0), and per body ``grf``
    (nbody x 3, N) and ``cop`` (nbody x 3, m), in the order of ``model.contacts`` and
    ``model.bodies``. A view keeps the C memory it shows alive: after :meth:`close` (or the
    ``with`` block) it still reads the last values and writes go nowhere, while the data
    itself raises :class:`sinew.Error`.

    A data belongs to one thread at a time; different data step in parallel (the GIL is
    released while C runs). Use as a context manager to free the C memory at exit.
    """

    def __init__(self, model, init=None, dt=None, muscles_off=False, no_damping=False, no_afferents=False,
                 q0=None, hold=False, cocontraction=0.0):
        if not isinstance(model, Model):
            raise TypeError("Data needs a sinew.Model (see sinew.load)")
        self._h = None  # closed until made
        if cocontraction and not hold:
            raise ValueError("cocontraction is the hold's: give it with hold=True")
        mh = model._handle()
        self.model = model
        self._q0_arg = None
        if dt is not None:
            dt = _real(dt, "dt")
            if not dt > 0:
                raise ValueError(f"dt must be positive, got {dt!r} (None: the model's)")
        opt = L.sinew_options(dt=dt if dt is not None else 0.0, muscles_off=int(bool(muscles_off)),
                              no_damping=int(bool(no_damping)), no_afferents=int(bool(no_afferents)),
                              path=L.env_path())
        q = self._initial(init, q0)
        err = L.sinew_error()
        ptr = L.sinew_data_new(mh.ptr, q.ctypes.data_as(L.c_double_p), ctypes.byref(opt), ctypes.byref(err))
        if not ptr:
            raise from_c(LoadError, err)
        self._h = _DataHandle(ptr, mh)
        self._ptr = ptr
        self._err = L.sinew_error()
        self._errp = ctypes.byref(self._err)
        nj, nm = model.njoint, model.nmuscle
        nc, nb = L.sinew_model_count(mh.ptr, L.CONTACT), L.sinew_model_count(mh.ptr, L.BODY)

        def size(n):
            if n in L.OUTPUT_PER_CONTACT:
                return nc * L.OUTPUT_PER_CONTACT[n], L.OUTPUT_PER_CONTACT[n]
            if n in L.OUTPUT_PER_BODY:
                return nb * L.OUTPUT_PER_BODY[n], L.OUTPUT_PER_BODY[n]
            return (nj if n in L.OUTPUT_PER_JOINT else nm), 1

        def out_view(i, n):
            count, width = size(n)
            v = _view(L.sinew_outputs(ptr, i), count, self._h, False)
            return v.reshape(-1, width) if width > 1 else v
        self._out = tuple(out_view(i, n) for i, n in enumerate(L.OUTPUTS))
        self._in = tuple(_view(L.sinew_inputs(ptr, i), nj if n in L.INPUT_PER_JOINT else nm, self._h, True)
                         for i, n in enumerate(L.INPUTS))
        self._controller = None      # (python fn, ctypes callback)
        self._controller_exc = None
        self.dt = L.sinew_dt(ptr)
        self.held = None
        if hold:
            try:
                self.hold(q, cocontraction)  # as sinew run --hold: at the init angles exactly
            except BaseException:
                self.close()
                raise

    def _initial(self, init, q0):
        if q0 is not None:
            if init is not None:
                raise ValueError("give init (degrees by name) or q0 (rad), not both")
            return _as_c_doubles(q0, self.model.njoint, "q0").copy()
        return self.model.q0(init)

    # -- lifetime ------------------------------------------------------------

    def close(self):
        """Close the data: every later use of it raises :class:`sinew.Error`. Its C memory is
        freed now, or, while NumPy views of its arrays are still held, when the last of
        them goes (a view keeps the memory it shows alive, frozen at the last step)."""
        h = self._h
        if h is not None:
            L.sinew_set_controller(self._ptr, L.CONTROLLER(), None)
            self._controller = None
            self._h = None
            self._out = self._in = ()
            del h  # the last reference but the views': freed here unless one is held

    @property
    def closed(self):
        """True after :meth:`close`."""
        return self._h is None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _live(self):
        if self._h is None:
            raise Error("this sinew.Data is closed")
        return self._ptr

    # -- state ---------------------------------------------------------------

    @property
    def time(self):
        """The instant the outputs describe [s]."""
        return L.sinew_time(self._live())

    @property
    def failed(self):
        """True after a step failed, until :meth:`reset` or :meth:`set_state`."""
        return bool(L.sinew_failed(self._live()))

    @property
    def path(self):
        """The muscle core's implementation this data steps its muscles and spindles on (see
        :func:`paths`); every path gives the same bits. Assign a name to change it."""
        return L.sinew_data_path(self._live()).decode()

    @path.setter
    def path(self, name):
        if L.sinew_set_path(self._live(), L.c_name(name, "the path name"), self._errp):
            raise from_c(Error, self._err)

    @property
    def ptr(self):
        """The C ``sinew_data*`` (an int), for calling libsinew-sim directly."""
        return self._live()

    def reset(self, init=None, q0=None):
        """Back to t = 0 at ``init`` (dict joint -> DEGREES; None: the model's init) or ``q0``
        (rad), at rest; inputs to their defaults, delay lines and tables rewound, a failure
        cleared. Loaded tables, reflexes and the controller stay."""
        q = self._initial(init, q0)
        self.held = None
        if L.sinew_reset(self._live(), q.ctypes.data_as(L.c_double_p), self._errp):
            raise from_c(SimulationError, self._err)

    def get_state(self):
        """The whole state as a NumPy uint8 array (a copy): give it to :meth:`set_state` of
        this data or of another data of the same model (same reflexes loaded) to continue
        bit for bit. Inputs are part of it; the controller and loaded tables are not."""
        ptr = self._live()
        n = L.sinew_state_size(ptr)
        buf = np.empty(n, dtype=np.uint8)
        if L.sinew_get_state(ptr, buf.ctypes.data, n, self._errp):
            raise from_c(Error, self._err)
        return buf

    def set_state(self, state):
        """Restore a state from :meth:`get_state`."""
        if not isinstance(state, (np.ndarray, bytes, bytearray, memoryview)):
            raise TypeError(f"set_state needs the array get_state gave, not {type(state).__name__}")
        buf = np.ascontiguousarray(np.frombuffer(state, dtype=np.uint8) if not isinstance(state, np.ndarray) else state)
        if buf.dtype != np.uint8 or buf.ndim != 1:
            raise TypeError(f"set_state needs a 1-D uint8 array (get_state's), got {buf.dtype} of shape {buf.shape}")
        if L.sinew_set_state(self._live(), buf.ctypes.data, buf.nbytes, self._errp):
            raise from_c(Error, self._err)
        self.held = None

    def save_state(self, path):
        """Save the state (:meth:`get_state`) to a file, staged (complete or not at all): a
        data of a model loaded from the same limb file and overrides restores it with
        :meth:`load_state`, in this process or another of the same build."""
        if L.sinew_state_save(self._live(), L.fspath(path, "the state file", none_ok=False), self._errp):
            raise from_c(Error, self._err)

    def load_state(self, path):
        """Restore a state saved by :meth:`save_state` (a file of another model or build is
        refused with :class:`sinew.Error`; the data is then unchanged)."""
        if L.sinew_state_load(self._live(), L.fspath(path, "the state file", none_ok=False), self._errp):
            raise from_c(Error, self._err)
        self.held = None

    # -- held postures -------------------------------------------------------

    def hold(self, pose=None, cocontraction=0.0, torque=None, tolerance=None):
        """Find the excitations that hold ``pose`` (:func:`sinew.hold`, settling at this
        data's dt) and start this data there (:meth:`reset_held`): t = 0, at rest, every muscle
        settled at them, ``excitation`` set to them; ``torque`` (held against) is written to
        ``joint_torque``. ``pose``: a dict joint -> DEGREES (others at the model's init),
        the angles in rad, or None (this data's current angles). Loaded tables, reflexes and
        the controller stay (the reflexes' history holds the held afferents).

        Returns the :class:`Hold` (also kept as ``held`` until the next reset, restore or
        :meth:`reset_held`). Raises :class:`sinew.HoldError`
        naming the joint when the pose cannot be held (the data is then unchanged)."""
        self._live()
        q = np.array(self.q) if pose is None else self.model.pose(pose)
        h = hold(self.model, q, cocontraction, torque, tolerance, self.dt)
        self.reset_held(h.q, h.excitation)
        if torque is not None:
            self.joint_torque = _per_joint(self.model, torque, "torque")
        self.held = h
        return h

    def reset_held(self, q, excitation):
        """Back to t = 0 at joint angles q (rad, or a dict joint -> DEGREES) at rest with every
        muscle settled at the constant ``excitation`` (per muscle, in [0, 1]) for
        SINEW_HOLD_SETTLE_S (2 s) with the bodies held still, the spindles and tendon organs at
        their static equilibrium, energy 0; ``excitation`` is set to it (rate 0)."""
        qa = self.model.pose(q)
        u = _as_c_doubles(excitation, self.model.nmuscle, "excitation")
        if L.sinew_reset_held(self._live(), _dp(qa), _dp(u), self._errp):
            raise from_c(SimulationError, self._err)
        self.held = None

    # -- geometry ------------------------------------------------------------

    def body_pos(self, body):
        """Body ``body``'s (a name or an index; 0 is the fixed root) origin in the world [m], (3,)."""
        pos = np.empty(3)
        if L.sinew_body_pose(self._live(), self.model._body(body), _dp(pos), None, self._errp):
            raise from_c(Error, self._err)
        return pos

    def body_rot(self, body):
        """Body ``body``'s rotation, body to world: a (3, 3) matrix (world = R @ local)."""
        R = np.empty((3, 3))
        if L.sinew_body_pose(self._live(), self.model._body(body), None, _dp(R), self._errp):
            raise from_c(Error, self._err)
        return R

    def point(self, body, local=(0.0, 0.0, 0.0)):
        """The point fixed on ``body`` at ``local`` (body frame, m): its world position [m] and
        velocity [m/s] at this instant, as a pair of (3,) arrays."""
        loc = _as_c_doubles(local, 3, "local")
        pos, vel = np.empty(3), np.empty(3)
        if L.sinew_point(self._live(), self.model._body(body), _dp(loc), _dp(pos), _dp(vel), self._errp):
            raise from_c(Error, self._err)
        return pos, vel

    def site(self, site):
        """Site ``site`` (a name such as ``"hand"``, or an index): its world position [m] and
        velocity [m/s] at this instant, as a pair of (3,) arrays."""
        pos, vel = np.empty(3), np.empty(3)
        if L.sinew_site(self._live(), self.model._site(site), _dp(pos), _dp(vel), self._errp):
            raise from_c(Error, self._err)
        return pos, vel

    def site_pos(self, site):
        """Site ``site``'s world position [m], (3,)."""
        return self.site(site)[0]

    def site_vel(self, site):
        """Site ``site``'s world velocity [m/s], (3,)."""
        return self.site(site)[1]

    def moment_arms(self):
        """The moment arms at this data's joint angles [m], (nmuscle, njoint), as
        :meth:`Model.moment_arms` gives them."""
        r = np.empty((self.model.nmuscle, self.model.njoint))
        if L.sinew_moment_arms(self._live(), _dp(r), self._errp):
            raise from_c(Error, self._err)
        return r

    # -- stepping ------------------------------------------------------------

    def step(self, n=1):
        """Advance n steps, an int >= 0 (the GIL is released while C runs).

        Raises :class:`sinew.SimulationError` naming the time and the muscle or body when a
        step fails (the data is then failed until reset), or the controller's own exception
        if it raised one. Ctrl-C stops a long call within 10 000 steps with
        KeyboardInterrupt, the data whole at the step it reached (``time`` says which)."""
        if n.__class__ is not int:  # an int subclass, a NumPy integer; not a bool or a float
            if isinstance(n, bool) or not isinstance(n, numbers.Integral):
                raise TypeError(f"step takes a whole number of steps, not {type(n).__name__}")
            n = int(n)
        if n < 0:
            raise ValueError(f"step takes n >= 0 steps, got {n}")
        ptr = self._live()
        while True:
            k = n if n <= _STEP_CHUNK else _STEP_CHUNK
            if L.sinew_step(ptr, k, self._errp):
                exc = self._controller_exc
                if exc is not None:
                    self._controller_exc = None
                    raise exc
                raise from_c(SimulationError, self._err)
            n -= k
            if n <= 0:
                return

    @property
    def clamped_steps(self):
        """Steps since the last reset whose ``excitation`` input lay outside [0, 1] for some
        muscle and was clamped into it (the documented rule: a clamp, counted, never silent)."""
        return L.sinew_clamped_steps(self._live())

    def set_controller(self, fn):
        """Call ``fn(data)`` once per step, after the tables and reflexes have set the inputs
        and before the muscle core runs (outputs of the step's start readable; any input may
        be written). If fn raises, the step stops and :meth:`step` re-raises the exception
        (the data is not failed: stepping may go on). Its return value is ignored.
        ``None`` removes it. One controller per data."""
        ptr = self._live()
        if fn is None:
            L.sinew_set_controller(ptr, L.CONTROLLER(), None)
            self._controller = None
            return
        me = weakref.ref(self)

        def trampoline(_d, _user):
            d = me()
            if d is None:
                return 1
            try:
                fn(d)
            except BaseException as e:  # noqa: B036 - re-raised from step()
                d._controller_exc = e
                return 1
            return 0

        cb = L.CONTROLLER(trampoline)
        self._controller = (fn, cb)  # keep the callback alive while C holds it
        L.sinew_set_controller(ptr, cb, None)

    def set_kinematics(self, q, qd=None):
        """Put the limb at q [rad] with rates qd [rad/s] (None: 0) and make it kinematic: later
        steps advance muscles, spindles and tendon organs on these paths, not the bodies,
        until the next call; :meth:`reset` makes it dynamic again."""
        nj = self.model.njoint
        # non-finite values are the C call's to refuse (SimulationError, naming the joint)
        qa = _as_c_doubles(q, nj, "q", finite=False)
        qda = None if qd is None else _as_c_doubles(qd, nj, "qd", finite=False)
        if L.sinew_set_kinematics(self._live(), qa.ctypes.data_as(L.c_double_p),
                                  None if qda is None else qda.ctypes.data_as(L.c_double_p), self._errp):
            raise from_c(SimulationError, self._err)

    # -- tables and reflexes -------------------------------------------------

    def _load(self, fn, path):
        if fn(self._live(), L.fspath(path), self._errp):  # None removes
            raise from_c(LoadError, self._err)

    def load_excitation(self, path):
        """Excitation table (CSV: t, one column per muscle, linear) applied at every step's
        start; muscles without a column keep ``excitation`` as written. None removes it."""
        self._load(L.sinew_load_excitation, path)

    def load_fusimotor(self, path):
        """Fusimotor table (t, <muscle>.gamma_dynamic, <muscle>.gamma_static [pps]). None removes it."""
        self._load(L.sinew_load_fusimotor, path)

    def load_perturbation(self, path):
        """Perturbation table (t, <joint>.torque [N m]; 0 outside its span). None removes it."""
        self._load(L.sinew_load_perturbation, path)

    def load_reflexes(self, path):
        """Reflex loops (XML ``<reflexes><reflex from to afferent gain delay threshold/>``).
        None removes them."""
        self._load(L.sinew_load_reflexes, path)

    def load_controller(self, path):
        """A locomotor controller (XML, README "The stepping cat"): phases with their own
        excitation patterns and reflex loops, and transition rules reading this data's joints,
        delayed afferents, forces, contacts and time in phase. Its initial phase starts now;
        :meth:`reset` restarts it. None removes it."""
        self._load(L.sinew_load_controller, path)

    @property
    def phase_names(self):
        """The controller's phases, in file order (empty without a controller)."""
        d = self._live()
        return [L.sinew_controller_phase_name(d, k).decode() for k in range(L.sinew_controller_phase_count(d))]

    @property
    def phase_index(self):
        """The index of the phase the step from this instant runs in (None without a controller)."""
        k = L.sinew_controller_phase(self._live())
        return None if k < 0 else k

    @property
    def phase(self):
        """The name of the phase the step from this instant runs in (None without a controller)."""
        k = self.phase_index
        return None if k is None else L.sinew_controller_phase_name(self._live(), k).decode()

    @property
    def phase_time(self):
        """The time since that phase began [s] (0 at the instant it begins; NaN without a controller)."""
        return L.sinew_controller_phase_time(self._live())

    def set_reflexes(self, loops):
        """Reflex loops given in memory instead of a file (sinew_set_reflexes): a list of
        dicts with the reflex file's attributes, ``{"from": "BIClong", "afferent": "ia", "to":
        "BIClong", "gain": 0.004, "delay": 0.025, "threshold": 60}`` (threshold optional, 0),
        or of tuples (from, afferent, to, gain, delay[, threshold]). The values are checked as
        a file's are and the model's reflex overrides apply; an empty list (or None) removes
        the loops. Raises :class:`sinew.LoadError` naming the loop (then no loops are set)."""
        items = [] if loops is None else list(loops)
        arr = (L.sinew_reflex * max(len(items), 1))()
        for k, it in enumerate(items):
            if isinstance(it, Mapping):
                unknown = set(it) - {"from", "afferent", "to", "gain", "delay", "threshold"}
                if unknown:
                    raise ValueError(f"reflex {k}: unknown key(s) {', '.join(sorted(map(str, unknown)))} (from, "
                                     f"afferent, to, gain, delay, threshold)")
                missing = [x for x in ("from", "afferent", "to", "gain", "delay") if x not in it]
                if missing:
                    raise ValueError(f"reflex {k}: missing {', '.join(missing)}")
                v = (it["from"], it["afferent"], it["to"], it["gain"], it["delay"], it.get("threshold", 0.0))
            else:
                v = tuple(it)
                if len(v) == 5:
                    v += (0.0,)
                if len(v) != 6:
                    raise ValueError(f"reflex {k}: (from, afferent, to, gain, delay[, threshold]), got {len(v)} values")
            arr[k] = L.sinew_reflex(L.c_name(v[0], f"reflex {k} from"), L.c_name(v[1], f"reflex {k} afferent"),
                                    L.c_name(v[2], f"reflex {k} to"), _real(v[3], f"reflex {k} gain"),
                                    _real(v[4], f"reflex {k} delay"), _real(v[5], f"reflex {k} threshold"))
        if L.sinew_set_reflexes(self._live(), arr, len(items), self._errp):
            raise from_c(LoadError, self._err)

    @property
    def reflex_min_delay(self):
        """The shortest reflex delay in steps (0 without reflexes)."""
        return L.sinew_reflex_min_delay(self._live())

    def __repr__(self):
        if self._h is None:
            return "<sinew.Data (closed)>"
        return f"<sinew.Data of {self.model.name!r} at t={self.time:.6g} s, dt={self.dt:g} s>"


for _i, _n in enumerate(L.OUTPUTS):
    setattr(Data, _n, _output_property(_n, _i))
for _i, _n in enumerate(L.INPUTS):
    setattr(Data, _n, _input_property(_n, _i))
del _i, _n


# ---------------------------------------------------------------------------
# recorders

KINEMATICS = L.RECORD_KINEMATICS
MUSCLES = L.RECORD_MUSCLES
AFFERENTS = L.RECORD_AFFERENTS
STO = L.RECORD_STO
H5 = L.RECORD_H5
COMPRESS = L.RECORD_COMPRESS
CONTACTS = L.RECORD_CONTACTS


class Recorder:
    """The CSV (and OpenSim .sto) files of ``sinew run`` for a Data, written all together or
    not at all.

    ``Recorder(data, dir, what=KINEMATICS | MUSCLES | AFFERENTS | CONTACTS, nrows=0)`` (CONTACTS:
    contacts.csv, for a limb with ground contacts); call
    :meth:`row` at every instant to record, then :meth:`commit`. As a context manager it
    commits on a normal exit and discards everything on an exception.
    ``nrows`` is the number of rows the .sto headers announce (needed with ``STO``).
    ``what | H5`` writes one HDF5 file ``dir/run.h5`` instead of the CSV files (``| COMPRESS``:
    gzipped); ``outputs`` ("q,force" or "BIClong.*,r_elbow_flex.q") writes only those
    columns, as ``sinew run --outputs`` (a name matching nothing raises :class:`LoadError`).
    """

    def __init__(self, data, dir, what=KINEMATICS | MUSCLES | AFFERENTS | CONTACTS, nrows=0, outputs=None):
        if not isinstance(data, Data):
            raise TypeError(f"Recorder needs a sinew.Data, not {type(data).__name__}")
        for v, name in ((what, "what"), (nrows, "nrows")):
            if isinstance(v, bool) or not isinstance(v, numbers.Integral):
                raise TypeError(f"{name} must be an int, not {type(v).__name__}")
        if nrows < 0:
            raise ValueError(f"nrows must be >= 0, got {nrows}")
        self._data = data
        self._err = L.sinew_error()
        if outputs is not None and not isinstance(outputs, str):
            outputs = ",".join(outputs)
        ptr = L.sinew_recorder_open_outputs(data._live(), L.fspath(dir, "the recorder's folder", none_ok=False),
                                            int(what), int(nrows), L.fspath(outputs, "outputs"),
                                            ctypes.byref(self._err))
        self._dh = data._h  # the C data lives as long as its recorder
        if not ptr:
            raise from_c(LoadError, self._err)
        self._ptr = ptr
        self._fin = weakref.finalize(self, L.sinew_recorder_free, ptr)

    def row(self):
        """One row of every file: the data's current instant."""
        if not self._fin.alive:
            raise Error("the recorder is closed")
        L.sinew_recorder_row(self._ptr, self._data._live())

    def commit(self):
        """Close and move every file into place (an error leaves nothing)."""
        if not self._fin.alive:
            raise Error("the recorder is closed")
        try:
            if L.sinew_recorder_commit(self._ptr, ctypes.byref(self._err)):
                raise from_c(Error, self._err)
        finally:
            self._fin()

    def discard(self):
        """Remove everything not committed."""
        self._fin()

    def __enter__(self):
        return self

    def __exit__(self, et, ev, tb):
        if et is None and self._fin.alive:
            self.commit()
        else:
            self.discard()
        return False
