"""1. Loading limbs: names and counts; a bad file raises LoadError with file:line:."""
import sinew


def test_planar_arm_names(root):
    m = sinew.load(str(root / "limbs" / "planar_arm.xml"))
    assert m.muscle_names == ["TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA"]
    assert m.nmuscle == 6
    assert m.joint_names == ["r_shoulder_elev", "r_elbow_flex"]
    assert m.njoint == 2
    assert m.nbody == len(m.body_names) == 3
    assert m.dt == 0.001
    assert m.name == "planar_arm"
    assert m.file.endswith("planar_arm.xml")
    assert m.joint_lo.shape == m.joint_hi.shape == m.joint_init.shape == (2,)
    assert all(m.joint_lo <= m.joint_init) and all(m.joint_init <= m.joint_hi)
    assert m.muscle_index("BRA") == 5 and m.joint_index("r_elbow_flex") == 1


def test_cat_hindlimb_counts(root):
    m = sinew.load(root / "limbs" / "cat_hindlimb.xml")  # a PathLike works too
    assert m.nmuscle == len(m.muscle_names) == 31
    assert len(set(m.muscle_names)) == 31
    assert m.njoint == len(m.joint_names) > 0


BAD = """<?xml version="1.0"?>
<limb name="bad" planar="true" gravity="0 0 0" fiber_types="{ft}">
  <body name="base">
    <body name="lever" pos="0 0 0" mass="0.1" com="0.05 0 0" inertia="1e-4 1e-4 1e-4">
      <joint name="spin" axis="0 0 1" range="-170 170" init="0" stiffness="-3"/>
    </body>
  </body>
</limb>
"""


def test_bad_limb_raises_load_error_with_file_line(root, tmp_path):
    bad = tmp_path / "bad_limb.xml"
    bad.write_text(BAD.format(ft=root / "muscles" / "fiber_types.xml"))
    try:
        sinew.load(str(bad))
    except sinew.LoadError as e:
        msg = str(e)
        assert msg.startswith(f"{bad}:5: "), msg
        assert "stiffness" in msg
        assert e.file == str(bad) and e.line == 5
        assert isinstance(e, sinew.Error) and isinstance(e, Exception)
    else:
        raise AssertionError("no LoadError")
    # the process goes on, and a good load works after
    m = sinew.load(str(root / "limbs" / "planar_arm.xml"))
    assert m.nmuscle == 6


def test_missing_file_and_malformed(root, tmp_path):
    for p in (tmp_path / "nope.xml", root / "tests" / "data" / "bad_malformed.xml"):
        try:
            sinew.load(str(p))
        except sinew.LoadError as e:
            assert str(p) in str(e)
        else:
            raise AssertionError(f"{p} loaded")


def test_overrides_refused_or_applied(root):
    arm = str(root / "limbs" / "planar_arm.xml")
    assert sinew.load(arm, overrides=None).nmuscle == 6
    assert sinew.load(arm, overrides={}).nmuscle == 6
    try:
        m = sinew.load(arm, overrides={"BRA.mass": 0.2})
    except sinew.LoadError as e:  # this build of the C side refuses overrides
        assert "override" in str(e)
    else:
        assert m.nmuscle == 6
    try:
        sinew.load(arm, overrides={"NOSUCH.mass": 0.2})
    except sinew.LoadError:
        pass
    else:
        raise AssertionError("an override of an unknown muscle was accepted")
