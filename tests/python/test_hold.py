"""Held postures from Python: sinew.hold equals sinew hold's table bit for bit, a data started
held stays at its pose, a pose out of reach raises HoldError naming the joint, and run /
run_cli with hold= equal sinew run --hold."""
import subprocess

import numpy as np
import pytest

import sinew
from reflex_loop import read_csv

POSE90 = {"r_elbow_flex": 90, "r_shoulder_elev": 0}


@pytest.fixture(scope="module")
def held90(arm):
    return sinew.hold(arm, POSE90, cocontraction=0.05)


def test_hold_equals_the_command_bit_for_bit(root, sinew_bin, arm, held90, tmp_path):
    cli = tmp_path / "cli.csv"
    p = subprocess.run([str(sinew_bin), "hold", "limbs/planar_arm.xml", "--pose", "r_elbow_flex=90", "--pose",
                        "r_shoulder_elev=0", "--cocontraction", "0.05", "--out", str(cli)],
                       cwd=str(root), capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    names, rows = read_csv(cli)
    assert names == ["t"] + arm.muscle_names and rows.shape == (1, 1 + arm.nmuscle)
    assert rows[0, 0] == 0.0
    np.testing.assert_array_equal(rows[0, 1:], held90.excitation)  # every bit (17 digits read back)
    mine = tmp_path / "py.csv"
    arm.write_excitation(held90.excitation, mine)
    assert mine.read_bytes() == cli.read_bytes()
    # the report's residuals are the Hold's (printed to 6 digits)
    for j, jn in enumerate(arm.joint_names):
        line = next(x for x in p.stdout.splitlines() if x.startswith(jn + ","))
        assert float(line.split(",")[3]) == pytest.approx(held90.residual[j], rel=1e-5)


def test_hold_result(arm, held90):
    h = held90
    assert isinstance(h, sinew.Hold)
    assert h.excitation.shape == (arm.nmuscle,) and h.excitation.dtype == np.float64
    assert h.residual.shape == (arm.njoint,)
    assert np.all(h.excitation >= 0.05) and np.all(h.excitation <= 1.0)
    assert h.max_residual == np.max(np.abs(h.residual)) and h.max_residual < 1e-6
    assert h.worst_joint in arm.joint_names and h.iterations >= 1
    assert h.cocontraction == 0.05
    np.testing.assert_array_equal(h.q, [0.0, 90 * sinew.DEG])
    # BIClong (the strongest shoulder flexor; BICshort stays at the floor) carries the forearm's
    # weight about the shoulder
    assert h.excitation[arm.muscle_index("BIClong")] == pytest.approx(0.6305345568, abs=1e-9)
    assert h.excitation[arm.muscle_index("BICshort")] == 0.05
    # the same from the model's method, an array pose in rad, and the default dt given
    h2 = arm.hold([0.0, 90 * sinew.DEG], cocontraction=0.05, dt=0.001)
    np.testing.assert_array_equal(h2.excitation, h.excitation)


def test_held_data_balances_and_stays(arm, held90):
    """At the held state the muscles' moments balance gravity (the residual the hold
    reports), and 2 s later the arm is still within 0.5 deg and 0.5 deg/s of the pose."""
    with sinew.Data(arm, init=POSE90, hold=True, cocontraction=0.05) as d:
        assert d.time == 0.0
        np.testing.assert_array_equal(d.excitation, held90.excitation)
        np.testing.assert_array_equal(d.held.excitation, held90.excitation)
        torque = d.moment_arms().T @ d.force + arm.gravity_torque(d.q)
        np.testing.assert_allclose(torque, held90.residual, atol=1e-6)
        q0 = np.array([0.0, 90 * sinew.DEG])
        worst_q = worst_qd = 0.0
        for _ in range(200):
            d.step(10)
            worst_q = max(worst_q, np.max(np.abs(d.q - q0)))
            worst_qd = max(worst_qd, np.max(np.abs(d.qd)))
        assert d.time == pytest.approx(2.0)
        assert worst_q < 0.5 * sinew.DEG, worst_q / sinew.DEG
        assert worst_qd < 0.5 * sinew.DEG, worst_qd / sinew.DEG
    # without the hold (passive equilibrium, no drive) the elbow falls far
    with sinew.Data(arm, init=POSE90) as d:
        d.step(500)
        assert abs(d.q[1] - 90 * sinew.DEG) > 20 * sinew.DEG


def test_pose_out_of_reach_names_the_joint(arm):
    with pytest.raises(sinew.HoldError) as ei:
        sinew.hold(arm, {"r_elbow_flex": 120, "r_shoulder_elev": 0})
    e = ei.value
    assert isinstance(e, sinew.Error)
    assert "cannot be held" in str(e) and "joint 'r_shoulder_elev' keeps a residual torque of -0.8747" in str(e)
    assert e.joint == "r_shoulder_elev"
    assert e.result.residual[0] == pytest.approx(-0.875, abs=0.01)
    assert e.result.max_residual > 0.5
    # a data asked to start there raises the same, and a data held fails nothing
    with pytest.raises(sinew.HoldError, match="r_shoulder_elev"):
        sinew.Data(arm, init={"r_elbow_flex": 120, "r_shoulder_elev": 0}, hold=True)
    # with the upper arm supported (an external shoulder torque) the elbow is held at 120 deg
    h = sinew.hold(arm, {"r_elbow_flex": 120, "r_shoulder_elev": 0}, torque={"r_shoulder_elev": 1.5})
    assert h.max_residual < 1e-6
    with sinew.Data(arm) as d:
        d.step(50)
        h2 = d.hold({"r_elbow_flex": 120, "r_shoulder_elev": 0}, torque={"r_shoulder_elev": 1.5})
        np.testing.assert_array_equal(h2.excitation, h.excitation)
        np.testing.assert_array_equal(d.joint_torque, [1.5, 0.0])  # the support stays applied
        assert d.time == 0.0
        d.step(1000)
        assert np.max(np.abs(d.q - h.q)) < 0.5 * sinew.DEG


def test_bad_hold_input(arm):
    with pytest.raises(sinew.Error, match=r"co-contraction 1 is outside \[0, 1\)"):
        sinew.hold(arm, POSE90, cocontraction=1.0)
    with pytest.raises(ValueError, match="outside the joint's range"):
        sinew.hold(arm, {"r_elbow_flex": 140})
    with pytest.raises(sinew.Error, match="joint 'r_elbow_flex': angle"):
        sinew.hold(arm, [0.0, 140 * sinew.DEG])
    with pytest.raises(KeyError, match="no joint 'elbow'"):
        sinew.hold(arm, {"elbow": 90})
    with pytest.raises(ValueError, match="2 values"):
        sinew.hold(arm, [0.0])
    with pytest.raises(ValueError, match="tolerance must be positive"):
        sinew.hold(arm, POSE90, tolerance=0.0)
    with pytest.raises(ValueError, match="with hold=True"):
        sinew.Data(arm, cocontraction=0.1)


def test_hold_where_the_data_is_and_reset_held(arm, held90):
    with sinew.Data(arm, init=POSE90) as d:
        assert d.held is None
        h = d.hold(cocontraction=0.05)  # pose None: the data's current angles (read back from ODE)
        assert d.held is h
        np.testing.assert_allclose(h.excitation, held90.excitation, atol=1e-9)
        d.step(100)
        d.reset_held(POSE90, held90.excitation)
        assert d.time == 0.0 and d.held is None  # given excitations, not a hold's
        np.testing.assert_array_equal(d.excitation, held90.excitation)
        with sinew.Data(arm, init=POSE90, hold=True, cocontraction=0.05) as e:
            for name in ("q", "force", "lce", "activation", "ia", "ib"):
                np.testing.assert_array_equal(getattr(d, name), getattr(e, name), err_msg=name)
            d.step(300)
            e.step(300)
            np.testing.assert_array_equal(d.q, e.q)
        with pytest.raises(sinew.Error, match="outside"):
            d.reset_held(POSE90, np.full(arm.nmuscle, 1.5))
        d.hold(POSE90)
        d.reset()
        assert d.held is None


def test_run_and_run_cli_hold_equal_the_command(root, sinew_bin, arm, tmp_path):
    """sinew.run(hold=True) and run_cli(hold=True) start where sinew run --hold starts (the
    reflexes loaded first, their history at the held afferents) and go on the same."""
    args = ["--init", "r_elbow_flex=90", "--init", "r_shoulder_elev=0", "--hold", "--cocontraction", "0.05",
            "--reflex", "limbs/planar_arm_reflex.xml", "--duration", "0.5"]
    subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", *args, "--out", str(tmp_path / "cli")],
                   cwd=str(root), check=True, capture_output=True)
    reflex = str(root / "limbs" / "planar_arm_reflex.xml")
    sinew.run_cli(arm, out_dir=str(tmp_path / "py"), duration=0.5, init=POSE90, hold=True, cocontraction=0.05,
                  reflex=reflex)
    for f in ("kinematics.csv", "muscles.csv", "afferents.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    out = sinew.run(arm, 0.5, init=POSE90, hold=True, cocontraction=0.05, reflexes=reflex, record=("q", "force"))
    names, kin = read_csv(tmp_path / "cli" / "kinematics.csv")
    for j, jn in enumerate(arm.joint_names):
        np.testing.assert_allclose(out["q"][:, j], kin[:, names.index(jn + ".q")], rtol=0, atol=1e-12)
    assert np.max(np.abs(out["q"][:, 1] - 90 * sinew.DEG)) < 0.5 * sinew.DEG
    with pytest.raises(sinew.HoldError, match="r_shoulder_elev") as ei:
        sinew.run_cli(arm, out_dir=str(tmp_path / "no"), init={"r_elbow_flex": 120, "r_shoulder_elev": 0},
                      hold=True)
    assert ei.value.joint == "r_shoulder_elev"
    assert not (tmp_path / "no").exists()
    with pytest.raises(ValueError, match="no excitation"):
        sinew.run(arm, 0.1, excitation=0.1, hold=True)
    with pytest.raises(sinew.LoadError, match="no excitation table"):
        sinew.run_cli(arm, out_dir=str(tmp_path / "bad"), hold=True,
                      excitation=str(root / "limbs" / "planar_arm_tonic.csv"))
