"""Parameter sweeps: :func:`sweep` runs one function over many parameter sets, in a local
pool of processes or on a Dask cluster, and gives the results back in order, a failed run
as a :class:`SweepError` in its place."""

import concurrent.futures
import multiprocessing
import os
import pickle
import traceback
from collections.abc import Mapping

__all__ = ["sweep", "SweepError"]


class SweepError(Exception):
    """One run of a :func:`sweep` that failed, in the place of its result.

    Attributes:

    - ``index``: the run's position in ``params``;
    - ``params``: its parameter dict;
    - ``error``: the original exception (a :class:`sinew.SimulationError` blow-up, a
      :class:`sinew.LoadError` bad override, any exception ``fn`` raised, or what the pool or
      cluster raised for the run, e.g. a worker process that died); when the exception could
      not be pickled back from the worker, the string ``"TypeName: message"`` instead;
    - ``traceback``: the worker's formatted traceback (a str; ``""`` when none was caught).

    The message reads ``run 3 {'amp': 0.9}: SimulationError: t=0.252 s: body 'lever' ...``.
    A SweepError is not a :class:`sinew.Error`: it wraps one.
    """

    def __init__(self, index, params, error, tb=""):
        self.index = index
        self.params = params
        self.error = error
        self.traceback = tb
        super().__init__(_message(index, params, error))

    def __reduce__(self):
        return (SweepError, (self.index, self.params, self.error, self.traceback))


def _message(index, params, error):
    if isinstance(error, BaseException):
        what = f"{type(error).__name__}: {error}"
    else:
        what = str(error)
    return f"run {index} {params!r}: {what}"


def _picklable(error):
    """error if it pickles (so it can come back from a worker), else 'TypeName: message'."""
    try:
        pickle.loads(pickle.dumps(error))
        return error
    except Exception:  # noqa: BLE001 - any pickling problem
        return f"{type(error).__name__}: {error}"


def _call(fn, index, params):
    """One run, in the worker: fn(**params), or a SweepError for it."""
    try:
        return fn(**params)
    # sys.exit() in fn too: in a worker process the pool makes it the run's error, so here
    # as well (workers=0), rather than ending the caller; Ctrl-C still stops the sweep
    except (Exception, SystemExit) as e:  # noqa: BLE001 - every failure comes back as that run's SweepError
        return SweepError(index, params, _picklable(e), traceback.format_exc())


def _check_params(params):
    out = []
    for i, p in enumerate(params):
        if not isinstance(p, Mapping):
            raise TypeError(f"sweep: params[{i}] is a {type(p).__name__}, not a dict of keyword arguments")
        out.append(dict(p))
    return out


def _serial(fn, params):
    return [_call(fn, i, p) for i, p in enumerate(params)]


def _pool(fn, params, workers):
    ctx = multiprocessing.get_context("spawn")
    n = max(1, min(int(workers), len(params)))
    with concurrent.futures.ProcessPoolExecutor(max_workers=n, mp_context=ctx) as ex:
        return _executor(fn, params, ex)


def _executor(fn, params, ex):
    out = [None] * len(params)
    futs = [ex.submit(_call, fn, i, p) for i, p in enumerate(params)]
    for i, f in enumerate(futs):
        try:
            out[i] = f.result()
        except KeyboardInterrupt:
            for g in futs:
                g.cancel()
            raise
        except BaseException as e:  # noqa: BLE001 - a dead worker, an unpicklable fn or result
            out[i] = SweepError(i, params[i], _picklable(e),
                                "".join(traceback.format_exception(type(e), e, e.__traceback__)))
    return out


def _dask(fn, params, client):
    import distributed

    futs = client.map(_call, [fn] * len(params), range(len(params)), params, pure=False)
    try:
        distributed.wait(futs)
        out = [None] * len(params)
        done = [i for i, f in enumerate(futs) if f.status == "finished"]
        for i, r in zip(done, client.gather([futs[i] for i in done])):
            out[i] = r
        for i, f in enumerate(futs):
            if f.status == "finished":
                continue
            try:
                e = f.exception()
                tb = "".join(traceback.format_exception(type(e), e, e.__traceback__))
            except BaseException as e2:  # noqa: BLE001 - cancelled or lost
                e, tb = e2, ""
            out[i] = SweepError(i, params[i], _picklable(e), tb)
        return out
    finally:
        client.cancel(futs)
        del futs


