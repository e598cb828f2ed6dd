"""The package reads the inputs, outputs and recorder flags from the library's own tables
(sinew.h's SINEW_INPUT_TABLE, SINEW_OUTPUT_TABLE, SINEW_RECORD_TABLE) at import: the names,
units, shapes and constants are the ones the package mirrored by hand before, and every Data
property exists with the right length and mutability."""
import numpy as np
import pytest

import sinew
from sinew import _lib as L

# what _lib.py spelled out before it read the tables
OLD_INPUTS = ("excitation", "excitation_rate", "gamma_dynamic", "gamma_static", "joint_torque")
OLD_OUTPUTS = ("q", "qd", "lmt", "vmt", "lce", "vce", "ace", "force", "activation", "u_eff",
               "ia", "ii", "ib", "power", "energy", "excitation_used",
               "contact_force", "contact_depth", "contact_on", "grf", "cop")
OLD_UNITS = {"q": "rad", "qd": "rad/s", "lmt": "m", "vmt": "m/s", "lce": "m", "vce": "m/s", "ace": "m/s^2",
             "force": "N", "activation": "1", "u_eff": "1", "ia": "pps", "ii": "pps", "ib": "pps", "power": "W",
             "energy": "J", "excitation_used": "1", "contact_force": "N", "contact_depth": "m", "contact_on": "1",
             "grf": "N", "cop": "m", "excitation": "1", "excitation_rate": "1/s", "gamma_dynamic": "pps",
             "gamma_static": "pps", "joint_torque": "N m"}
OLD_RECORD = {"KINEMATICS": 1, "MUSCLES": 2, "AFFERENTS": 4, "STO": 8, "H5": 16, "COMPRESS": 32, "CONTACTS": 64}


def test_tables_match_the_old_mirrors():
    assert L.INPUTS == OLD_INPUTS
    assert L.OUTPUTS == OLD_OUTPUTS
    assert sinew.INPUTS == OLD_INPUTS and sinew.OUTPUTS == OLD_OUTPUTS
    assert L.INPUT_PER_JOINT == {"joint_torque"}
    assert L.OUTPUT_PER_JOINT == {"q", "qd"}
    assert L.OUTPUT_PER_CONTACT == {"contact_force": 3, "contact_depth": 1, "contact_on": 1}
    assert L.OUTPUT_PER_BODY == {"grf": 3, "cop": 3}
    assert L.UNITS == OLD_UNITS
    assert sinew.UNITS == OLD_UNITS
    for name, flag in OLD_RECORD.items():
        assert getattr(L, "RECORD_" + name) == flag
        assert getattr(sinew, name) == flag
    assert L.RECORD_CONTROLLER == 128
    # the lookups and the tables agree, row by row
    for i, row in enumerate(L.OUTPUT_TABLE):
        assert L.sinew_output_name(i).decode() == row[0]
        assert L.sinew_output_unit(i).decode() == row[2]
        assert row[5]  # a line of doc
    for i, row in enumerate(L.INPUT_TABLE):
        assert L.sinew_input_name(i).decode() == row[0]
        assert L.sinew_input_unit(i).decode() == row[2]


def test_data_properties_from_the_tables(root):
    m = sinew.load(str(root / "limbs" / "cat_hindlimb_ground.xml"))
    d = sinew.Data(m)
    nj, nm, nc, nb = m.njoint, m.nmuscle, m.ncontact, m.nbody
    assert nc > 0
    for name in OLD_OUTPUTS:
        prop = getattr(sinew.Data, name)
        assert isinstance(prop, property) and prop.fset is None
        assert f"[{OLD_UNITS[name]}]" in prop.__doc__
        v = getattr(d, name)
        n = (nj if name in ("q", "qd") else 3 * nc if name == "contact_force"
             else nc if name.startswith("contact_") else 3 * nb if name in ("grf", "cop") else nm)
        assert np.size(v) == n, name
        with pytest.raises(ValueError):
            np.asarray(v).flat[0] = 1.0  # read-only views
    for name in OLD_INPUTS:
        prop = getattr(sinew.Data, name)
        assert prop.fset is not None
        assert np.size(getattr(d, name)) == (nj if name == "joint_torque" else nm)
    d.excitation = 0.25
    assert np.all(d.excitation == 0.25)
    d.close()
