"""7. Kinematic drive: lmt at a pose equals `sinew moment-arms`."""
import subprocess

import numpy as np
import pytest

import sinew
from reflex_loop import read_csv

POSES = ((20.0, 60.0), (0.0, 90.0), (45.0, 10.0))


@pytest.mark.parametrize("shoulder,elbow", POSES)
def test_set_kinematics_lmt_equals_moment_arms(root, sinew_bin, arm, tmp_path, shoulder, elbow):
    p = subprocess.run([str(sinew_bin), "moment-arms", "limbs/planar_arm.xml", "--joint", "r_elbow_flex",
                        "--from", repr(elbow), "--to", repr(elbow), "--set", f"r_shoulder_elev={shoulder!r}"],
                       cwd=str(root), check=True, capture_output=True, text=True)
    f = tmp_path / "ma.csv"
    f.write_text(p.stdout)
    names, rows = read_csv(f)
    assert rows.shape[0] == 1 and rows[0, 0] == elbow
    with sinew.Data(arm) as d:
        q = np.zeros(arm.njoint)
        q[arm.joint_index("r_shoulder_elev")] = shoulder * sinew.DEG
        q[arm.joint_index("r_elbow_flex")] = elbow * sinew.DEG
        d.set_kinematics(q)
        assert np.array_equal(d.q, q) and np.all(d.qd == 0.0)
        for c, n in enumerate(names):
            if n.endswith(".lmt"):
                i = arm.muscle_index(n[:-4])
                assert d.lmt[i] == pytest.approx(rows[0, c], rel=1e-12, abs=0), n
        # steps advance time and the muscles, not the bodies
        d.step(50)
        assert np.array_equal(d.q, q) and d.time == pytest.approx(0.05)
        assert np.all(np.isfinite(d.lce))
        d.reset()
        d.step(10)  # dynamic again
        assert d.time == pytest.approx(0.01)


def test_set_kinematics_refuses_non_finite(arm):
    with sinew.Data(arm) as d:
        with pytest.raises(sinew.SimulationError, match="not finite"):
            d.set_kinematics([0.0, np.nan])
        with pytest.raises(ValueError):
            d.set_kinematics([0.0])
