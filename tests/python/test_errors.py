"""5. Errors: a runaway raises SimulationError naming the time and the body or muscle; the
data can be reset and used again; bad tables raise LoadError; a controller's exception comes
back from step(); none of it ends the process."""
import numpy as np
import pytest

import sinew


@pytest.fixture(scope="module")
def runaway(root):
    return sinew.load(str(root / "tests" / "data" / "runaway.xml"))


def test_runaway_raises_and_data_recovers(runaway):
    d = sinew.Data(runaway)
    d.excitation[runaway.muscle_index("puller")] = 1.0
    with pytest.raises(sinew.SimulationError) as ei:
        d.step(300)  # runs away within 0.3 s
    msg = str(ei.value)
    assert isinstance(ei.value, sinew.Error)
    assert "t=" in msg and (" s:" in msg)
    assert "'lever'" in msg or "'puller'" in msg, msg
    t_fail = float(msg.split("t=")[1].split(" s")[0])
    assert 0 < t_fail <= 0.3
    assert d.failed
    with pytest.raises(sinew.SimulationError, match="failed earlier"):
        d.step()
    d.reset()
    assert not d.failed and d.time == 0.0
    d.step(300)  # passive (excitation back to 0): fine
    assert d.time == pytest.approx(0.3) and np.all(np.isfinite(d.q))
    # and the same data can fail again, and recover again
    d.excitation[0] = 1.0
    with pytest.raises(sinew.SimulationError):
        d.step(1000)
    d.reset()
    assert not d.failed
    d.close()


def test_run_raises_simulation_error(runaway, root):
    with pytest.raises(sinew.SimulationError, match="t="):
        sinew.run(runaway, 1.0, excitation=str(root / "tests" / "data" / "runaway_exc.csv"))


def test_non_finite_input_refused(arm):
    with sinew.Data(arm) as d:
        d.excitation[2] = np.nan
        with pytest.raises(sinew.SimulationError, match="TRImed"):
            d.step()
        d.excitation[2] = 0.1
        d.joint_torque[1] = np.inf
        with pytest.raises(sinew.SimulationError, match="r_elbow_flex"):
            d.step()
        d.joint_torque[1] = 0.0
        d.step(10)


def test_bad_tables_raise_load_error(root, arm, tmp_path):
    data = root / "tests" / "data"
    with sinew.Data(arm) as d:
        with pytest.raises(sinew.LoadError, match=r"bad_exc_name\.csv:\d+: "):
            d.load_excitation(str(data / "bad_exc_name.csv"))
        with pytest.raises(sinew.LoadError):
            d.load_excitation(str(tmp_path / "missing.csv"))
        bad = tmp_path / "reflex.xml"
        bad.write_text('<?xml version="1.0"?>\n<reflexes>\n  <reflex from="BRA" afferent="ia" to="NOPE" gain="0.004" '
                       'delay="0.025" threshold="100"/>\n</reflexes>\n')
        with pytest.raises(sinew.LoadError) as ei:
            d.load_reflexes(str(bad))
        assert str(ei.value).startswith(f"{bad}:3: ") and "NOPE" in str(ei.value)
        pert = tmp_path / "pert.csv"
        pert.write_text("t,nojoint.torque\n0,0\n1,1\n")
        with pytest.raises(sinew.LoadError, match="nojoint"):
            d.load_perturbation(str(pert))
        fus = tmp_path / "fus.csv"
        fus.write_text("t,BRA.gamma_sideways\n0,0\n1,1\n")
        with pytest.raises(sinew.LoadError, match="gamma"):
            d.load_fusimotor(str(fus))
        d.step(10)  # still usable
        assert d.time == pytest.approx(0.01)


def test_controller_exception_reraised(arm):
    with sinew.Data(arm) as d:
        calls = []

        def ctl(data):
            calls.append(data.time)
            if len(calls) == 5:
                raise ValueError("boom")
        d.set_controller(ctl)
        with pytest.raises(ValueError, match="boom"):
            d.step(10)
        assert len(calls) == 5 and d.time == pytest.approx(0.004)
        assert not d.failed
        d.set_controller(None)
        d.step(3)
        assert len(calls) == 5 and d.time == pytest.approx(0.007)


def test_controller_equals_direct_writes(arm):
    """A controller writing the inputs gives the same bits as writing them between steps."""
    def exc_at(t):
        return 0.1 + 0.1 * np.sin(2 * np.pi * 2 * np.arange(6) * t)
    with sinew.Data(arm) as a:
        qs = []
        for _ in range(300):
            a.excitation = exc_at(a.time)
            a.step()
            qs.append(a.q.copy())
    with sinew.Data(arm) as b:
        seen = []

        def ctl(data):
            seen.append(data.time)
            data.excitation[:] = exc_at(data.time)
        b.set_controller(ctl)
        qb = []
        for _ in range(300):
            b.step()
            qb.append(b.q.copy())
    assert np.array_equal(np.array(qs), np.array(qb))
    assert seen[0] == 0.0 and len(seen) == 300
