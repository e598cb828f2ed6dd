"""Issue 18: the Python boundary checks its arguments (types, NUL bytes, finite values,
lengths) instead of crashing or cutting them; step() takes any n >= 0 in chunks that C's int
holds, and Ctrl-C stops it; views keep the C memory they show alive after close()."""
import gc
import os
import signal
import threading
import weakref

import numpy as np
import pytest

import sinew
from sinew import _lib

from sweep_fns import exiting_run


# -- 18.11: arguments --------------------------------------------------------------------

def test_load_checks_its_arguments(root):
    arm = str(root / "limbs" / "planar_arm.xml")
    with pytest.raises(TypeError, match="the limb path must be a str or os.PathLike, not None"):
        sinew.load(None)  # was a segfault
    with pytest.raises(TypeError, match="not int"):
        sinew.load(3)
    with pytest.raises(ValueError, match="NUL byte"):
        sinew.load(arm + "\0ignored")  # was cut at the NUL and loaded
    with pytest.raises(TypeError, match="overrides must be a dict"):
        sinew.load(arm, [("BIClong.mass", 0.3)])
    with pytest.raises(TypeError, match="an override key must be a str"):
        sinew.load(arm, {1: 0.3})
    with pytest.raises(ValueError, match="NUL byte"):
        sinew.load(arm, {"BIClong.mass\0.l0": 0.3})  # was cut to BIClong.mass
    with pytest.raises(TypeError, match="override 'BIClong.mass' must be a real number, not str"):
        sinew.load(arm, {"BIClong.mass": "0.3"})
    with pytest.raises(ValueError, match="override 'BIClong.mass' must be finite"):
        sinew.load(arm, {"BIClong.mass": float("nan")})
    m = sinew.load(arm, {"BIClong.mass": np.float64(0.25)})  # NumPy scalars are numbers
    assert m.nmuscle == 6


def test_data_checks_its_arguments(arm, tmp_path):
    for bad in (float("nan"), -1.0, 0.0):
        with pytest.raises(ValueError, match="dt must"):
            sinew.Data(arm, dt=bad)  # nan and -1 became 1 ms silently
    with pytest.raises(TypeError, match="dt must be a real number"):
        sinew.Data(arm, dt="0.001")
    with pytest.raises(TypeError, match="init 'r_elbow_flex' must be a real number"):
        sinew.Data(arm, init={"r_elbow_flex": "30"})
    with pytest.raises(TypeError, match="init must be a dict"):
        sinew.Data(arm, init=[("r_elbow_flex", 30)])
    with pytest.raises(ValueError, match="q0 must be finite"):
        sinew.Data(arm, q0=[0.0, np.inf])
    with pytest.raises(ValueError, match="q0 needs 2 values"):
        sinew.Data(arm, q0=[0.0])
    with sinew.Data(arm) as d:
        with pytest.raises(ValueError, match="NUL byte"):
            d.load_excitation(str(tmp_path / "exc.csv") + "\0x")
        with pytest.raises(TypeError, match="not float"):
            d.load_reflexes(1.5)
        with pytest.raises(ValueError, match="NUL byte"):
            d.path = "scalar\0avx2"
        with pytest.raises(TypeError):
            sinew.Recorder(d, None)
        with pytest.raises(ValueError, match="NUL byte"):
            sinew.Recorder(d, str(tmp_path) + "\0x")
        with pytest.raises(TypeError, match="set_state needs"):
            d.set_state("state")
        d.load_excitation(None)  # None removes a table, as documented
    with pytest.raises(TypeError, match="out_dir must be a str"):
        sinew.run_cli(arm, out_dir=None, duration=0.01)


# -- 18.8 and Ctrl-C: step(n) -----------------------------------------------------------

def test_step_takes_whole_numbers(arm):
    with sinew.Data(arm) as d:
        for bad in (2.5, "3", True, None):
            with pytest.raises(TypeError, match="whole number of steps"):
                d.step(bad)
        with pytest.raises(ValueError, match="n >= 0"):
            d.step(-1)
        d.step(np.int64(3))
        d.step(0)
        assert d.time == pytest.approx(3 * d.dt, abs=0)


def test_step_in_chunks_that_fit_c_int(arm, monkeypatch):
    calls = []

    def fake_step(ptr, n, err):
        calls.append(n)
        return 0
    monkeypatch.setattr(_lib, "sinew_step", fake_step)
    with sinew.Data(arm) as d:
        for n in (2**31, 2**32 + 5):  # took 0 and 5 steps
            calls.clear()
            d.step(n)
            assert sum(calls) == n
            assert max(calls) <= 10000 and min(calls) > 0


def test_ctrl_c_stops_a_long_step(arm):
    with sinew.Data(arm, no_afferents=True) as d:
        n = 10**8  # minutes of stepping
        t = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
        t.start()
        try:
            with pytest.raises(KeyboardInterrupt):
                d.step(n)
        finally:
            t.cancel()
        done = round(d.time / d.dt)
        assert 0 < done < n and done % 10000 == 0
        assert not d.failed
        d.step(5)  # whole: it steps on
        assert round(d.time / d.dt) == done + 5


# -- 18.10: views after close ----------------------------------------------------------

def test_views_keep_the_memory_after_close(arm):
    d = sinew.Data(arm, init={"r_elbow_flex": 30})
    d.step(10)
    q, exc = d.q, d.excitation
    q_then = q.copy()
    handle = weakref.ref(d._h)
    d.close()
    gc.collect()
    assert handle() is not None and handle().alive  # the views hold the C data
    assert np.array_equal(q, q_then)  # was a read of freed memory
    exc[:] = 0.5  # was a write into freed memory
    with pytest.raises(sinew.Error, match="closed"):
        d.step()
    with pytest.raises(sinew.Error, match="closed"):
        d.q
    with pytest.raises(sinew.Error, match="closed"):
        d.excitation = 0.1
    assert d.closed and repr(d) == "<sinew.Data (closed)>"
    del q, exc
    gc.collect()
    assert handle() is None  # the last view gone: freed


def test_views_after_a_with_block(arm):
    with sinew.Data(arm) as d:
        d.step(3)
        force = d.force
        handle = weakref.ref(d._h)
    assert handle() is not None
    assert np.all(np.isfinite(force))
    del force
    gc.collect()
    assert handle() is None


def test_closed_model_lives_while_its_data_does(root):
    m = sinew.load(str(root / "limbs" / "planar_arm.xml"))
    d = sinew.Data(m)
    m.close()  # freed the model under the data
    d.step(20)
    assert np.all(np.isfinite(d.q))
    with pytest.raises(sinew.Error, match="closed"):
        sinew.Data(m)
    d.close()


# -- low: sys.exit in a sweep's fn -------------------------------------------------------

@pytest.mark.parametrize("workers", [0, 1])
def test_sys_exit_in_fn_is_a_sweep_error(workers):
    got = sinew.sweep(exiting_run, [{"code": 3}], workers=workers)  # workers=0 ended pytest
    assert len(got) == 1 and isinstance(got[0], sinew.SweepError)
    assert isinstance(got[0].error, SystemExit) and got[0].error.code == 3
