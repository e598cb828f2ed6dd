"""The package's version is the library's, the package checks its struct mirrors against
the library at import (a mismatch is an ImportError with the library's message), and every
sinew.Error prints its message."""
import ctypes
import os
import pickle
import re
import subprocess
import sys

import pytest

import sinew
from sinew import _lib as L


def test_version_is_the_librarys(sinew_bin):
    assert sinew.__version__ == L.sinew_version().decode()
    parts = sinew.__version__.split(".")
    assert len(parts) == 3 and all(p.isdigit() for p in parts)
    out = subprocess.run([str(sinew_bin), "--version"], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["sinew", sinew.__version__]


def test_mirrors_match_the_library():
    L.abi_check()  # what the import did: no exception
    assert len(L.ABI_STRUCTS) == 17
    assert [s.__name__ for s in L.ABI_STRUCTS] == [
        "sinew_error", "sinew_options", "sinew_run_options", "sinew_run_result", "sinew_replay_options",
        "sinew_replay_result", "sinew_sweep_options", "sinew_sweep_result", "sinew_hold_options",
        "sinew_hold_result", "sinew_muscle_params", "sinew_reflex", "sinew_muscle_run_options",
        "sinew_muscle_run_result", "sinew_spindle_run_options", "sinew_spindle_run_result", "sinew_still_options"]
    # sizes the C compiler gives these structs on x86-64 / aarch64 Linux (LP64)
    assert ctypes.sizeof(L.sinew_error) == 4096 + 4 + 512
    assert ctypes.sizeof(L.sinew_hold_options) == 40  # with the path (the library reads no environment)
    assert ctypes.sizeof(L.sinew_hold_result) == 16
    assert ctypes.sizeof(L.sinew_muscle_params) == 48
    assert ctypes.sizeof(L.sinew_muscle_run_options) == 64 and ctypes.sizeof(L.sinew_still_options) == 48


class _Short(ctypes.Structure):
    _fields_ = [("x", ctypes.c_double)]


def test_a_mismatch_is_an_import_error_naming_the_struct():
    structs = list(L.ABI_STRUCTS)
    structs[8] = _Short  # sinew_hold_options, 8 bytes instead of 40
    with pytest.raises(ImportError, match=r"struct sinew_hold_options is 8 bytes in the program's headers and 40"):
        L.abi_check(tuple(structs))
    with pytest.raises(ImportError, match=r"has 17 public structs, the program's headers 16"):
        L.abi_check(tuple(structs[:16]))
    with pytest.raises(ImportError, match=r"sinew headers 9\.1 against library " + re.escape(sinew.__version__)):
        L.abi_check(ver="9.1.0")


def test_import_fails_loudly_on_a_mismatched_mirror(root):
    """The check runs at import: a package whose mirror of a struct has another size than
    the library's (here ctypes made to report one 8 bytes longer) does not import."""
    code = ("import ctypes\n"
            "real = ctypes.sizeof\n"
            "ctypes.sizeof = lambda t: real(t) + (8 if getattr(t, '__name__', '') == 'sinew_run_options' else 0)\n"
            "import sinew\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ),
                       cwd=str(root))
    assert p.returncode != 0
    assert "ImportError: sinew: the package does not match" in p.stderr
    assert "struct sinew_run_options is" in p.stderr and "rebuild" in p.stderr


def test_errors_print_their_message(arm, root):
    with sinew.Data(arm) as d:
        with pytest.raises(sinew.Error) as ei:
            d.set_state(bytes(16))
        e = ei.value
        assert str(e) == "not a sinew state (16 bytes)" == e.msg  # it printed a 4-tuple
        with pytest.raises(sinew.Error) as ei:
            d.path = "no-such-path"
        assert str(ei.value) == f"{arm.file}: unknown muscle-core path 'no-such-path'"  # not a 4-tuple
        assert ei.value.args == (str(ei.value),)
    with pytest.raises(sinew.LoadError) as ei:
        sinew.load(str(root / "limbs" / "no_such.xml"))
    assert str(ei.value).startswith(str(root / "limbs" / "no_such.xml"))
    assert ei.value.file.endswith("no_such.xml")


def test_errors_pickle_with_their_parts():
    for cls in (sinew.Error, sinew.LoadError, sinew.SimulationError, sinew.HoldError):
        e = cls("f.xml:3: bad", "f.xml", 3, "bad")
        b = pickle.loads(pickle.dumps(e))
        assert type(b) is cls and str(b) == "f.xml:3: bad" and (b.file, b.line, b.msg) == ("f.xml", 3, "bad")
    assert str(sinew.Error("plain")) == "plain" and sinew.Error("plain").msg == "plain"


def test_every_output_and_input_has_its_unit():
    assert set(sinew.UNITS) == set(sinew.OUTPUTS) | set(sinew.INPUTS)
    assert (sinew.UNITS["q"], sinew.UNITS["force"], sinew.UNITS["ia"], sinew.UNITS["joint_torque"]) == \
        ("rad", "N", "pps", "N m")
    for name in sinew.OUTPUTS + sinew.INPUTS:
        assert f"[{sinew.UNITS[name]}" in getattr(sinew.Data, name).__doc__
