"""Whole runs: :func:`run` (in memory, NumPy arrays back) and :func:`run_cli` /
:func:`replay_cli` (``sinew run`` / ``sinew replay`` through sinew_run / sinew_replay,
writing the command's files)."""

import ctypes
import os
import re

import numpy as np

from . import _lib as L
from ._core import Data, Model, _real, load
from ._render import camera_file
from ._errors import Error, HoldError, LoadError, SimulationError, Stopped, from_c

DEFAULT_RECORD = ("q", "qd", "lmt", "lce", "force", "activation", "ia", "ii", "ib")


def _model(limb):
    return limb if isinstance(limb, Model) else load(limb)


def _per_muscle(model, value, what):
    """A constant per-muscle vector from a float, a sequence or a dict name -> value."""
    if isinstance(value, dict):
        v = np.zeros(model.nmuscle)
        for k, x in value.items():
            v[model.muscle_index(k)] = float(x)
        return v
    v = np.broadcast_to(np.asarray(value, dtype=np.float64), (model.nmuscle,))
    return np.array(v)


def run(limb, duration, excitation=None, init=None, dt=None, record=DEFAULT_RECORD, every=1, fusimotor=None,
        reflexes=None, perturbation=None, controller=None, muscles_off=False, no_damping=False,
        no_afferents=False, hold=False, cocontraction=0.0):
    """Simulate a limb in memory and return its outputs over time as NumPy arrays.

    - ``limb``: a :class:`Model` or the path of a limb file.
    - ``duration`` [s]: the run takes ``round(duration / dt)`` steps.
    - ``excitation``: None (0 everywhere); the path of an excitation table (CSV, as
      ``sinew run --excitation``); a float, a per-muscle sequence or a dict muscle -> value
      (held constant); or a callable ``f(t) -> per-muscle array`` evaluated at every step's
      start t.
    - ``init``: dict joint -> DEGREES (others at the model's init).
    - ``dt``: the step [s] (None: the model's, 1 ms).
    - ``record``: names of outputs (``q qd lmt vmt lce vce ace force activation u_eff ia ii
      ib power energy excitation_used``) or inputs (``excitation ... joint_torque``).
    - ``every``: record one row every this many steps (rows at t = 0 and after every
      ``every`` steps, as ``sinew run --out-dt``).
    - ``fusimotor``, ``reflexes``, ``perturbation``: paths of the tables / reflex file.
    - ``controller``: the path of a locomotor controller file (:meth:`Data.load_controller`,
      as ``sinew run --controller``; record ``"phase"`` (the phase's index) and
      ``"phase_time"`` for its state), or a callable ``fn(data)`` called inside every step
      (see :meth:`Data.set_controller`).
    - ``muscles_off``, ``no_damping``, ``no_afferents``: as for :class:`Data`.
    - ``hold``: start held at the initial angles, as ``sinew run --hold`` (the excitations
      that hold them, :func:`sinew.hold` with ``cocontraction``, are the base: no
      ``excitation``); a pose that cannot be held raises :class:`sinew.HoldError`.

    Returns a dict: ``"t"`` (nrows,) and, per recorded name, an array (nrows, n) with n the
    joints or muscles in model order (``"phase"`` and ``"phase_time"``: (nrows,)). A failing step raises :class:`SimulationError`.
    """
    model = _model(limb)
    every = int(every)
    if every < 1:
        raise ValueError("every must be at least 1")
    names = list(record)
    for n in names:
        if n not in L.OUTPUTS and n not in L.INPUTS and n not in ("phase", "phase_time"):
            raise ValueError(f"cannot record {n!r}: outputs {', '.join(L.OUTPUTS)}; inputs {', '.join(L.INPUTS)}")
    if hold and excitation is not None:
        raise ValueError("a held run takes the held excitations as its base: no excitation")
    if cocontraction and not hold:
        raise ValueError("cocontraction is the hold's: give it with hold=True")
    q0 = model.q0(init)
    with Data(model, q0=q0, dt=dt, muscles_off=muscles_off, no_damping=no_damping,
              no_afferents=no_afferents) as d:
        nsteps = int(round(float(duration) / d.dt))
        if nsteps < 0:
            raise ValueError("the duration must not be negative")
        fn = None
        if excitation is None:
            pass
        elif isinstance(excitation, (str, bytes, os.PathLike)):
            d.load_excitation(excitation)
        elif callable(excitation):
            fn = excitation
        else:
            d.excitation = _per_muscle(model, excitation, "excitation")
        if fusimotor is not None:
            d.load_fusimotor(fusimotor)
        if reflexes is not None:
            d.load_reflexes(reflexes)
        if perturbation is not None:
            d.load_perturbation(perturbation)
        if isinstance(controller, (str, bytes, os.PathLike)):
            d.load_controller(controller)
            controller = None
        if hold:  # after the reflexes, as sinew_run: their history holds the held afferents
            d.hold(q0, cocontraction)
        if fn is not None or controller is not None:
            exc_view = d.excitation

            def ctl(data):
                if fn is not None:
                    exc_view[...] = fn(data.time)
                if controller is not None:
                    controller(data)
            d.set_controller(ctl)
        nrows = nsteps // every + 1
        # the controller's phase and time in it are numbers read at each row, not views
        srcs = [(lambda: d.phase_index if d.phase_index is not None else -1) if n == "phase"
                else (lambda: d.phase_time) if n == "phase_time" else getattr(d, n) for n in names]
        out = {"t": np.empty(nrows)}
        bufs = [np.empty(nrows) if callable(s) else np.empty((nrows, s.shape[0])) for s in srcs]
        for n, b in zip(names, bufs):
            out[n] = b

        def take(r):
            out["t"][r] = d.time
            for s, b in zip(srcs, bufs):
                b[r] = s() if callable(s) else s
        take(0)
        for r in range(1, nrows):
            d.step(every)
            take(r)
        rest = nsteps - (nrows - 1) * every
        if rest:
            d.step(rest)
        d.set_controller(None)
    return out


