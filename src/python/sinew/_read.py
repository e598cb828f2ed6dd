"""sinew.read: the tables of a ``sinew run`` folder, from its CSV files or its run.h5."""

import csv
import os
import warnings

import numpy as np

GROUPS = ("kinematics", "muscles", "afferents", "contacts", "controller")


def _csv_table(path):
    with open(path, newline="") as f:
        names = next(csv.reader(f))
        # NumPy's C parser reads the shortest round-trip text back to the very double written
        # (as float() does), 2.3x faster than float() in a Python loop (the cat's 2 s, 16 MB)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # a table of no rows: a header alone
            values = np.loadtxt(f, delimiter=",", dtype=np.float64, ndmin=2)
    values = values.reshape(-1, len(names))
    return {n: values[:, k].copy() for k, n in enumerate(names)}


def _h5_tables(path):
    try:
        import h5py
    except ImportError as e:  # the CSV path needs nothing beyond NumPy
        raise ImportError(f"reading {path} needs h5py (apt-get install python3-h5py)") from e
    out = {}
    with h5py.File(path, "r") as f:
        for g in GROUPS:
            if g in f:
                # the group lists its columns in creation order: the CSV files' order
                out[g] = {n: f[g][n][()] for n in f[g]}
    return out


def read(dir, pandas=None):
    """The tables of a ``sinew run`` folder: {"kinematics": {column: array}, "muscles": ...,
    "afferents": ..., "contacts": ... for a limb on the ground, "controller": ... for a run with a
    locomotor controller (t, phase, phase_time)} (the tables the folder holds; every group has "t"), read from
    ``dir/run.h5`` when it is there (``--format h5``), else from the CSV files.

    With ``pandas=True`` (or None and pandas importable) each group is a pandas DataFrame
    instead, its columns those arrays. ``pandas=False`` always gives the dicts.
    """
    dir = os.fspath(dir)
    h5 = os.path.join(dir, "run.h5")
    if os.path.exists(h5):
        out = _h5_tables(h5)
    else:
        out = {g: _csv_table(os.path.join(dir, g + ".csv")) for g in GROUPS
               if os.path.exists(os.path.join(dir, g + ".csv"))}
    if not out:
        raise FileNotFoundError(f"{dir}: no run.h5 and no kinematics/muscles/afferents.csv")
    if pandas is None or pandas:
        try:
            import pandas as pd
        except ImportError:
            if pandas:
                raise
            return out
        return {g: pd.DataFrame(cols) for g, cols in out.items()}
    return out