def sweep(fn, params, client=None, workers=None, raise_errors=False):
    """Call ``fn(**p)`` for each dict ``p`` in ``params`` and return the results in
    ``params`` order.

    - ``fn``: a picklable function: defined at the top level of a module the workers can
      import, or of the main script (not a lambda, not a closure; Dask's cloudpickle sends a
      function of ``__main__`` by value, but what it imports must be importable on the
      workers). It must make its own :class:`sinew.Model` and :class:`sinew.Data` (C objects
      do not cross processes) and return something picklable (NumPy arrays, tuples, dicts).
    - ``params``: an iterable of dicts of keyword arguments (for example
      ``[{"amp": a} for a in amps]``).
    - ``client=None``: run in a local pool of ``workers`` processes (default
      ``os.cpu_count()``; never more than there are runs), started with the "spawn" method:
      each worker is a fresh interpreter that imports ``sinew`` and loads libsinew-sim
      itself, so ODE's process-wide set-up is its own and nothing of the caller's C state
      is copied. Workers get the caller's ``sys.path``. A script that calls ``sweep`` must
      do so under ``if __name__ == "__main__":`` (spawn imports the main module again).
      ``workers=0`` runs everything in this process, one after the other (for debugging).
      The pool lives for one call; to keep one across sweeps (its start-up, about 0.3 s per
      worker, paid once), pass it as ``client``: any ``concurrent.futures.Executor`` works,
      e.g. ``ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))``.
    - ``client``: a ``dask.distributed.Client`` (or a scheduler address such as
      ``"tcp://host:8786"``, for which a client is opened and closed around the sweep): the
      runs are tasks of that cluster (``client.map(..., pure=False)``), one per parameter
      set, whatever launched it (a LocalCluster, Slurm, SSH, MPI). Its workers must be able
      to import ``sinew`` and fn's module (``PYTHONPATH`` on every host, or
      ``client.upload_file("my_fns.py")``). ``workers`` must be None then: size the cluster.

    Results are those of calling fn serially in this process, bit for bit, as long as fn
    is deterministic (sinew is: a data depends only on its model, inputs and steps, not on
    the process or the thread it runs in).

    A failed run does not stop the others and is not raised: its place in the list holds a
    :class:`SweepError` (an exception object) naming the run and its parameters, with the
    original exception in ``.error``, e.g.
    ``run 3 {'amp': 0.9}: SimulationError: t=0.252 s: body 'lever' ...`` for a blow-up or
    ``run 5 {'l0t': -1}: LoadError: limbs/planar_arm.xml:...: ...`` for a bad override. The
    same holds for a worker process that dies (a crash in C code, ``os._exit``): in the
    local pool that breaks the pool, so the runs not finished by then come back as
    SweepErrors of ``BrokenProcessPool`` (run them again); Dask restarts the worker and
    retries its tasks, and gives ``KilledWorker`` for a task that keeps killing workers. With ``raise_errors=True`` the first SweepError (in ``params`` order) is
    raised instead, after every run has finished. Check with
    ``isinstance(r, sinew.SweepError)``.

    Example (``cat_sweep.py``; ``PYTHONPATH=build/python /usr/bin/python3 cat_sweep.py``)::

        import numpy as np
        import sinew

        def cat_run(amp):                        # top level: picklable by reference
            m = sinew.load("limbs/cat_hindlimb.xml")
            with sinew.Data(m) as d:
                peak = np.zeros(m.nmuscle)
                for k in range(1000):
                    d.excitation[:] = 0.5 * amp * (1 + np.sin(2 * np.pi * d.time))
                    d.step()
                    np.maximum(peak, d.force, out=peak)
                return np.concatenate([d.q, peak])

        if __name__ == "__main__":
            params = [{"amp": a} for a in np.linspace(0.1, 0.8, 8)]
            res = sinew.sweep(cat_run, params, workers=2)          # local processes
            bad = [r for r in res if isinstance(r, sinew.SweepError)]

    On a Dask cluster (``fn`` then lives in a module the workers import, here
    ``cat_fns.py`` on their ``PYTHONPATH`` or sent with ``client.upload_file``)::

        from dask.distributed import Client, LocalCluster
        from cat_fns import cat_run
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, \\
                Client(cluster) as client:
            res = sinew.sweep(cat_run, params, client=client)

    Slurm (``pip install dask-jobqueue``; each job is one worker process of one thread)::

        from dask_jobqueue import SLURMCluster
        cluster = SLURMCluster(queue="normal", cores=1, processes=1, memory="2GB",
                               walltime="01:00:00",
                               job_script_prologue=["export PYTHONPATH=/path/to/build/python:/path/to/fns"])
        cluster.scale(jobs=64)                   # or cluster.adapt(maximum_jobs=64)
        client = Client(cluster)
        res = sinew.sweep(cat_run, params, client=client)

    SSH, by hand: on one host ``dask scheduler`` (listens on tcp://host:8786), on each
    host ``PYTHONPATH=... dask worker tcp://host:8786 --nworkers 4 --nthreads 1``, then
    ``Client("tcp://host:8786")`` (or ``client="tcp://host:8786"``) where you sweep. Or
    from Python, ``distributed.SSHCluster(["host0", "host1", "host2"],
    worker_options={"nthreads": 1, "n_workers": 4})``, host0 being the scheduler. MPI:
    ``mpirun -np 65 python -c "import dask_mpi; dask_mpi.initialize(); ..."`` (the
    ``dask_mpi`` package; rank 0 is the scheduler, rank 1 the client). Give workers one
    thread each: a run is one C simulation, and threads of one process share the GIL
    between steps.
    """
    params = _check_params(params)
    if client is not None and workers is not None:
        raise ValueError("sweep: workers= sizes the local pool; with a Dask client, size the cluster")
    if not params:
        out = []
    elif client is not None:
        if isinstance(client, concurrent.futures.Executor):
            out = _executor(fn, params, client)
        elif isinstance(client, str):
            import distributed
            with distributed.Client(client) as c:
                out = _dask(fn, params, c)
        else:
            out = _dask(fn, params, client)
    else:
        w = (os.cpu_count() or 1) if workers is None else int(workers)
        if w < 0:
            raise ValueError("sweep: workers must be at least 1 (0: serially in this process)")
        out = _serial(fn, params) if w == 0 else _pool(fn, params, w)
    if raise_errors:
        for r in out:
            if isinstance(r, SweepError):
                raise r
    return out
