"""Geometry and parameters through the package: body poses and the hand point against
forward kinematics by hand from the arm's segment lengths, the Jacobian against finite
differences, moment arms and path lengths against sinew moment-arms, muscle parameters
against the limb file."""
import io
import subprocess

import numpy as np
import pytest

import sinew

DEG = sinew.DEG
# limbs/planar_arm.xml: base at (0, 0.8, 0); the humerus (the shoulder hinge at its origin)
# at (-0.017545, -0.007, 0) from it; the forearm (the elbow hinge) at (0.0061, -0.2904, 0)
# on the humerus; arm26's wrist site (the hand) at (0.007, -0.261, 0) on the forearm. Every
# hinge turns about +z.
SHOULDER = np.array([-0.017545, 0.8 - 0.007, 0.0])
HUMERUS = np.array([0.0061, -0.2904, 0.0])
HAND = np.array([0.007, -0.261, 0.0])
POSES = [(0.0, 90.0), (30.0, 45.0), (-60.0, 0.0), (85.0, 130.0), (12.5, 77.25)]


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _by_hand(q):
    elbow = SHOULDER + _rz(q[0]) @ HUMERUS
    return elbow, elbow + _rz(q[0] + q[1]) @ HAND


def test_hand_point_equals_forward_kinematics(arm):
    forearm = arm.body_index("r_ulna_radius_hand")
    with sinew.Data(arm) as d:
        for sh, el in POSES:
            q = np.array([sh, el]) * DEG
            qd = np.array([0.3, -1.1])
            d.set_kinematics(q, qd)
            elbow, hand = _by_hand(q)
            np.testing.assert_allclose(d.body_pos("base"), [0.0, 0.8, 0.0], rtol=0, atol=1e-15)
            np.testing.assert_allclose(d.body_pos("r_humerus"), SHOULDER, rtol=0, atol=1e-12)
            np.testing.assert_allclose(d.body_pos(forearm), elbow, rtol=0, atol=1e-12)
            np.testing.assert_allclose(d.body_rot("r_humerus"), _rz(q[0]), rtol=0, atol=1e-12)
            np.testing.assert_allclose(d.body_rot(forearm), _rz(q[0] + q[1]), rtol=0, atol=1e-12)
            pos, vel = d.point(forearm, HAND)
            np.testing.assert_allclose(pos, hand, rtol=0, atol=1e-12)
            # velocity by hand: w1 x (hand - shoulder) + w2 x (hand - elbow), w about +z
            z = np.array([0.0, 0.0, 1.0])
            v = qd[0] * np.cross(z, hand - SHOULDER) + qd[1] * np.cross(z, hand - elbow)
            np.testing.assert_allclose(vel, v, rtol=0, atol=1e-12)
            # the body's origin is the point at local 0
            np.testing.assert_array_equal(d.point(forearm)[0], d.body_pos(forearm))


def test_jacobian_equals_finite_differences(arm):
    h = 1e-6
    with sinew.Data(arm) as d:
        # the differences stay inside the joints' ranges (set_kinematics refuses angles past them):
        # poses at a range's end step inwards by 2h
        lo, hi = arm.joint_lo, arm.joint_hi
        for sh, el in POSES:
            q = np.clip(np.array([sh, el]) * DEG, lo + 2 * h, hi - 2 * h)
            jac = arm.point_jacobian(q, "r_ulna_radius_hand", HAND)
            assert jac.shape == (3, arm.njoint)
            fd = np.empty_like(jac)
            for j in range(arm.njoint):
                dq = np.zeros(arm.njoint)
                dq[j] = h
                d.set_kinematics(q + dq)
                p1 = d.point(2, HAND)[0]
                d.set_kinematics(q - dq)
                p0 = d.point(2, HAND)[0]
                fd[:, j] = (p1 - p0) / (2 * h)
            np.testing.assert_allclose(jac, fd, rtol=0, atol=1e-6)
            # and the analytic one: z x (p - hinge), per hinge
            elbow, hand = _by_hand(q)
            z = np.array([0.0, 0.0, 1.0])
            np.testing.assert_allclose(jac[:, 0], np.cross(z, hand - SHOULDER), rtol=0, atol=1e-12)
            np.testing.assert_allclose(jac[:, 1], np.cross(z, hand - elbow), rtol=0, atol=1e-12)
    # a pose as init= degrees is the same
    np.testing.assert_array_equal(arm.point_jacobian({"r_shoulder_elev": 30, "r_elbow_flex": 45}, 2, HAND),
                                  arm.point_jacobian(np.array([30.0, 45.0]) * DEG, 2, HAND))


