"""The cat hindlimb on the ground (issue 20): the README's standing run and its figures, the
same run without the Ib loop, the treadmill, contacts.csv, and the Python views."""
import subprocess

import numpy as np
import pytest

import sinew

BW = 3 * 9.8066  # the 3 kg cat's weight [N]
ANKLE_EXTENSORS = ("sol", "mg", "lg", "plan")


def _csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, deletechars="")


def _stand(sinew_bin, root, out, extra=()):
    cmd = [str(sinew_bin), "run", "limbs/cat_hindlimb_ground.xml", "--excitation", "limbs/cat_stand.csv",
           "--reflex", "limbs/cat_stand_reflex.xml", "--duration", "10", "--out", str(out), *extra]
    r = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    k, c, a = (_csv(out / f) for f in ("kinematics.csv", "contacts.csv", "afferents.csv"))
    late = k["t"] > 1.0
    y = k["pelvis_y.q"][late]
    fy = (c["foot.grf_y"] + c["digits.grf_y"])[late]
    return dict(k=k, c=c, a=a, late=late, y=y, fy=fy,
                y_span=y.max() - y.min(), y_dev=np.abs(y - y.mean()).max(), y_mean=y.mean())


def test_the_cat_stands(sinew_bin, root, tmp_path):
    s = _stand(sinew_bin, root, tmp_path / "stand")
    k, c, a, late = s["k"], s["c"], s["a"], s["late"]
    assert len(k["t"]) == 10001 and np.array_equal(k["t"], c["t"]) and np.array_equal(k["t"], a["t"])
    print(f"standing: pelvis y {1e3 * s['y'].min():.2f}..{1e3 * s['y'].max():.2f} mm after 1 s, "
          f"paw {s['fy'].min() / BW:.3f}..{s['fy'].max() / BW:.3f} BW")
    # after the first second the pelvis height stays within +-5 mm
    assert s["y_dev"] < 5e-3
    # no joint sits on its stop
    m = sinew.load(str(root / "limbs/cat_hindlimb_ground.xml"))
    for j, name in enumerate(m.joint_names):
        q = k[f"{name}.q"][late]
        margin = min(q.min() - m.joint_lo[j], m.joint_hi[j] - q.max())
        assert margin > (0.01 if m.joint_names[j].startswith("pelvis") else np.radians(5)), (name, margin)
    # the paw's vertical reaction between 0.1 and 0.6 of the cat's weight
    assert s["fy"].min() > 0.1 * BW and s["fy"].max() < 0.6 * BW
    # the digits and the MTP pad stay on the ground
    assert c["mtp_pad.on"][late].min() == 1 and c["toe_pad.on"][late].min() == 1
    # the ankle extensors' tendon organs read above 0
    for n in ANKLE_EXTENSORS:
        assert a[f"{n}.ib"][late].min() > 0, n
    # contacts.csv: per contact fx fy depth on, per body grf and centre of pressure
    assert list(c.dtype.names) == ["t", "mtp_pad.fx", "mtp_pad.fy", "mtp_pad.depth", "mtp_pad.on", "toe_pad.fx",
                                   "toe_pad.fy", "toe_pad.depth", "toe_pad.on", "foot.grf_x", "foot.grf_y",
                                   "foot.cop_x", "digits.grf_x", "digits.grf_y", "digits.cop_x"]
    assert np.array_equal(c["foot.grf_y"], c["mtp_pad.fy"]) and np.array_equal(c["digits.grf_y"], c["toe_pad.fy"])
    # a pad's force is its spring's: k depth at rest (2.5 kN/m, damping aside), within 10 %
    ratio = c["mtp_pad.fy"][-1] / (2500 * c["mtp_pad.depth"][-1])
    assert 0.9 < ratio < 1.1


def test_without_the_ankle_loops_the_stance_sinks(sinew_bin, root, tmp_path):
    """The same run with every Ib loop's gain 0, then also the ankle extensors' Ia loops
    (reflex overrides): the figures differ."""
    off = []
    for to in ANKLE_EXTENSORS:
        for fr in ANKLE_EXTENSORS:
            off += ["--set-param", f"reflex.{fr}.ib.{to}.gain=0"]
    ia_off = [a for n in ANKLE_EXTENSORS for a in ("--set-param", f"reflex.{n}.ia.{n}.gain=0")]
    on = _stand(sinew_bin, root, tmp_path / "on")
    no = _stand(sinew_bin, root, tmp_path / "off", off)
    none = _stand(sinew_bin, root, tmp_path / "none", off + ia_off)
    ankle = {k: np.degrees(s["k"]["ankle_extension.q"][-1]) for k, s in (("on", on), ("no", no), ("none", none))}
    print(f"Ib on: pelvis mean {1e3 * on['y_mean']:.2f} mm, span {1e3 * on['y_span']:.2f} mm, ankle {ankle['on']:.1f} deg; "
          f"Ib off: mean {1e3 * no['y_mean']:.2f} mm, span {1e3 * no['y_span']:.2f} mm, ankle {ankle['no']:.1f} deg; "
          f"Ib and ankle Ia off: mean {1e3 * none['y_mean']:.2f} mm, ankle {ankle['none']:.1f} deg")
    # without the positive force feedback the ankle extensors lack 0.038 of excitation: the
    # ankle's stretch reflex takes most of it up, on a more flexed ankle, and the limb stands
    assert no["y_dev"] < 5e-3
    assert ankle["no"] < ankle["on"] - 0.5
    # without both, nothing holds the ankle extensors on their descending limb: the limb sinks
    assert none["y_mean"] < on["y_mean"] - 10e-3
    assert ankle["none"] < ankle["on"] - 30


