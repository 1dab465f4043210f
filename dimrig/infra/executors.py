"""The executors that runs go through: a `concurrent.futures.Executor` by name, in this
process, on a local pool of spawned processes, or on Dask (a LocalCluster here, or a
scheduler elsewhere). `dimrig.runs.compute` takes any of them."""

import multiprocessing
import os
from concurrent.futures import Executor, Future, ProcessPoolExecutor

from .lifetime import die_with_parent

# The process pool's start method, chosen rather than left to the platform: fork() in a
# parent with threads may deadlock (Python 3.13 warns, 3.14 no longer defaults to it). Spawn:
# each worker starts a fresh interpreter and imports the run's function by name (`_call` and
# `Run` are module-level, so they pickle by reference). Measured on `--quick --only fig3` (6
# runs, 2 workers, 3 times each): fork 3.8-4.1 s, spawn 4.9-5.3 s, forkserver 3.5-5.3 s; about
# a second once per pool (one pool per `make figures`), the same on every platform.
START = "spawn"


class SerialExecutor(Executor):
    """Runs each call in this process as it is submitted: `--jobs 1`."""

    def submit(self, function, /, *args, **kwargs):
        future = Future()
        try:
            future.set_result(function(*args, **kwargs))
        except Exception as error:  # Ctrl-C is not a result: it stops the sweep
            future.set_exception(error)
        return future


class ExecutorError(ValueError):
    """An executor that cannot be made or reached."""


def make_executor(spec="process", jobs=None):
    """An Executor by name: "serial", "process" (a pool of `jobs` processes, by default one
    per core), "dask-local" (a LocalCluster of `jobs` workers) or "dask://host:port" (an
    existing scheduler). Close it with `shutdown()`, or use it in a `with` block."""
    if jobs is not None and (not isinstance(jobs, int) or jobs < 1):
        raise ExecutorError(f"jobs must be a positive integer, got {jobs!r}")
    if spec == "serial" or (spec == "process" and jobs == 1):
        return SerialExecutor()
    if spec == "process":
        return ProcessPoolExecutor(
            max_workers=jobs,
            mp_context=multiprocessing.get_context(START),
            initializer=die_with_parent,  # killed with the pool's owner, even by SIGKILL
            initargs=(os.getpid(),),
        )
    if spec == "dask-local" or spec.startswith("dask://") or spec.startswith("tcp://"):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ExecutorError(
                f"executor {spec}: Dask is not installed (pip install 'dimrig[dask]')"
            ) from None
        if spec == "dask-local":
            cluster = LocalCluster(
                n_workers=jobs or os.cpu_count(),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
            )
            try:
                client = Client(cluster)
            except BaseException:
                cluster.close()
                raise
        else:
            address = "tcp://" + spec.split("://", 1)[1]
            try:
                client = Client(address, timeout=5)
            except (OSError, TimeoutError) as error:
                raise ExecutorError(
                    f"executor {spec}: cannot reach the scheduler ({error})"
                ) from None
            cluster = None
        return _DaskExecutor(client, cluster)
    raise ExecutorError(
        f"executor must be serial, process, dask-local or dask://host:port, got {spec!r}"
    )


class _DaskExecutor(Executor):
    """Dask's own concurrent.futures Executor, which also closes the client it came from."""

    def __init__(self, client, cluster):
        self.client, self.cluster = client, cluster
        self.executor = client.get_executor(pure=False)

    def submit(self, function, /, *args, **kwargs):
        return self.executor.submit(function, *args, **kwargs)

    def shutdown(self, wait=True, **kwargs):
        self.executor.shutdown(wait=wait)
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
