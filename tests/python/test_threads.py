"""6. The GIL is released during step: two threads, each stepping its own data 2000 steps,
give the serial runs' bits. No timing is asserted (the machine is shared).

The threads run in a child process (thread_check.py), so that a crash there (each world
has its own ODE threading implementation, ODE's set-up is shared under a lock) fails this
test rather than ending the session.
"""
import subprocess
import sys
import time

import pytest

import sinew

HERE = __import__("pathlib").Path(__file__).resolve().parent


def test_two_threads_equal_serial(root):
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, str(HERE / "thread_check.py"), str(root), "2000", "1"],
                       capture_output=True, text=True, timeout=600)
    out = p.stdout + p.stderr
    print(f"thread check: rc {p.returncode}, {time.perf_counter() - t0:.2f} s wall:", out.strip()[-300:])
    assert p.returncode == 0 and "ODE" not in out, out
    assert out.strip().endswith("OK"), out


def test_step_releases_the_gil(arm):
    """While one thread is inside a long sinew_step, the main thread keeps running Python."""
    import threading
    with sinew.Data(arm) as d:
        done = threading.Event()
        ticks = 0

        def worker():
            d.step(3000)
            done.set()
        t = threading.Thread(target=worker)
        t.start()
        while not done.is_set():
            ticks += 1
            time.sleep(0)
        t.join()
        print(f"main thread ran {ticks} loop iterations during the step")
        assert ticks > 1