def _cli_table(sinew_bin, root, args):
    out = subprocess.run([str(sinew_bin), "moment-arms", "limbs/planar_arm.xml", *args], cwd=str(root),
                         check=True, capture_output=True, text=True).stdout
    names = out.splitlines()[0].split(",")
    return names, np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1, ndmin=2)


def test_moment_arms_equal_the_command_at_20_poses(root, sinew_bin, arm):
    """At 4 shoulder angles x 5 elbow angles: the elbow moment arms and path lengths the
    command prints, and at 4 elbow angles x 5 shoulder angles the shoulder's."""
    je, js = arm.joint_index("r_elbow_flex"), arm.joint_index("r_shoulder_elev")
    checked = 0
    for joint, other, fixed, sweep in (("r_elbow_flex", "r_shoulder_elev", (-30, 0, 30, 60), (10, 130, 30)),
                                       ("r_shoulder_elev", "r_elbow_flex", (10, 45, 90, 120), (-60, 90, 37.5))):
        j = arm.joint_index(joint)
        for v in fixed:
            names, rows = _cli_table(sinew_bin, root, ["--joint", joint, "--from", str(sweep[0]), "--to",
                                                       str(sweep[1]), "--step", str(sweep[2]), "--set",
                                                       f"{other}={v}"])
            assert rows.shape[0] == 5
            for row in rows:
                q = np.zeros(arm.njoint)
                q[j] = row[0] * DEG
                q[arm.joint_index(other)] = v * DEG
                r = arm.moment_arms(q)
                lmt = arm.path_lengths(q)
                assert r.shape == (arm.nmuscle, arm.njoint) and lmt.shape == (arm.nmuscle,)
                spanning = set()
                for i, mn in enumerate(arm.muscle_names):
                    if f"{mn}.r" in names:
                        spanning.add(mn)
                        assert abs(r[i, j] - row[names.index(f"{mn}.r")]) <= 1e-12, (mn, q)
                        assert abs(lmt[i] - row[names.index(f"{mn}.lmt")]) <= 1e-12, (mn, q)
                    else:
                        assert abs(r[i, j]) <= 1e-12, (mn, joint)  # not spanning it (rounding: 1e-16)
                assert spanning
                # a data at that pose gives the same arms
                with sinew.Data(arm, q0=q) as d:
                    d.set_kinematics(q)
                    np.testing.assert_allclose(d.moment_arms(), r, rtol=0, atol=1e-12)
                    np.testing.assert_allclose(d.lmt, lmt, rtol=0, atol=1e-12)
                checked += 1
    assert checked == 40
    assert je != js


def test_gravity_torque_by_hand(arm):
    """Elbow at 90, shoulder at 0: the forearm (1.534315 kg, COM 0.181479 m along it) is
    horizontal; its weight's arm about the shoulder is 6.1 mm longer (the elbow's offset)."""
    g = 9.8066
    tau = arm.gravity_torque({"r_shoulder_elev": 0, "r_elbow_flex": 90})
    elbow = -1.534315 * g * 0.181479
    assert tau[arm.joint_index("r_elbow_flex")] == pytest.approx(elbow, rel=1e-9)
    assert tau[arm.joint_index("r_shoulder_elev")] == pytest.approx(elbow - 1.534315 * g * 0.0061, rel=1e-9)


