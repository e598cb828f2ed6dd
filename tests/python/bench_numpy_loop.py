#!/usr/bin/env python3
"""Benchmark (not a pytest module): the planar arm's Ia stretch reflex closed in Python in
plain NumPy, through the public API only: every 1 ms step it reads ``data.ia``, writes
``data.excitation`` and calls ``data.step()``.

The loop is limbs/planar_arm_reflex.xml's (each flexor's Ia onto itself: excitation =
min(1, base + gain * max(0, ia(t - delay) - threshold))) from the held elbow at 90 deg with
co-contraction 0.05 (``sinew.Data(..., hold=True)``), the perturbation table applied by C.
Its final angles equal the built-in reflex's (checked and printed on stderr). Prints

    python_numpy_loop_sim_s_per_wall_s <value> sim-s/wall-s

(the best of --repeat runs; the others and the C step alone on stderr). Usage:
    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_numpy_loop.py [--seconds 2] [--repeat 3]
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = pathlib.Path(os.environ.get("SINEW_ROOT", HERE.parents[1]))
if "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(ROOT / "build" / "python"))

import sinew  # noqa: E402

INIT = {"r_elbow_flex": 90, "r_shoulder_elev": 0}
FLEXORS = ("BIClong", "BICshort", "BRA")
GAIN, DELAY, THRESHOLD = 0.004, 0.025, 60.0  # limbs/planar_arm_reflex.xml


def numpy_loop(model, seconds):
    perturb = str(ROOT / "limbs" / "planar_arm_perturb.csv")
    with sinew.Data(model, init=INIT) as d:
        d.load_perturbation(perturb)
        d.load_fusimotor(str(ROOT / "limbs" / "planar_arm_fusimotor.csv"))
        d.hold(cocontraction=0.05)
        src = np.array([model.muscle_index(m) for m in FLEXORS])
        base = d.excitation[src].copy()            # the held excitations
        lag = max(1, int(round(DELAY / d.dt)))
        ring = np.tile(d.ia[src], (lag, 1))        # ia(t_j) = ia(t_0) for j < 0
        ia, exc = d.ia, d.excitation               # views: made once, updated in place
        x = np.empty(len(src))
        n = int(round(seconds / d.dt))
        t0 = time.perf_counter()
        for k in range(n):
            slot = k % lag
            np.subtract(ring[slot], THRESHOLD, out=x)   # ia(t_k - delay)
            ring[slot] = ia[src]                         # ia(t_k), read lag steps later
            np.maximum(x, 0.0, out=x)
            x *= GAIN
            x += base
            np.minimum(x, 1.0, out=x)
            exc[src] = x
            d.step()
        wall = time.perf_counter() - t0
        return n * d.dt / wall, d.q.copy()


def builtin(model, seconds):
    with sinew.Data(model, init=INIT) as d:
        d.load_perturbation(str(ROOT / "limbs" / "planar_arm_perturb.csv"))
        d.load_fusimotor(str(ROOT / "limbs" / "planar_arm_fusimotor.csv"))
        d.set_reflexes([{"from": m, "afferent": "ia", "to": m, "gain": GAIN, "delay": DELAY, "threshold": THRESHOLD}
                        for m in FLEXORS])
        d.hold(cocontraction=0.05)
        t0 = time.perf_counter()
        d.step(int(round(seconds / d.dt)))
        return seconds / (time.perf_counter() - t0), d.q.copy()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    model = sinew.load(str(ROOT / "limbs" / "planar_arm.xml"))
    runs = [numpy_loop(model, a.seconds) for _ in range(a.repeat)]
    c_rate, q_builtin = builtin(model, a.seconds)
    rates = [r for r, _ in runs]
    print(f"final q equals the built-in reflex's: {bool(np.array_equal(runs[0][1], q_builtin))}", file=sys.stderr)
    print(f"runs: {', '.join(f'{r:.1f}' for r in rates)} sim-s/wall-s; the C reflex alone {c_rate:.1f}",
          file=sys.stderr, flush=True)
    print(f"python_numpy_loop_sim_s_per_wall_s {max(rates):.1f} sim-s/wall-s")


if __name__ == "__main__":
    main()
