"""4. Snapshots, independent data on one model, reset."""
import numpy as np

import sinew

REC = ("q", "qd", "force", "ia", "lce")


def _steps(d, n, exc=0.05):
    """n steps at a constant excitation, recording REC after each."""
    out = {k: np.empty((n, getattr(d, k).shape[0])) for k in REC}
    d.excitation[:] = exc
    for k in range(n):
        d.step()
        for name in REC:
            out[name][k] = getattr(d, name)
    return out


def _equal(a, b):
    return all(np.array_equal(a[k], b[k]) for k in REC)


def test_get_set_state_bit_for_bit(arm):
    with sinew.Data(arm, init={"r_elbow_flex": 90}) as d:
        _steps(d, 500)
        s = d.get_state()
        assert isinstance(s, np.ndarray) and s.dtype == np.uint8
        t0 = d.time
        first = _steps(d, 500)
        d.set_state(s)
        assert d.time == t0
        again = _steps(d, 500)
        assert _equal(first, again)


def test_state_with_reflexes_and_pulse(root, arm):
    """The delay lines and inputs are in the state: the continuation through the pulse
    (tables reloaded are not part of it but stay loaded) repeats bit for bit."""
    with sinew.Data(arm, init={"r_elbow_flex": 90}) as d:
        d.load_excitation(str(root / "limbs" / "planar_arm_tonic.csv"))
        d.load_reflexes(str(root / "limbs" / "planar_arm_reflex.xml"))
        d.load_perturbation(str(root / "limbs" / "planar_arm_perturb.csv"))
        assert d.reflex_min_delay == 25
        d.step(480)
        s = d.get_state()
        a = _steps_tables(d, 200)
        d.set_state(s)
        b = _steps_tables(d, 200)
        assert _equal(a, b)
        # restored into another data of the same model, with the same tables loaded
        with sinew.Data(arm) as e:
            e.load_excitation(str(root / "limbs" / "planar_arm_tonic.csv"))
            e.load_reflexes(str(root / "limbs" / "planar_arm_reflex.xml"))
            e.load_perturbation(str(root / "limbs" / "planar_arm_perturb.csv"))
            e.set_state(s)
            c = _steps_tables(e, 200)
            assert _equal(a, c)


def _steps_tables(d, n):
    out = {k: np.empty((n, getattr(d, k).shape[0])) for k in REC}
    for k in range(n):
        d.step()
        for name in REC:
            out[name][k] = getattr(d, name)
    return out


def test_state_of_another_model_is_refused(root, arm):
    cat = sinew.load(str(root / "limbs" / "cat_hindlimb.xml"))
    with sinew.Data(arm) as d, sinew.Data(cat) as e:
        s = e.get_state()
        try:
            d.set_state(s)
        except sinew.Error as err:
            assert "model" in str(err) or "state" in str(err)
        else:
            raise AssertionError("a state of another model was accepted")
        try:
            d.set_state(np.zeros(10, np.uint8))
        except sinew.Error:
            pass
        else:
            raise AssertionError("garbage was accepted as a state")


def test_two_data_alternately_equal_their_solo_runs(arm):
    inits = ({"r_elbow_flex": 90}, {"r_elbow_flex": 30, "r_shoulder_elev": 20})
    excs = (0.05, 0.2)
    solo = []
    for init, exc in zip(inits, excs):
        with sinew.Data(arm, init=init) as d:
            solo.append(_steps(d, 600, exc))
    a, b = sinew.Data(arm, init=inits[0]), sinew.Data(arm, init=inits[1])
    ra = {k: np.empty((600, getattr(a, k).shape[0])) for k in REC}
    rb = {k: np.empty((600, getattr(b, k).shape[0])) for k in REC}
    a.excitation[:] = excs[0]
    b.excitation[:] = excs[1]
    for k in range(600):
        a.step()
        b.step()
        for name in REC:
            ra[name][k] = getattr(a, name)
            rb[name][k] = getattr(b, name)
    assert _equal(ra, solo[0]) and _equal(rb, solo[1])
    a.close()
    b.close()


def test_reset_equals_fresh_data(arm):
    init = {"r_elbow_flex": 70}
    with sinew.Data(arm, init=init) as fresh:
        ref = _steps(fresh, 400, 0.1)
    with sinew.Data(arm) as d:
        _steps(d, 300, 0.3)
        d.joint_torque[:] = 0.5
        d.reset(init=init)
        assert d.time == 0.0
        assert np.all(d.excitation == 0.0) and np.all(d.joint_torque == 0.0)
        assert _equal(_steps(d, 400, 0.1), ref)