def test_muscle_parameters_and_ranges(arm):
    i = arm.muscle_index("TRIlong")
    p = arm.muscle_params("TRIlong")
    assert isinstance(p, sinew.MuscleParams) and p == arm.muscle_params(i)
    # the limb file's values (TRIlong: mass 0.356672 kg, l0 0.1340 m, l0t 0.194046 m, 12 deg)
    assert (p.l0, p.l0t, p.mass) == (0.1340, 0.194046, 0.356672)
    assert p.pennation == pytest.approx(0.209440, abs=1e-12)
    # F0 = 31.8 N/cm^2 x PCSA, PCSA = mass / (1.06 g/cm^3 x L0): 798.52 N
    assert p.f0 == pytest.approx(31.8e4 * 0.356672 / (1060.0 * 0.1340), rel=1e-12)
    assert p.f0 == pytest.approx(798.52, abs=0.005)
    assert p.lmt_max > p.l0 + p.l0t * 0.9
    for f in sinew.MuscleParams._fields:
        a = getattr(arm, f)
        assert a.shape == (arm.nmuscle,) and a[i] == getattr(p, f)
        assert not a.flags.writeable
    assert arm.muscle_params("BIClong").pennation == 0.0
    with pytest.raises(KeyError, match="no muscle 'biceps'"):
        arm.muscle_params("biceps")
    with pytest.raises(IndexError, match="out of range"):
        arm.muscle_params(arm.nmuscle)
    # joint ranges in rad and in degrees
    lo, hi = arm.joint_range_deg["r_shoulder_elev"]
    assert lo == pytest.approx(-67.5, abs=1e-12) and hi == pytest.approx(90.0, abs=1e-12)
    assert arm.joint_range_deg["r_elbow_flex"][1] == pytest.approx(130.0, abs=1e-12)
    np.testing.assert_allclose(arm.joint_hi_deg * DEG, arm.joint_hi, rtol=1e-15)
    assert arm.joint_init_deg[arm.joint_index("r_elbow_flex")] == pytest.approx(90.0, abs=1e-12)
    assert arm.joint_range["r_elbow_flex"][1] == pytest.approx(130.0 * DEG, abs=1e-15)


def test_bad_geometry_input(arm):
    with sinew.Data(arm) as d:
        with pytest.raises(KeyError, match="no body 'hand'"):
            d.body_pos("hand")
        with pytest.raises(IndexError, match="body index 3 is out of range"):
            d.point(3, HAND)
        with pytest.raises(ValueError, match="3 values"):
            d.point(2, (0.0, 1.0))
    with pytest.raises(ValueError, match="must be finite"):
        arm.moment_arms([0.0, float("nan")])


def test_sites(root, arm):
    """The limb file's named points: the arm's hand is the forearm point HAND."""
    assert arm.site_names == ["hand"] and arm.nsite == 1
    body, local = arm.site_frame("hand")
    assert body == "r_ulna_radius_hand"
    np.testing.assert_array_equal(local, HAND)
    with sinew.Data(arm) as d:
        for sh, el in POSES:
            q = np.array([sh, el]) * DEG
            d.set_kinematics(q, [0.4, 0.9])
            pos, vel = d.site("hand")
            np.testing.assert_allclose(pos, _by_hand(q)[1], rtol=0, atol=1e-12)
            p2, v2 = d.point(body, local)
            np.testing.assert_array_equal(pos, p2)
            np.testing.assert_array_equal(vel, v2)
            np.testing.assert_array_equal(d.site_pos(0), pos)
            np.testing.assert_array_equal(d.site_vel("hand"), vel)
            np.testing.assert_array_equal(arm.site_jacobian(q, "hand"), arm.point_jacobian(q, body, local))
            np.testing.assert_allclose(arm.site_jacobian(q, "hand") @ [0.4, 0.9], vel, rtol=0, atol=1e-12)
        with pytest.raises(KeyError, match="no site 'paw'"):
            d.site("paw")
        with pytest.raises(IndexError, match="site index 1 is out of range"):
            d.site(1)
    cat = sinew.load(str(root / "limbs" / "cat_hindlimb.xml"))
    assert "paw" in cat.site_names
    with sinew.Data(cat) as d:
        assert np.all(np.isfinite(d.site_pos("paw")))


def test_fibres_and_units_from_the_library(arm):
    """Fibre fractions as the limb file gives them; units are the library's own table."""
    assert arm.fibres("BRA") == {"slow": 0.5, "fast": 0.5}
    assert arm.fibres(0) == {"slow": 0.35, "fast": 0.65}  # TRIlong
    assert sinew.UNITS["force"] == "N" and sinew.UNITS["joint_torque"] == "N m" and sinew.UNITS["q"] == "rad"
    assert set(sinew.UNITS) == set(sinew.OUTPUTS) | set(sinew.INPUTS)


def test_clamped_excitations_are_counted(arm):
    """An excitation written outside [0, 1] is clamped, and the clamp is counted."""
    with sinew.Data(arm) as d, sinew.Data(arm) as e:
        d.excitation[3] = 1.5
        e.excitation[3] = 1.0
        d.step(10)
        e.step(10)
        assert d.clamped_steps == 10 and e.clamped_steps == 0
        np.testing.assert_array_equal(d.force, e.force)   # the clamp: 1.5 acts as 1
        d.excitation[3] = 0.5
        d.step(5)
        assert d.clamped_steps == 10
        d.reset()
        assert d.clamped_steps == 0
