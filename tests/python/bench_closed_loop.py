#!/usr/bin/env python3
"""Benchmark (not a pytest module): the planar arm's Ia stretch reflex closed in Python.

Every 1 ms step the loop reads data.ia and writes data.excitation = clamp(0.05 + sum gain *
max(0, ia_from(t_{k-d}) - threshold), 0, 1) for the reflex targets (the shipped
limbs/planar_arm_reflex.xml, parsed here), with the extending torque pulse of
limbs/planar_arm_perturb.csv applied by the C table, then calls sinew_step directly
through the cached ctypes function. Prints

    python_closed_loop_sim_s_per_wall_s <value> sim-s/wall-s

(the best of --repeat runs; the others on stderr). Usage:
    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_closed_loop.py [--seconds 5] [--repeat 3]
"""
import argparse
import ctypes
import os
import pathlib
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
ROOT = pathlib.Path(os.environ.get("SINEW_ROOT", HERE.parents[1]))
if "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(ROOT / "build" / "python"))
sys.path.insert(0, str(HERE))

import sinew  # noqa: E402
from sinew import _lib  # noqa: E402
from reflex_loop import read_reflexes  # noqa: E402


def closed_loop(model, seconds, reflexes, perturb):
    d = sinew.Data(model, init={"r_elbow_flex": 90, "r_shoulder_elev": 0})
    d.load_perturbation(perturb)
    n = int(round(seconds / d.dt))
    exc = d.excitation          # writable view of C memory
    ia = d.ia                   # read-only view, updated in place by each step
    exc[:] = 0.05
    # per reflex: source, target, gain, threshold, delay, and a ring of past ia values
    rx = [(f, to, gain, thr, dl) for f, aff, to, gain, dl, thr in reflexes if aff == "ia"]
    size = max(dl for *_, dl in rx) + 1
    ia0 = ia.tolist()
    rings = [[ia0[f]] * size for f, *_ in rx]   # a(t_j) = a(t_0) for j < 0
    plan = [(f, to, gain, thr, dl, ring) for (f, to, gain, thr, dl), ring in zip(rx, rings)]
    targets = sorted({to for _, to, *_ in rx})
    step = _lib.sinew_step       # the C function, cached
    ptr, err = d.ptr, ctypes.byref(d._err)
    tolist = ia.tolist
    base = 0.05
    t0 = time.perf_counter()
    distinct = len(targets) == len(plan)   # one reflex per target: no sums to gather
    for k in range(n):
        a = tolist()
        slot = k % size
        if distinct:
            for f, to, gain, thr, dl, ring in plan:
                ring[slot] = a[f]
                x = ring[(k - dl) % size] - thr   # unwritten slots hold a(t_0)
                v = base + gain * x if x > 0.0 else base
                exc[to] = 0.0 if v < 0.0 else 1.0 if v > 1.0 else v
        else:
            e = {}
            for f, to, gain, thr, dl, ring in plan:
                ring[slot] = a[f]
                x = ring[(k - dl) % size] - thr
                v = e.get(to, base)
                if x > 0.0:
                    v += gain * x
                e[to] = v
            for to in targets:
                v = e[to]
                exc[to] = 0.0 if v < 0.0 else 1.0 if v > 1.0 else v
        if step(ptr, 1, err):
            raise sinew.SimulationError(d._err.text())
    wall = time.perf_counter() - t0
    q = d.q.copy()
    d.close()
    return n * model.dt / wall, q


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    model = sinew.load(str(ROOT / "limbs" / "planar_arm.xml"))
    reflexes = read_reflexes(ROOT / "limbs" / "planar_arm_reflex.xml", model, model.dt)
    perturb = str(ROOT / "limbs" / "planar_arm_perturb.csv")
    # the C step alone, for reference
    with sinew.Data(model) as d:
        d.excitation[:] = 0.05
        t = time.perf_counter()
        d.step(int(round(a.seconds / d.dt)))
        c_only = a.seconds / (time.perf_counter() - t)
    runs = [closed_loop(model, a.seconds, reflexes, perturb) for _ in range(a.repeat)]
    rates = [r for r, _ in runs]
    # the loop is the C reflex's contract: the built-in reflex ends at the same bits
    with sinew.Data(model, init={"r_elbow_flex": 90, "r_shoulder_elev": 0}) as d:
        d.load_perturbation(perturb)
        d.load_reflexes(str(ROOT / "limbs" / "planar_arm_reflex.xml"))
        d.excitation[:] = 0.05
        d.step(int(round(a.seconds / d.dt)))
        same = bool((d.q == runs[0][1]).all())
    print(f"final q equals the built-in reflex's: {same}", file=sys.stderr)
    print(f"runs: {', '.join(f'{r:.1f}' for r in rates)} sim-s/wall-s; C step alone {c_only:.1f}", file=sys.stderr, flush=True)
    print(f"python_closed_loop_sim_s_per_wall_s {max(rates):.1f} sim-s/wall-s")


if __name__ == "__main__":
    main()
