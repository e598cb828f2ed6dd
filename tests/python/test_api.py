"""The package's own contract: views over C memory, read-only outputs, lifetimes, run(),
run_cli(), Recorder."""
import gc
import os

import numpy as np
import pytest

import sinew
from reflex_loop import read_csv


def test_inputs_are_views_of_c_memory(arm):
    with sinew.Data(arm) as d:
        a = d.excitation
        assert a is d.excitation and a.dtype == np.float64 and a.flags.writeable and a.shape == (6,)
        d.excitation[:] = 0.05
        d.excitation[2] = 0.3
        d.excitation = np.full(6, 0.2)          # the setter copies into the view
        assert a[0] == 0.2 and d.excitation is a
        for name in ("gamma_dynamic", "gamma_static", "excitation_rate"):
            assert getattr(d, name).shape == (6,) and getattr(d, name).flags.writeable
        assert d.joint_torque.shape == (2,)
        d.step()
        np.testing.assert_array_equal(d.excitation_used, np.full(6, 0.2))


def test_writes_reach_c_without_copy(arm):
    """Writing through the view changes the simulation exactly as the excitation table does."""
    with sinew.Data(arm) as a, sinew.Data(arm) as b:
        a.excitation[3] = 0.4
        b.excitation = [0, 0, 0, 0.4, 0, 0]
        a.step(200)
        b.step(200)
        np.testing.assert_array_equal(a.q, b.q)
        assert a.force[3] > 1.0


def test_outputs_read_only_and_updated_in_place(arm):
    with sinew.Data(arm) as d:
        q = d.q
        names = ("q qd lmt vmt lce vce ace force activation u_eff ia ii ib power energy excitation_used").split()
        for n in names:
            v = getattr(d, n)
            assert not v.flags.writeable, n
            assert v.shape == ((2,) if n in ("q", "qd") else (6,)), n
        with pytest.raises(ValueError):
            d.q[0] = 1.0
        before = q.copy()
        d.excitation[:] = 0.3
        d.step(100)
        assert d.q is q and not np.array_equal(q, before)
        assert d.time == pytest.approx(0.1)
        assert np.all(d.energy > 0)


def test_init_degrees_and_q0(arm):
    with sinew.Data(arm, init={"r_elbow_flex": 90}) as d:
        assert d.q[1] == 90 * (3.14159265358979323846 / 180.0)
        assert d.q[0] == arm.joint_init[0]
        d.reset(init={"r_elbow_flex": 45})
        assert d.q[1] == 45 * sinew.DEG
    with sinew.Data(arm, q0=[0.1, 0.2]) as d:
        np.testing.assert_allclose(d.q, [0.1, 0.2], rtol=0, atol=1e-12)  # read back from ODE
    with pytest.raises(KeyError):
        sinew.Data(arm, init={"knee": 3})
    with pytest.raises(ValueError):
        sinew.Data(arm, init={"r_elbow_flex": 1000})
    with pytest.raises(sinew.LoadError, match="step"):
        sinew.Data(arm, dt=1.0)


def test_options(arm):
    with sinew.Data(arm, dt=0.0005, muscles_off=True, no_damping=True, no_afferents=True) as d:
        assert d.dt == 0.0005
        d.excitation[:] = 1.0
        d.step(10)
        assert d.time == pytest.approx(0.005)


def test_context_manager_and_lifetimes(arm):
    with sinew.Data(arm) as d:
        d.step()
    assert d.closed
    with pytest.raises(sinew.Error, match="closed"):
        d.step()
    # a Data keeps its Model alive; views keep the C memory alive
    m = sinew.load(arm.file if os.path.isabs(arm.file) else os.path.abspath(arm.file))
    d = sinew.Data(m)
    q = d.q
    del m
    gc.collect()
    d.step(5)
    ref = d.q.copy()
    del d
    gc.collect()
    np.testing.assert_array_equal(q, ref)


def test_run_returns_arrays(root, arm):
    out = sinew.run(arm, 0.2, excitation={"BIClong": 0.3, "BRA": 0.3}, init={"r_elbow_flex": 60},
                    record=("q", "force", "excitation_used"), every=10)
    assert out["t"].shape == (21,) and out["t"][0] == 0.0 and out["t"][-1] == pytest.approx(0.2)
    assert out["q"].shape == (21, 2) and out["force"].shape == (21, 6)
    assert np.all(out["excitation_used"][1:, 3] == 0.3) and np.all(out["excitation_used"][1:, 0] == 0.0)
    f = sinew.run(arm, 0.05, excitation=lambda t: np.full(6, min(1.0, 10 * t)), record=("excitation_used",))
    assert f["excitation_used"][-1, 0] == pytest.approx(10 * 0.049)
    with pytest.raises(ValueError):
        sinew.run(arm, 0.1, record=("nope",))


def test_run_cli_writes_the_command_files(root, arm, tmp_path, sinew_bin):
    import subprocess
    out = tmp_path / "py"
    res = sinew.run_cli(arm, str(out), duration=0.2, excitation=str(root / "limbs" / "planar_arm_excitation.csv"),
                        init={"r_elbow_flex": 90})
    assert res["rows"] == 201 and res["steps"] == 200
    for f in ("kinematics.csv", "muscles.csv", "afferents.csv", "kinematics.sto", "muscles.sto"):
        assert (out / f).is_file()
    cli = tmp_path / "cli"
    subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", "--duration", "0.2", "--excitation",
                    "limbs/planar_arm_excitation.csv", "--init", "r_elbow_flex=90", "--out", str(cli)],
                   cwd=str(root), check=True, capture_output=True)
    for f in ("kinematics.csv", "muscles.csv", "afferents.csv"):
        a, b = read_csv(out / f), read_csv(cli / f)
        assert a[0] == b[0]
        np.testing.assert_array_equal(a[1], b[1])
    with pytest.raises(sinew.LoadError):
        sinew.run_cli(arm, str(tmp_path / "bad"), excitation=str(root / "tests" / "data" / "bad_exc_name.csv"))
    assert not (tmp_path / "bad" / "kinematics.csv").exists()
    with pytest.raises(sinew.Stopped):
        sinew.run_cli(arm, str(tmp_path / "stopped"), duration=1.0, poll=lambda t, T: t > 0.3)


def test_recorder(arm, tmp_path):
    with sinew.Data(arm) as d:
        with sinew.Recorder(d, str(tmp_path / "rec"), sinew.KINEMATICS | sinew.AFFERENTS) as r:
            r.row()
            for _ in range(10):
                d.step()
                r.row()
        names, rows = read_csv(tmp_path / "rec" / "kinematics.csv")
        assert rows.shape == (11, 5) and rows[-1, 0] == pytest.approx(0.01)
        assert rows[-1, names.index("r_elbow_flex.q")] == d.q[1]
        with pytest.raises(RuntimeError):
            with sinew.Recorder(d, str(tmp_path / "gone")) as r:
                r.row()
                raise RuntimeError("x")
        assert not (tmp_path / "gone" / "muscles.csv").exists()


def test_library_found_beside_package():
    assert os.path.basename(sinew.LIBRARY_PATH).startswith("libsinew-sim.so")
