"""pytest set-up for the sinew Python package.

Environment (ctest sets all three; see tests/CMakeLists.txt):
- PYTHONPATH: the build's python folder (build/python), where `import sinew` finds the
  package and libsinew-sim.so beside it;
- SINEW_ROOT: the source tree (limbs/, tests/data/); default: two folders up from here;
- SINEW_BIN: the `sinew` command of the same build, for the Python-equals-CLI tests;
  default ROOT/build/sinew (tests that need it are skipped when it is missing).

The package is not tested under the sanitizer build: a library built with
-fsanitize=address cannot be loaded into /usr/bin/python3 without LD_PRELOAD of libasan,
so tests/CMakeLists.txt registers this suite only when SINEW_SANITIZE is OFF.
"""
import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = pathlib.Path(os.environ.get("SINEW_ROOT", HERE.parents[1])).resolve()
BIN = pathlib.Path(os.environ.get("SINEW_BIN", ROOT / "build" / "sinew"))

if "PYTHONPATH" not in os.environ and (ROOT / "build" / "python" / "sinew").is_dir():
    sys.path.insert(0, str(ROOT / "build" / "python"))
sys.path.insert(0, str(HERE))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def sinew_bin():
    if not BIN.is_file() or not os.access(BIN, os.X_OK):
        pytest.skip(f"the sinew command is not at {BIN} (set SINEW_BIN)")
    return BIN


@pytest.fixture(scope="session")
def arm(root):
    import sinew
    return sinew.load(str(root / "limbs" / "planar_arm.xml"))
