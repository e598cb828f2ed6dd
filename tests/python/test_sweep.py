"""sinew.sweep: a parameter sweep over a Dask LocalCluster of 2 worker processes and over
the local pool of 2 processes gives exactly the serial results, in order; failed runs
(a blow-up, a refused override, any exception, a dead worker) come back as SweepError
naming their parameters, in their place, the other runs intact."""
import concurrent.futures
import multiprocessing
import pickle

import numpy as np
import pytest

import sinew
from sweep_fns import cat_run, mixed_run

AMPS = [0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.8]
DURATION = 2.0
PARAMS = [{"amp": a, "duration": DURATION} for a in AMPS]
MIXED = [{"case": "cat", "value": 0.3},
         {"case": "runaway", "value": 1.0},      # blows up at t = 0.252 s
         {"case": "runaway", "value": 0.0},      # passive: fine
         {"case": "arm", "value": -1.0},         # a refused override: LoadError
         {"case": "raise", "value": 3},
         {"case": "arm", "value": 0.2},
         {"case": "cat", "value": 0.6}]


@pytest.fixture(scope="module")
def serial():
    return [cat_run(**p) for p in PARAMS]


@pytest.fixture(scope="module")
def serial_mixed():
    out = []
    for p in MIXED:
        try:
            out.append(mixed_run(**p))
        except Exception as e:  # noqa: BLE001
            out.append(e)
    return out


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=50)
    try:
        c = distributed.Client(cluster)
        try:
            yield c
        finally:
            c.close()
    finally:
        cluster.close()


def assert_same(got, want):
    assert len(got) == len(want)
    for i, (g, w) in enumerate(zip(got, want)):
        assert not isinstance(g, sinew.SweepError), g
        assert g.dtype == w.dtype and np.array_equal(g, w), f"run {i} differs"


def assert_mixed(got, want):
    assert len(got) == len(want) == len(MIXED)
    for i, (g, w, p) in enumerate(zip(got, want, MIXED)):
        if isinstance(w, Exception):
            assert isinstance(g, sinew.SweepError), (i, g)
            assert g.index == i and g.params == p
            assert type(g.error) is type(w) and str(g.error) == str(w)
            assert str(g) == f"run {i} {p!r}: {type(w).__name__}: {w}"
            assert g.traceback and type(w).__name__ in g.traceback
        else:
            assert np.array_equal(g, w), i
    e = got[1]
    assert isinstance(e.error, sinew.SimulationError) and "t=0.252 s: body 'lever'" in str(e)
    assert str(e).startswith("run 1 {'case': 'runaway', 'value': 1.0}: SimulationError: ")
    assert isinstance(got[3].error, sinew.LoadError) and "BIClong.l0t" in str(got[3])
    assert got[3].error.line > 0 and got[3].error.file.endswith("planar_arm.xml")
    assert isinstance(got[4].error, ValueError)


def test_dask_equals_serial(client, serial):
    got = sinew.sweep(cat_run, PARAMS, client=client)
    assert_same(got, serial)
    assert len({r.tobytes() for r in got}) == len(AMPS)  # the amplitudes do matter


def test_pool_equals_serial(serial):
    assert_same(sinew.sweep(cat_run, PARAMS, workers=2), serial)


def test_serial_in_process_and_executor(serial):
    assert_same(sinew.sweep(cat_run, PARAMS[:3], workers=0), serial[:3])
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as ex:
        assert_same(sinew.sweep(cat_run, PARAMS[:4], client=ex), serial[:4])
        assert_same(sinew.sweep(cat_run, PARAMS[4:], client=ex), serial[4:])


def test_failures_pool(serial_mixed):
    assert_mixed(sinew.sweep(mixed_run, MIXED, workers=2), serial_mixed)


def test_failures_dask(client, serial_mixed):
    assert_mixed(sinew.sweep(mixed_run, MIXED, client=client), serial_mixed)


def test_raise_errors_and_pickle():
    with pytest.raises(sinew.SweepError, match=r"^run 1 \{'case': 'raise', 'value': 7\}: ValueError: asked"):
        sinew.sweep(mixed_run, [{"case": "runaway", "value": 0.0}, {"case": "raise", "value": 7}],
                    workers=0, raise_errors=True)
    e = sinew.SweepError(2, {"amp": 0.9}, sinew.SimulationError("t=1 s: boom", "f.xml", 3, "boom"), "tb")
    e2 = pickle.loads(pickle.dumps(e))
    assert (e2.index, e2.params, str(e2), e2.traceback) == (2, {"amp": 0.9}, str(e), "tb")
    assert isinstance(e2.error, sinew.SimulationError) and e2.error.line == 3 and e2.error.file == "f.xml"


def test_dead_worker_pool():
    """A worker that dies breaks the pool: the sweep still returns, the dead run (and any
    not finished by then) as SweepError, finished ones intact."""
    params = [{"case": "runaway", "value": 0.0}, {"case": "exit", "value": 3}, {"case": "runaway", "value": 0.0}]
    got = sinew.sweep(mixed_run, params, workers=1)
    assert len(got) == 3
    assert np.array_equal(got[0], mixed_run(**params[0]))
    assert isinstance(got[1], sinew.SweepError) and got[1].params == params[1]
    assert isinstance(got[1].error, concurrent.futures.process.BrokenProcessPool)


def test_bad_arguments():
    assert sinew.sweep(cat_run, []) == []
    with pytest.raises(TypeError, match=r"params\[1\]"):
        sinew.sweep(cat_run, [{"amp": 0.1}, 0.2])
    with pytest.raises(ValueError, match="workers"):
        sinew.sweep(cat_run, [{"amp": 0.1}], client="tcp://127.0.0.1:1", workers=2)
