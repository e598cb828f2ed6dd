"""Speed of sinew.sweep: 8 cat hindlimb runs (cat_run of sweep_fns.py: every muscle cyclically
excited, 1 ms steps) serially, on a Dask LocalCluster of 2 single-threaded worker
processes, and in the local pool of 2 processes. Not a pytest module (no test_ prefix).

    PYTHONPATH=build/python /usr/bin/python3 tests/python/sweep_speed.py [--duration 2] [--repeat 3] [--long 20]

Prints, per repetition, the load average (/proc/loadavg) and
  sweep_serial_s, sweep_dask_2workers_s, sweep_pool_2workers_s [s], sweep_dask_speedup,
  sweep_pool_speedup [x]
where the Dask figure is a sweep on a running cluster whose workers have already imported
sinew (the cluster's start-up is sweep_dask_start_s, once), and the pool figure is the whole
sweep() call, the start of its 2 spawned workers included (sweep_pool_kept_2workers_s: an
executor kept across sweeps, passed as client). With --long D > 0 the same again for runs of
D s of simulated time, where the start-up costs matter less."""
import argparse
import concurrent.futures
import multiprocessing
import os
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

import sinew  # noqa: E402
from sweep_fns import cat_run  # noqa: E402

AMPS = [0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.8]


def loadavg():
    try:
        return " ".join(pathlib.Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


def timed(f):
    t = time.perf_counter()
    r = f()
    return time.perf_counter() - t, r


def same(a, b):
    return len(a) == len(b) and all(not isinstance(x, Exception) and np.array_equal(x, y) for x, y in zip(a, b))


def one(tag, duration, client, kept):
    params = [{"amp": a, "duration": duration} for a in AMPS]
    print(f"# {tag}: 8 runs of {duration:g} s; load average before: {loadavg()}", flush=True)
    ts, ser = timed(lambda: [cat_run(**p) for p in params])
    td, rd = timed(lambda: sinew.sweep(cat_run, params, client=client))
    tp, rp = timed(lambda: sinew.sweep(cat_run, params, workers=2))
    tk, rk = timed(lambda: sinew.sweep(cat_run, params, client=kept))
    ok = same(rd, ser) and same(rp, ser) and same(rk, ser)
    print(f"sweep_serial_s {ts:.3f} s")
    print(f"sweep_dask_2workers_s {td:.3f} s")
    print(f"sweep_pool_2workers_s {tp:.3f} s")
    print(f"sweep_pool_kept_2workers_s {tk:.3f} s")
    print(f"sweep_dask_speedup {ts / td:.2f} x")
    print(f"sweep_pool_speedup {ts / tp:.2f} x")
    print(f"sweep_pool_kept_speedup {ts / tk:.2f} x")
    print(f"# results equal serial bit for bit: {ok}; load average after: {loadavg()}", flush=True)
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=2.0, help="simulated seconds per run (2)")
    ap.add_argument("--repeat", type=int, default=3, help="repetitions (3)")
    ap.add_argument("--long", type=float, default=20.0, help="also runs of this many s (20; 0: no)")
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster
    ok = True
    t0 = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=50) as cluster, Client(cluster) as client:
        print(f"sweep_dask_start_s {time.perf_counter() - t0:.3f} s")
        sinew.sweep(cat_run, [{"amp": 0.1, "duration": 0.01}] * 2, client=client)  # workers import sinew
        ctx = multiprocessing.get_context("spawn")
        with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as kept:
            sinew.sweep(cat_run, [{"amp": 0.1, "duration": 0.01}] * 2, client=kept)
            for i in range(a.repeat):
                ok &= one(f"repetition {i + 1}", a.duration, client, kept)
            if a.long > 0:
                ok &= one("long runs", a.long, client, kept)
    print(f"# cpu_count {os.cpu_count()}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
