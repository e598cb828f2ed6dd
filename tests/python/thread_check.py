"""Run by test_threads.py in a child process (an ODE failure under threads may abort the
process; the child keeps that from ending the test session). Prints OK or MISMATCH lines;
argv: steps trials."""
import sys
import threading

import numpy as np

import sinew


def run(model, init, exc, n, out, key, barrier=None):
    with sinew.Data(model, init=init) as d:
        d.excitation[:] = exc
        rows = []
        if barrier is not None:
            barrier.wait()
        try:
            for _ in range(n // 100):
                d.step(100)
                rows.append(np.concatenate([d.q, d.force, d.ia]))
        except sinew.SimulationError as e:
            out[key] = str(e)
            return
        out[key] = np.array(rows)


def main():
    root, n, trials = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    m = sinew.load(f"{root}/limbs/planar_arm.xml")
    cases = (({"r_elbow_flex": 90}, 0.05), ({"r_elbow_flex": 40}, 0.3))
    serial = {}
    for i, (init, exc) in enumerate(cases):
        run(m, init, exc, n, serial, i)
    bad = 0
    for _ in range(trials):
        par = {}
        b = threading.Barrier(2)
        ts = [threading.Thread(target=run, args=(m, init, exc, n, par, i, b)) for i, (init, exc) in enumerate(cases)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        for i in range(2):
            if isinstance(par[i], str) or not np.array_equal(par[i], serial[i]):
                bad += 1
                print("MISMATCH", i, par[i] if isinstance(par[i], str) else "values differ", flush=True)
    print("OK" if bad == 0 else f"FAILED {bad}", flush=True)


if __name__ == "__main__":
    main()
