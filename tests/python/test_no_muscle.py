"""Issue 18, High 1: a limb of one body on one hinge and no muscle runs its passive mechanics
from Python (sinew.Data on it used to end the interpreter: a segfault in sinew_data_new)."""
import numpy as np

import sinew


def test_no_muscle_limb_swings(root):
    m = sinew.load(str(root / "tests" / "data" / "one_hinge_no_muscle.xml"))
    with sinew.Data(m) as d:
        assert d.q.shape == (1,)
        assert np.isclose(d.q[0], np.radians(30))
        d.step(300)
        assert d.q[0] < np.radians(10)  # it fell under gravity
        assert d.force.shape == (0,)
