"""Top-level run functions for sinew.sweep tests and the speed script (a module the sweep
workers import: tests/python on their sys.path / PYTHONPATH)."""
import math
import os
import pathlib

import numpy as np

import sinew

ROOT = pathlib.Path(os.environ.get("SINEW_ROOT", pathlib.Path(__file__).resolve().parents[2])).resolve()
CAT = ROOT / "limbs" / "cat_hindlimb.xml"
ARM = ROOT / "limbs" / "planar_arm.xml"
RUNAWAY = ROOT / "tests" / "data" / "runaway.xml"


def cat_run(amp, duration=2.0):
    """The cat hindlimb for ``duration`` s at 1 ms, every muscle excited at
    0.5 amp (1 + sin(2 pi t + phase_i)), phase_i = 2 pi i / nmuscle; no files.
    Returns final q, final qd and each muscle's peak force as one float64 array."""
    m = sinew.load(str(CAT))
    with sinew.Data(m, dt=0.001) as d:
        n = m.nmuscle
        phase = 2.0 * math.pi * np.arange(n) / n
        peak = np.zeros(n)
        for _ in range(int(round(duration / d.dt))):
            d.excitation[:] = 0.5 * amp * (1.0 + np.sin(2.0 * math.pi * d.time + phase))
            d.step()
            np.maximum(peak, d.force, out=peak)
        return np.concatenate([d.q, d.qd, peak])


def runaway_run(excitation):
    """tests/data/runaway.xml with its muscle at ``excitation`` for 0.3 s: blows up (a
    sinew.SimulationError) for an excitation of 1; returns the final q otherwise."""
    m = sinew.load(str(RUNAWAY))
    with sinew.Data(m) as d:
        d.excitation[:] = excitation
        d.step(300)
        return d.q.copy()


def arm_run(l0t, duration=0.2):
    """The planar arm with BIClong's tendon slack length overridden to ``l0t`` [m] (a
    negative one is refused: sinew.LoadError), 0.05 excitation; returns the final q."""
    m = sinew.load(str(ARM), overrides={"BIClong.l0t": l0t})
    with sinew.Data(m) as d:
        d.excitation[:] = 0.05
        d.step(int(round(duration / d.dt)))
        return d.q.copy()


def mixed_run(case, value):
    """One function for a sweep with failing runs: case "cat" (cat_run(value, 1 s)),
    "runaway" (runaway_run(value)), "arm" (arm_run(value)), "raise" (a ValueError) or
    "exit" (the worker process ends: os._exit(value))."""
    if case == "cat":
        return cat_run(value, 1.0)
    if case == "runaway":
        return runaway_run(value)
    if case == "arm":
        return arm_run(value)
    if case == "raise":
        raise ValueError(f"asked to fail with {value!r}")
    if case == "exit":
        os._exit(int(value))
    raise KeyError(case)


def exiting_run(code):
    """Calls sys.exit(code): a run that ends its process, for the sweep's one behaviour."""
    import sys
    sys.exit(code)