def test_treadmill_drags_the_paw_back(root):
    """On a belt at 0.5 m/s, muscles off, the loaded toe pad moves back at the belt's speed."""
    m = sinew.load(str(root / "limbs/cat_hindlimb_ground.xml"), {"ground.belt": 0.5})
    d = sinew.Data(m, muscles_off=True)
    toe = m.contact_names.index("toe_pad")
    digits = m.body_index("digits")
    vx, loaded = [], []
    for _ in range(400):
        d.step(1)
        # the pad's material point now at the ground: 4 mm below its centre (20 mm along the digits)
        local = np.array([0.020, 0.0, 0.0]) + np.asarray(d.body_rot(digits)).T @ np.array([0.0, -0.004, 0.0])
        jac = m.point_jacobian(d.q, digits, local)
        vx.append(jac[0] @ d.qd)
        loaded.append(d.contact_on[toe] == 1 and d.contact_force[toe, 1] > 0.1)
    vx, loaded = np.array(vx), np.array(loaded)
    assert loaded.sum() > 150
    window = loaded & (np.arange(400) > 100)  # once the pad has taken the belt's speed
    print(f"toe pad on the belt: vx {vx[window].mean():.4f} m/s (min {vx[window].min():.4f}, max {vx[window].max():.4f})")
    assert abs(vx[window].mean() + 0.5) < 0.005
    assert d.contact_force.shape == (2, 3) and not d.contact_force.flags.writeable


def test_contact_views_and_determinism(sinew_bin, root, tmp_path):
    m = sinew.load(str(root / "limbs/cat_hindlimb_ground.xml"))
    assert m.contact_names == ["mtp_pad", "toe_pad"]
    assert m.joint_names[:2] == ["pelvis_x", "pelvis_y"] and "mtp_extension" in m.joint_names
    d = sinew.Data(m)
    d.step(300)
    assert d.contact_on.shape == (2,) and d.grf.shape == (m.nbody, 3) and d.cop.shape == (m.nbody, 3)
    assert d.contact_on[1] == 1 and d.contact_force[1, 1] > 0
    with pytest.raises(ValueError):
        d.contact_force[0, 0] = 1.0
    # the same run twice: byte-identical contacts.csv
    outs = []
    for k in range(2):
        out = tmp_path / f"r{k}"
        r = subprocess.run([str(sinew_bin), "run", "limbs/cat_hindlimb_ground.xml", "--duration", "0.5",
                            "--out", str(out)], cwd=root, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        outs.append((out / "contacts.csv").read_bytes())
    assert outs[0] == outs[1]


def test_contacts_in_both_formats(sinew_bin, root, tmp_path):
    """contacts.csv and run.h5's contacts group hold the same doubles; sinew.read finds both."""
    for fmt in ("csv", "h5"):
        r = subprocess.run([str(sinew_bin), "run", "limbs/cat_hindlimb_ground.xml", "--duration", "0.3",
                            "--format", fmt, "--out", str(tmp_path / fmt)], cwd=root, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    a, b = sinew.read(tmp_path / "csv"), sinew.read(tmp_path / "h5")
    assert set(a) == set(b) == {"kinematics", "muscles", "afferents", "contacts"}
    for k in a["contacts"]:
        assert np.array_equal(a["contacts"][k], b["contacts"][k]), k
    assert a["contacts"]["toe_pad.on"].max() == 1


def test_a_state_names_the_ground(root):
    """The ground's parameters are part of the model's identity: a state of the cat on a still
    ground does not restore into the same cat on a moving belt."""
    a = sinew.Data(sinew.load(str(root / "limbs/cat_hindlimb_ground.xml")))
    a.step(10)
    b = sinew.Data(sinew.load(str(root / "limbs/cat_hindlimb_ground.xml"), {"ground.belt": 0.5}))
    with pytest.raises(sinew.Error, match="another model"):
        b.set_state(a.get_state())
    c = sinew.Data(sinew.load(str(root / "limbs/cat_hindlimb_ground.xml")))
    c.set_state(a.get_state())
    a.step(50)
    c.step(50)
    assert np.array_equal(a.q, c.q) and np.array_equal(a.contact_force, c.contact_force)