def _poll(user_poll, box):
    """A sinew poll callback: lets Python handle signals (Ctrl-C) and calls user_poll(t, T)."""
    def poll(t, duration, _user):
        try:
            if user_poll is not None and user_poll(t, duration):
                return 1
        except BaseException as e:  # noqa: B036 - re-raised after the run
            box.append(e)
            return 1
        return 0
    return L.POLL(poll)


def _status(rc, err, box, hold=False):
    if box:
        raise box[0]
    if rc == 0:
        return
    if rc == 1 and hold and err.msg.startswith(b"hold: "):  # sinew_hold's own failure: the pose
        e = from_c(HoldError, err)
        named = re.search(r"joint '([^']*)'", e.msg)
        e.joint = named.group(1) if named else None
        raise e
    if rc == 1:
        raise from_c(SimulationError, err)
    if rc == 2:
        raise from_c(LoadError, err)
    if rc == 3:
        raise Stopped("stopped by poll")
    raise Error(f"unexpected status {rc}: {err.text()}")


def _overlays(labels, panel, show):
    """The frames' overlays as sinew_run_options holds them (the strings encoded)."""
    if panel is not None and not isinstance(panel, str):
        panel = ",".join(panel)
    return (int(bool(labels)), None if panel is None else panel.encode(),
            None if show is None else str(show).encode())


