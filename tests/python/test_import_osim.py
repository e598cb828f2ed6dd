"""sinew.import_osim: the shipped arm26 imported from Python loads, and a refusal raises
LoadError with the file and line, writing nothing."""
import os

import pytest

import sinew

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _tree(tmp_path):
    (tmp_path / "limbs").mkdir()
    os.symlink(os.path.join(ROOT, "muscles"), tmp_path / "muscles")
    return tmp_path / "limbs"


def test_import_arm26_loads(tmp_path):
    limbs = _tree(tmp_path)
    out = limbs / "arm26_3d.xml"
    rep = tmp_path / "report.md"
    assert sinew.import_osim(os.path.join(ROOT, "limbs", "arm26.osim"), out, skip_unsupported=True,
                             fiber_types=os.path.join(ROOT, "limbs", "arm26_fiber_types.csv"), report=rep) == out
    m = sinew.load(out)
    assert m.joint_names == ["r_shoulder_elev", "r_elbow_flex"]
    assert m.muscle_names == ["TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA"]
    # the humeral heads' ellipsoids, with their quadrants, on the segments they engage
    text = rep.read_text()
    assert "wrap 'TRIlonghh' (quadrant z)" in text and "wrap 'BIClonghh' (quadrant -y)" in text


def test_import_refusal_raises(tmp_path):
    limbs = _tree(tmp_path)
    src = tmp_path / "torus.osim"
    # arm26 with a WrapTorus (not supported) on line 184, before TRIlonghh
    text = open(os.path.join(ROOT, "limbs", "arm26.osim")).read()
    src.write_text(text.replace('<WrapEllipsoid name="TRIlonghh">',
                                '<WrapTorus name="torus"></WrapTorus><WrapEllipsoid name="TRIlonghh">', 1))
    out = limbs / "x.xml"
    with pytest.raises(sinew.LoadError) as e:
        sinew.import_osim(src, out)
    assert "torus.osim:184" in str(e.value) and "WrapTorus" in str(e.value)
    assert not out.exists()


def test_import_planar_with_range_fits_the_shoulder(tmp_path):
    # the planar arm's recipe (limbs/planar_arm.xml's header): its shoulder moment arms follow
    # the importer's fit to the 3-D model, to 0.01 mm
    limbs = _tree(tmp_path)
    out = limbs / "arm26_planar.xml"
    rep = tmp_path / "report.md"
    sinew.import_osim(os.path.join(ROOT, "limbs", "arm26.osim"), out, planar=True, skip_unsupported=True, report=rep,
                      ranges={"r_shoulder_elev": (-67.5 * sinew.DEG, 90 * sinew.DEG)})
    m, ref = sinew.load(out), sinew.load(os.path.join(ROOT, "limbs", "planar_arm.xml"))
    text = rep.read_text()
    assert text.count("fitted about 'r_shoulder_elev'") == 3
    assert "range -67.5 .. 90 deg, as asked" in text
    worst = 0.0
    for deg in range(-65, 91, 5):
        q = [deg * sinew.DEG, 0.0]
        a, b = m.moment_arms(q), ref.moment_arms(q)
        worst = max(worst, float(abs(a - b).max()))
    assert worst < 0.5e-3
    # an unknown coordinate is named
    with pytest.raises(sinew.LoadError) as e:
        sinew.import_osim(os.path.join(ROOT, "limbs", "arm26.osim"), limbs / "y.xml", skip_unsupported=True,
                          ranges={"r_wrist": (0.0, 1.0)})
    assert "r_wrist" in str(e.value) and not (limbs / "y.xml").exists()
