"""2. Python equals the CLI on the reflex experiment; causality. 3. The reflex's effect."""
import subprocess

import numpy as np
import pytest

import sinew
from reflex_loop import Pulse, python_reflex_run, read_csv, read_reflexes

INIT = {"r_elbow_flex": 90, "r_shoulder_elev": 0}
DURATION = 1.5  # the tonic table's span (sinew run's default duration)


@pytest.fixture(scope="module")
def cli_out(root, sinew_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_reflex")
    subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", "--excitation", "limbs/planar_arm_tonic.csv",
                    "--reflex", "limbs/planar_arm_reflex.xml", "--perturb", "limbs/planar_arm_perturb.csv",
                    "--init", "r_elbow_flex=90", "--init", "r_shoulder_elev=0", "--out", str(out)],
                   cwd=str(root), check=True, capture_output=True)
    kin = read_csv(out / "kinematics.csv")
    mus = read_csv(out / "muscles.csv")
    return kin, mus


@pytest.fixture(scope="module")
def py_runs(root, arm):
    rx = read_reflexes(root / "limbs" / "planar_arm_reflex.xml", arm, arm.dt)
    pulse = Pulse(root / "limbs" / "planar_arm_perturb.csv", arm)
    with_pulse = python_reflex_run(sinew, arm, DURATION, rx, pulse, INIT)
    no_pulse = python_reflex_run(sinew, arm, DURATION, rx, None, INIT)
    return rx, with_pulse, no_pulse


def _col(table, name):
    names, rows = table
    return rows[:, names.index(name)]


def test_python_equals_cli(arm, cli_out, py_runs):
    kin, mus = cli_out
    _, py, _ = py_runs
    n = len(py["t"])
    assert kin[1].shape[0] == n == mus[1].shape[0] == 1501
    np.testing.assert_array_equal(_col(kin, "t"), py["t"])
    worst = {}
    for j, jn in enumerate(arm.joint_names):
        for f in ("q", "qd"):
            diff = np.max(np.abs(_col(kin, f"{jn}.{f}") - py[f][:, j]))
            worst[f] = max(worst.get(f, 0.0), diff)
            assert diff <= 1e-8, (jn, f, diff)
    for i, mn in enumerate(arm.muscle_names):
        for f in ("lmt", "lce", "force", "excitation"):
            c, p = _col(mus, f"{mn}.{f}"), py[f][:, i]
            if f == "force":
                diff = np.max(np.abs(c - p) / np.maximum(np.abs(c), 1e-12))
            else:
                diff = np.max(np.abs(c - p))
            worst[f] = max(worst.get(f, 0.0), diff)
            assert diff <= 1e-8, (mn, f, diff)
    print("max differences Python vs CLI:", worst)
    # written with round-trip digits: in fact identical
    for j, jn in enumerate(arm.joint_names):
        np.testing.assert_array_equal(_col(kin, f"{jn}.q"), py["q"][:, j])
    for i, mn in enumerate(arm.muscle_names):
        np.testing.assert_array_equal(_col(mus, f"{mn}.force"), py["force"][:, i])


def test_reflex_is_causal(arm, py_runs):
    rx, py, ref = py_runs
    onset = 0.5
    shortest = min(d for *_, d, _t in rx) * arm.dt
    assert abs(shortest - 0.025) < 1e-12
    t = py["t"]
    targets = sorted({to for _f, _a, to, *_ in rx})
    same_until = onset + shortest - arm.dt
    upto = t <= same_until + 1e-12
    for i in targets:
        np.testing.assert_array_equal(py["excitation"][upto, i], ref["excitation"][upto, i])
    # and the pulse does reach the reflex later on
    diff = np.any(py["excitation"][:, targets] != ref["excitation"][:, targets], axis=1)
    first = t[np.argmax(diff)]
    print(f"reflex excitation first departs from the no-pulse run at t = {first:.3f} s")
    assert diff.any() and first > same_until


def _deflection(root, arm, reflexes):
    kw = dict(excitation=str(root / "limbs" / "planar_arm_tonic.csv"), init=INIT, record=("q",), reflexes=reflexes)
    a = sinew.run(arm, DURATION, perturbation=str(root / "limbs" / "planar_arm_perturb.csv"), **kw)
    b = sinew.run(arm, DURATION, **kw)
    j = arm.joint_index("r_elbow_flex")
    return np.degrees(np.max(np.abs(a["q"][:, j] - b["q"][:, j])))


def test_reflex_reduces_deflection(root, arm):
    with_rx = _deflection(root, arm, str(root / "limbs" / "planar_arm_reflex.xml"))
    without = _deflection(root, arm, None)
    print(f"elbow deflection: with reflex {with_rx:.3f} deg, without {without:.3f} deg, ratio {with_rx / without:.3f}")
    assert without > 1.0
    assert with_rx <= 0.8 * without


def test_builtin_reflex_equals_python_loop(root, arm, py_runs):
    """Data with the C reflexes and tables loaded gives the Python loop's bits."""
    _, py, _ = py_runs
    out = sinew.run(arm, DURATION, excitation=str(root / "limbs" / "planar_arm_tonic.csv"), init=INIT,
                    reflexes=str(root / "limbs" / "planar_arm_reflex.xml"),
                    perturbation=str(root / "limbs" / "planar_arm_perturb.csv"),
                    record=("q", "qd", "force", "excitation_used"))
    np.testing.assert_array_equal(out["q"], py["q"])
    np.testing.assert_array_equal(out["force"], py["force"])
    np.testing.assert_array_equal(out["excitation_used"][1:], py["excitation"][:-1])
