"""The reflex experiment computed in Python (no built-in reflexes or tables): helpers shared
by the tests and bench_closed_loop.py.

Every step k (from t_k = k dt): excitation = clamp(base + sum over reflexes of
gain * max(0, a_from(t_{k-d}) - threshold), 0, 1) for the targets (base for the others),
with d = max(1, lround(delay / dt)) and a_from(t_j) the afferent after j steps
(a_from(t_0) for j < 0); joint torque = the pulse table at t_k (linear, 0 outside its span).
This is sinew_load_reflexes' and sinew_load_perturbation's contract (sinew.h).
"""
import math
import xml.etree.ElementTree as ET

import numpy as np

AFFERENTS = ("ia", "ii", "ib")


def lround(x):
    """C's lround: halves away from zero."""
    return int(math.floor(x + 0.5)) if x >= 0 else -int(math.floor(-x + 0.5))


def read_reflexes(path, model, dt):
    """[(from index, afferent, to index, gain, delay in steps, threshold)] in file order."""
    out = []
    for e in ET.parse(str(path)).getroot().iter("reflex"):
        d = max(1, lround(float(e.get("delay")) / dt))
        out.append((model.muscle_index(e.get("from")), e.get("afferent"), model.muscle_index(e.get("to")),
                    float(e.get("gain")), d, float(e.get("threshold"))))
    return out


def read_csv(path):
    """(column names, rows of floats); '#' lines are comments."""
    names, rows = None, []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            if names is None:
                names = s.split(",")
            else:
                rows.append([float(x) for x in s.split(",")])
    return names, np.array(rows)


class Pulse:
    """A perturbation table (t, <joint>.torque): value(t) per joint, as the C side
    interpolates it (0 outside the table's span)."""

    def __init__(self, path, model):
        names, rows = read_csv(path)
        self.t = [float(x) for x in rows[:, 0]]
        self.cols = [(model.joint_index(n[:-len(".torque")]), [float(x) for x in rows[:, c]])
                     for c, n in enumerate(names) if c > 0]
        self.njoint = model.njoint

    def at(self, tt, out):
        for j in range(self.njoint):
            out[j] = 0.0
        t = self.t
        if tt < t[0] or tt > t[-1]:
            return out
        r = 0
        while r + 1 < len(t) and t[r + 1] <= tt:
            r += 1
        for j, v in self.cols:
            if r + 1 >= len(t) or tt < t[r]:
                out[j] = v[r]
            else:
                slope = (v[r + 1] - v[r]) / (t[r + 1] - t[r])
                out[j] = v[r] + slope * (tt - t[r])
        return out


def excitation_at(k, hist, reflexes, base, nmuscle):
    """The excitation for the step from t_k; hist[j] holds the afferents after j steps."""
    e = [base] * nmuscle
    for f, aff, to, gain, d, thr in reflexes:
        j = max(0, k - d)
        a = hist[j][aff][f] - thr
        if a > 0.0:
            e[to] += gain * a
    return [0.0 if x < 0.0 else 1.0 if x > 1.0 else x for x in e]


def python_reflex_run(sinew, model, duration, reflexes, pulse=None, init=None, base=0.05,
                      record=("q", "qd", "lmt", "lce", "force", "ia")):
    """Step the reflex experiment from Python. Returns a dict of arrays over the n + 1
    instants t_0..t_n: t, the recorded outputs, 'excitation' (what step k used; row n: what
    a next step would use, as muscles.csv writes it) and 'torque'."""
    with sinew.Data(model, init=init) as d:
        dt = d.dt
        n = lround(duration / dt)
        nm, nj = model.nmuscle, model.njoint
        out = {"t": np.empty(n + 1), "excitation": np.empty((n + 1, nm)), "torque": np.zeros((n + 1, nj))}
        for name in record:
            out[name] = np.empty((n + 1, getattr(d, name).shape[0]))
        hist = []
        torque = [0.0] * nj
        for k in range(n + 1):
            hist.append({a: np.array(getattr(d, a)) for a in AFFERENTS})
            e = excitation_at(k, hist, reflexes, base, nm)
            out["t"][k] = d.time
            for name in record:
                out[name][k] = getattr(d, name)
            out["excitation"][k] = e
            if pulse is not None:
                pulse.at(float(k) * dt, torque)
            out["torque"][k] = torque
            if k == n:
                break
            d.excitation = e
            d.joint_torque = torque
            d.step()
        return out