def run_cli(limb, out_dir="out", duration=0.0, dt=0.0, out_dt=0.0, init=None, excitation=None, fusimotor=None,
            reflex=None, perturb=None, muscles_off=False, no_damping=False, movie=False, frames=False, fps=0,
            width=0, height=0, camera=None, poll=None, hold=False, cocontraction=0.0, format="csv", compress=False,
            outputs=None, sto=None, labels=False, panel=None, show=None, controller=None):
    """Run a limb as ``sinew run`` does (sinew_run), writing its files into ``out_dir``:
    kinematics.csv, muscles.csv, afferents.csv and the .sto twins (and movie.mp4 or
    frames/NNNNNN.png, filmed with ``camera``: a preset name or a .cam file, see
    :func:`sinew.camera_file`; None: the limb's own preset, as the command's default).
    Arguments are the command's options (0: defaults); ``init`` is a dict joint -> DEGREES;
    ``hold`` starts held at the initial angles with the floor ``cocontraction`` (``--hold
    --cocontraction C``: no excitation table; a pose that cannot be held raises
    :class:`sinew.HoldError` naming the joint). The frames' overlays as the command's
    ``--labels``, ``--panel`` (a comma-separated string or a list of column names) and
    ``--show`` ("ia", "ii" or "ib"). ``poll(t, duration)`` is called now and then;
    truthy stops the run (:class:`Stopped`); Ctrl-C (KeyboardInterrupt) stops it too.
    Nothing is written unless the run succeeds. ``format="h5"`` writes ``out_dir/run.h5``
    instead of the CSV files (``compress``: gzipped); ``outputs`` (a string "q,force" or a
    list of names and patterns) only those columns; ``sto`` True/False forces the .sto twins
    on or off (None: with csv, not with h5). Read either back with :func:`sinew.read`.
    ``controller``: a locomotor controller file (``--controller``), whose phase goes to
    ``out_dir/controller.csv``.

    Returns a dict: rows, frames, steps, wall_s, movie. Raises :class:`LoadError` (bad
    input) or :class:`SimulationError` (the run failed).
    """
    model = _model(limb)
    q = model.q0(init)
    box = []
    o = L.sinew_run_options()
    o.path = L.env_path()
    o.duration, o.dt, o.out_dt = _real(duration, "duration"), _real(dt, "dt"), _real(out_dt, "out_dt")
    o.q0 = q.ctypes.data_as(L.c_double_p)
    o.excitation, o.fusimotor = L.fspath(excitation, "excitation"), L.fspath(fusimotor, "fusimotor")
    o.reflex, o.perturb = L.fspath(reflex, "reflex"), L.fspath(perturb, "perturb")
    o.controller = L.fspath(controller, "controller")
    o.out_dir = L.fspath(out_dir, "out_dir", none_ok=False)
    o.muscles_off, o.no_damping = int(bool(muscles_off)), int(bool(no_damping))
    o.movie, o.frames = int(bool(movie)), int(bool(frames))
    o.fps, o.width, o.height = int(fps), int(width), int(height)
    o.camera = L.fspath(camera_file(model, camera) if movie or frames else camera, "camera")
    o.hold, o.cocontraction = int(bool(hold)), _real(cocontraction, "cocontraction")
    if format not in ("csv", "h5"):
        raise ValueError(f"format must be 'csv' or 'h5', got {format!r}")
    o.format, o.compress = L.FORMAT_H5 if format == "h5" else L.FORMAT_CSV, int(bool(compress))
    if outputs is not None and not isinstance(outputs, str):
        outputs = ",".join(outputs)
    o.outputs = L.fspath(outputs, "outputs")
    o.sto = 0 if sto is None else 1 if sto else -1
    o.labels, o.panel, o.show = _overlays(labels, panel, show)
    cb = _poll(poll, box)
    o.poll = cb
    res = L.sinew_run_result()
    err = L.sinew_error()
    rc = L.sinew_run(model._handle().ptr, ctypes.byref(o), ctypes.byref(res), ctypes.byref(err))
    _status(rc, err, box, hold)
    return {"rows": res.rows, "frames": res.frames, "steps": res.steps, "wall_s": res.wall_s,
            "movie": bool(res.movie)}


def replay_cli(limb, kinematics, out_dir="out", excitation=None, fusimotor=None, dt=0.0, out_dt=0.0, poll=None,
               movie=False, frames=False, fps=0, width=0, height=0, camera=None, labels=False, panel=None, show=None):
    """``sinew replay`` (sinew_replay): the joint-angle table ``kinematics`` (t, one column
    per joint [deg]) drives the limb kinematically; writes muscles.csv, afferents.csv and
    fascicles.png into ``out_dir``, and with ``movie`` / ``frames`` the prescribed motion
    filmed as :func:`run_cli` films (movie.mp4, frames/NNNNNN.png; ``fps``, ``width``,
    ``height``: 0 for 30 fps, 640x480; ``camera``, ``labels``, ``panel``, ``show`` as for
    run_cli). Returns a dict: rows,
    span, plotted (muscle names), rigid_mean, rigid_max ([m]), frames (drawn). Errors as
    :func:`run_cli`."""
    model = _model(limb)
    box = []
    o = L.sinew_replay_options()
    o.path = L.env_path()
    o.kinematics = L.fspath(kinematics, "kinematics", none_ok=False)
    o.excitation, o.fusimotor = L.fspath(excitation, "excitation"), L.fspath(fusimotor, "fusimotor")
    o.dt, o.out_dt = _real(dt, "dt"), _real(out_dt, "out_dt")
    o.out_dir = L.fspath(out_dir, "out_dir", none_ok=False)
    o.movie, o.frames = int(bool(movie)), int(bool(frames))
    o.fps, o.width, o.height = int(fps), int(width), int(height)
    o.camera = L.fspath(camera_file(model, camera) if movie or frames else camera, "camera")
    o.labels, o.panel, o.show = _overlays(labels, panel, show)
    cb = _poll(poll, box)
    o.poll = cb
    res = L.sinew_replay_result()
    err = L.sinew_error()
    rc = L.sinew_replay(model._handle().ptr, ctypes.byref(o), ctypes.byref(res), ctypes.byref(err))
    _status(rc, err, box)
    plotted = [model.muscle_names[i] if 0 <= i < model.nmuscle else None for i in res.plotted]
    return {"rows": res.rows, "span": res.span, "plotted": plotted,
            "rigid_mean": list(res.rigid_mean), "rigid_max": list(res.rigid_max), "frames": res.frames}
