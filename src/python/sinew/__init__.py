"""sinew: a limb simulator (ODE bodies driven by Virtual Muscle muscles with spindles and
tendon organs), as a Python package over the C library libsinew-sim (ctypes and NumPy only).

Quick start::

    import sinew
    m = sinew.load("limbs/planar_arm.xml")
    with sinew.Data(m, init={"r_elbow_flex": 90}) as d:
        d.excitation[:] = 0.05            # a writable view of the C input
        for _ in range(1000):
            d.step()                      # 1 ms each; the GIL is released while C runs
        print(d.time, d.q, d.force)       # read-only views of the C outputs

- :func:`load` -> :class:`Model` (names, ranges, default step);
- :class:`Data` (one simulation: inputs, outputs, step, reset, get_state/set_state,
  set_controller, set_kinematics, load_excitation/fusimotor/perturbation/reflexes);
- :func:`run` (a whole run in memory, NumPy arrays back), :func:`run_cli` and
  :func:`replay_cli` (``sinew run`` / ``sinew replay``, writing their files);
- :class:`Recorder` (the CSV/.sto files of ``sinew run`` for a Data);
- :func:`sweep` (one function over many parameter sets, in local processes or on a Dask
  cluster; a failed run comes back as a :class:`SweepError` in its place);
- errors: :class:`Error`, :class:`LoadError` (``file:line: message``),
  :class:`SimulationError` (names the time and the muscle or body), :class:`Stopped`.

Units are SI (m, s, N, kg, rad; afferent rates and fusimotor drives in pps), except the
``init`` dicts, which give joint angles in degrees as ``sinew run --init`` does.
"""

from ._errors import Error, LoadError, SimulationError, Stopped
from ._lib import INPUTS, LIBRARY_PATH, OUTPUTS
from ._core import AFFERENTS, DEG, KINEMATICS, MUSCLES, STO, Data, Model, Recorder, load, paths
from ._run import replay_cli, run, run_cli
from .sweep import SweepError, sweep

__version__ = "0.1.0"

__all__ = ["Error", "LoadError", "SimulationError", "Stopped", "Model", "Data", "Recorder", "load", "paths", "run",
           "run_cli", "replay_cli", "INPUTS", "OUTPUTS", "KINEMATICS", "MUSCLES", "AFFERENTS", "STO", "DEG",
           "LIBRARY_PATH", "sweep", "SweepError"]
