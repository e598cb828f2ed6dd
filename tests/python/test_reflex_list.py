"""Reflexes built in Python (Data.set_reflexes) run as the same loops loaded from a file,
and the model's reflex overrides apply to them."""
import numpy as np
import pytest

import sinew

INIT = {"r_elbow_flex": 90, "r_shoulder_elev": 0}
# limbs/planar_arm_reflex.xml as a list
LOOPS = [{"from": m, "afferent": "ia", "to": m, "gain": 0.004, "delay": 0.025, "threshold": 60}
         for m in ("BIClong", "BICshort", "BRA")]


def _run(model, root, setup, n=600):
    """A held elbow, the perturbation of the README's experiment, n steps: q and excitation_used."""
    with sinew.Data(model, init=INIT) as d:
        setup(d)
        d.load_perturbation(str(root / "limbs" / "planar_arm_perturb.csv"))
        d.load_fusimotor(str(root / "limbs" / "planar_arm_fusimotor.csv"))
        d.hold(cocontraction=0.05)
        q, u = np.empty((n, model.njoint)), np.empty((n, model.nmuscle))
        for k in range(n):
            d.step()
            q[k], u[k] = d.q, d.excitation_used
        return q, u


def test_list_equals_the_file(root, arm):
    path = str(root / "limbs" / "planar_arm_reflex.xml")
    qf, uf = _run(arm, root, lambda d: d.load_reflexes(path))
    ql, ul = _run(arm, root, lambda d: d.set_reflexes(LOOPS))
    np.testing.assert_array_equal(ql, qf)
    np.testing.assert_array_equal(ul, uf)
    # as tuples, threshold given or not (0)
    qt, _ = _run(arm, root, lambda d: d.set_reflexes([(x["from"], "ia", x["to"], 0.004, 0.025, 60) for x in LOOPS]))
    np.testing.assert_array_equal(qt, qf)
    with sinew.Data(arm) as d:
        d.set_reflexes([("BIClong", "ia", "BIClong", 0.004, 0.025)])
        assert d.reflex_min_delay == 25
        d.set_reflexes([])
        assert d.reflex_min_delay == 0
    # the reflexes act: without them the excitations stay at the hold's
    qn, un = _run(arm, root, lambda d: None)
    assert np.max(np.abs(un - uf)) > 1e-3


def test_overrides_apply_to_the_list(root, arm):
    key = "reflex.BIClong.ia.BIClong.gain"
    m6 = sinew.load(str(root / "limbs" / "planar_arm.xml"), overrides={key: 0.006})
    edited = [dict(x, gain=0.006) if x["from"] == "BIClong" else x for x in LOOPS]
    qo, uo = _run(m6, root, lambda d: d.set_reflexes(LOOPS))
    qe, ue = _run(arm, root, lambda d: d.set_reflexes(edited))
    np.testing.assert_array_equal(qo, qe)
    np.testing.assert_array_equal(uo, ue)


def test_bad_loops_are_named(arm):
    with sinew.Data(arm) as d:
        with pytest.raises(sinew.LoadError, match="reflex 1: .* has no muscle 'biceps'"):
            d.set_reflexes([LOOPS[0], dict(LOOPS[1], to="biceps")])
        assert d.reflex_min_delay == 0  # no loops then
        with pytest.raises(sinew.LoadError, match="afferent 'xx' is not ia, ii or ib"):
            d.set_reflexes([dict(LOOPS[0], afferent="xx")])
        with pytest.raises(sinew.LoadError, match="gain"):
            d.set_reflexes([dict(LOOPS[0], gain=2.0)])
        with pytest.raises(ValueError, match="unknown key"):
            d.set_reflexes([dict(LOOPS[0], weight=1)])
        with pytest.raises(ValueError, match="missing delay"):
            d.set_reflexes([{"from": "BRA", "afferent": "ia", "to": "BRA", "gain": 0.1}])
        with pytest.raises(TypeError):
            d.set_reflexes([("BRA", "ia", "BRA", "x", 0.02)])
