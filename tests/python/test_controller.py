"""The locomotor controller from Python (issue 21): Data.load_controller and its phase views,
run(controller=PATH) recording the phase, run_cli writing controller.csv, sinew.read reading
it, and the phase in the state."""
import numpy as np
import pytest

import sinew

TICK = """<controller initial="a">
  <phase name="a">
    <drive muscles="BIClong" level="0.4"/>
    <transition to="b"><time above="0.0195"/></transition>
  </phase>
  <phase name="b">
    <transition to="a"><time above="0.0095"/></transition>
  </phase>
</controller>
"""


@pytest.fixture
def tick(tmp_path):
    p = tmp_path / "tick.xml"
    p.write_text(TICK)
    return p


def test_phase_views_follow_the_rules(root, tick):
    m = sinew.load(root / "limbs/planar_arm.xml")
    with sinew.Data(m) as d:
        assert d.phase is None and d.phase_names == [] and np.isnan(d.phase_time)
        d.load_controller(tick)
        assert d.phase_names == ["a", "b"]
        seen = []
        for _ in range(60):
            seen.append((d.phase, round(d.phase_time, 9)))
            d.step(1)
        # a for 20 ms, b for 10, then a again
        assert [s[0] for s in seen] == ["a"] * 20 + ["b"] * 10 + ["a"] * 20 + ["b"] * 10
        assert seen[25] == ("b", 0.005)
        ib = m.muscle_index("BIClong")
        assert d.excitation_used[ib] == 0.0  # b does not drive it: 0
        d.step(5)
        assert d.excitation_used[ib] == 0.4
        state = d.get_state()
        d.step(7)
        before = (d.phase, d.phase_time)
        d.set_state(state)
        d.step(7)
        assert (d.phase, d.phase_time) == before
        d.load_controller(None)
        assert d.phase is None


def test_run_records_phase(root, tick):
    r = sinew.run(root / "limbs/planar_arm.xml", 0.1, controller=tick, record=("q", "phase", "phase_time"))
    assert r["phase"].shape == (101,)
    assert list(r["phase"][:31]) == [0.0] * 20 + [1.0] * 10 + [0.0]
    assert r["phase_time"][29] == pytest.approx(0.009, abs=1e-12)


def test_run_cli_writes_controller_csv(root, tick, tmp_path):
    out = tmp_path / "run"
    sinew.run_cli(root / "limbs/planar_arm.xml", out_dir=out, duration=0.1, controller=tick, sto=False)
    t = sinew.read(out, pandas=False)["controller"]
    assert sorted(t) == ["phase", "phase_time", "t"]
    assert list(t["phase"][:31]) == [0.0] * 20 + [1.0] * 10 + [0.0]
    out5 = tmp_path / "h5"
    sinew.run_cli(root / "limbs/planar_arm.xml", out_dir=out5, duration=0.1, controller=tick, format="h5")
    h = sinew.read(out5, pandas=False)["controller"]
    assert np.array_equal(h["phase"], t["phase"]) and np.array_equal(h["phase_time"], t["phase_time"])
    h5py = pytest.importorskip("h5py")
    with h5py.File(out5 / "run.h5", "r") as f:
        names = f.attrs["controller_phases"]
        assert (names.decode() if isinstance(names, bytes) else str(names)) == "a,b"
    # --outputs picks the controller's columns by field, as any other
    few = tmp_path / "few"
    sinew.run_cli(root / "limbs/planar_arm.xml", out_dir=few, duration=0.05, controller=tick, sto=False,
                  outputs="phase,r_elbow_flex.q")
    got = sinew.read(few, pandas=False)
    assert sorted(got["controller"]) == ["phase", "t"] and sorted(got["kinematics"]) == ["r_elbow_flex.q", "t"]


def test_bad_controller_is_a_load_error(root, tmp_path):
    p = tmp_path / "bad.xml"
    p.write_text("<controller>\n<phase name=\"a\">\n<drive muscles=\"nope\" level=\"0\"/>\n</phase>\n</controller>\n")
    with sinew.Data(sinew.load(root / "limbs/planar_arm.xml")) as d:
        with pytest.raises(sinew.LoadError, match=r"bad.xml:3: .*no muscle 'nope'"):
            d.load_controller(p)
