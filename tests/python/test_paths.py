"""The muscle core's paths (scalar step, SIMD lanes) from Python: listed, chosen per data,
and every available one giving the same bits on the arm and the cat, afferents included."""
import numpy as np
import pytest

import sinew

REC = ("q", "qd", "lmt", "lce", "vce", "ace", "force", "activation", "ia", "ii", "ib", "energy")


def _run(model, path, n, init=None):
    with sinew.Data(model, init=init) as d:
        d.path = path
        assert d.path == path
        out = {k: [] for k in REC}
        nm = d.excitation.shape[0]
        for k in range(n):
            d.excitation[:] = 0.5 - 0.5 * np.cos(2 * np.pi * (k * 1e-3 + np.arange(nm) / nm))
            d.step()
            for name in REC:
                out[name].append(getattr(d, name).copy())
        return {k: np.array(v) for k, v in out.items()}


def test_paths_are_listed_with_the_scalar_step_first():
    p = sinew.paths()
    assert p[0] == ("scalar", True)
    assert len({name for name, _ in p}) == len(p)


@pytest.mark.parametrize("limb", ["planar_arm", "cat_hindlimb"])
def test_every_available_path_gives_the_scalar_bits(limb, root):
    model = sinew.load(str(root / "limbs" / f"{limb}.xml"))
    ref = _run(model, "scalar", 1500)
    assert np.all(np.isfinite(ref["force"])) and ref["force"].max() > 1.0  # the muscles work
    for name, available in sinew.paths():
        if not available or name == "scalar":
            continue
        got = _run(model, name, 1500)
        for k in REC:
            assert got[k].tobytes() == ref[k].tobytes(), f"{limb}: {k} differs on path {name}"


def test_unknown_or_unavailable_path_is_refused(arm):
    with sinew.Data(arm) as d:
        before = d.path
        with pytest.raises(sinew.Error, match="unknown muscle-core path"):
            d.path = "no-such-path"
        for name, available in sinew.paths():
            if not available:
                with pytest.raises(sinew.Error, match="not available"):
                    d.path = name
        assert d.path == before
