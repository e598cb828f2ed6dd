"""init= angles with an explicit unit: "90deg" is the bare number 90 (degrees, as sinew run
--init takes it), "1.571rad" is radians as given; anything else is refused naming the joint."""
import subprocess

import numpy as np
import pytest

import sinew


def test_units(arm, sinew_bin, root, tmp_path):
    je = arm.joint_index("r_elbow_flex")
    bare = arm.q0({"r_elbow_flex": 90})
    np.testing.assert_array_equal(arm.q0({"r_elbow_flex": "90deg"}), bare)
    np.testing.assert_array_equal(arm.q0({"r_elbow_flex": " 90 deg "}), bare)
    assert arm.q0({"r_elbow_flex": "1.571rad"})[je] == 1.571
    assert arm.q0({"r_shoulder_elev": "-0.25e-1rad"})[arm.joint_index("r_shoulder_elev")] == -0.025
    with sinew.Data(arm, init={"r_elbow_flex": "1.2rad"}) as d:
        assert abs(d.q[je] - 1.2) < 1e-15
    # the same bits as the command's degrees
    subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", "--init", "r_elbow_flex=45.5", "--duration", "0.01",
                    "--out", str(tmp_path / "cli")], cwd=str(root), check=True, capture_output=True)
    sinew.run_cli(arm, out_dir=str(tmp_path / "py"), init={"r_elbow_flex": "45.5deg"}, duration=0.01)
    assert (tmp_path / "py" / "kinematics.csv").read_bytes() == (tmp_path / "cli" / "kinematics.csv").read_bytes()


def test_bad_units(arm):
    for bad in ("90", "90 degrees", "90 gon"):  # no unit: a number is wanted
        with pytest.raises(TypeError, match="init 'r_elbow_flex' must be a real number .* or a string with its unit"):
            arm.q0({"r_elbow_flex": bad})
    for bad in ("deg", "1_0deg", "ninety deg", "90grad", "nanrad"):
        with pytest.raises(ValueError, match="r_elbow_flex"):
            arm.q0({"r_elbow_flex": bad})
    with pytest.raises(ValueError, match=r"r_elbow_flex = 3rad is outside the joint's range \[0, 130"):
        arm.q0({"r_elbow_flex": "3rad"})
    with pytest.raises(ValueError, match=r"r_elbow_flex = 140 deg is outside"):
        arm.q0({"r_elbow_flex": 140})
