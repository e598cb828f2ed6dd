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
  save_state/load_state, set_controller, set_kinematics,
  load_excitation/fusimotor/perturbation/reflexes, hold/reset_held, body_pos/body_rot/point,
  moment_arms);
- :func:`hold` (the constant excitations that hold a pose: static optimisation on Virtual
  Muscle's steady state) -> :class:`Hold`; ``Data(..., hold=True)`` starts a data there;
- geometry without a data: :meth:`Model.moment_arms`, :meth:`Model.path_lengths`,
  :meth:`Model.gravity_torque`, :meth:`Model.point_jacobian`; muscle parameters
  (``Model.l0``, ``f0``, ``l0t``, ``lmt_max``, ``pennation``, ``mass``);
- :class:`Renderer` (a data's instant as an RGB image, drawn as ``sinew run --frames``) and
  :class:`MovieWriter` (an MP4 of such frames);
- :func:`run` (a whole run in memory, NumPy arrays back), :func:`run_cli` and
  :func:`replay_cli` (``sinew run`` / ``sinew replay``, writing their files);
- :class:`Recorder` (the CSV/.sto files of ``sinew run`` for a Data, or its run.h5);
  :func:`read` (a run's folder back as NumPy arrays, from either format);
- :func:`sweep` (one function over many parameter sets, in local processes or on a Dask
  cluster; a failed run comes back as a :class:`SweepError` in its place);
- errors: :class:`Error`, :class:`LoadError` (``file:line: message``),
  :class:`SimulationError` (names the time and the muscle or body), :class:`HoldError` (a
  pose that cannot be held: names the joint), :class:`Stopped`.

Units are SI (m, s, N, kg, rad; afferent rates and fusimotor drives in pps), except the
``init`` dicts, which give joint angles in degrees as ``sinew run --init`` does (a bare
number is degrees; a string names its unit: ``"90deg"``, ``"1.571rad"``).
"""

from ._errors import Error, HoldError, LoadError, SimulationError, Stopped
from ._lib import INPUTS, LIBRARY_PATH, OUTPUTS, UNITS, version as _version
from ._core import (AFFERENTS, COMPRESS, CONTACTS, DEG, H5, KINEMATICS, MUSCLES, STO, Data, Hold, Model, MuscleParams,
                    Recorder, hold, load, paths)
from ._render import MovieWriter, Renderer, camera_file
from ._run import replay_cli, run, run_cli
from ._read import read
from ._import import import_osim
from .sweep import SweepError, sweep

# the library's own version (sinew_version): the package is checked against it at import
# (sinew_abi_check with the sizes of its struct mirrors; a mismatch is an ImportError)
__version__ = _version()

__all__ = ["Error", "HoldError", "LoadError", "SimulationError", "Stopped", "Model", "Data", "Recorder", "Hold",
           "MuscleParams", "Renderer", "MovieWriter", "camera_file", "hold", "load", "paths", "run", "run_cli",
           "replay_cli", "INPUTS", "OUTPUTS", "UNITS", "KINEMATICS", "MUSCLES", "AFFERENTS", "STO", "H5", "COMPRESS", "CONTACTS", "DEG",
           "LIBRARY_PATH", "sweep", "SweepError", "read", "import_osim"]
