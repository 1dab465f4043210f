"""Sweeps of runs for `make figures`: cached by what determines them, run on any Executor.

A `Run` names a function by its import path ("dimrig.experiments:rope_winding") and the
keywords to call it with. Its result is cached under a hash of everything that determines
it: the function, the keywords (seed included), the source of the code that computes it and
the versions of the numerical packages. A result is written to a temporary file and renamed
into place, so an interrupted sweep leaves only whole results behind, and the next one
computes only what is missing. Runs go through a `concurrent.futures.Executor`: in this
process, a local pool of spawned processes, or Dask (a LocalCluster here, or a scheduler elsewhere).
"""

import hashlib
import importlib
import json
import multiprocessing
import os
import pickle
import tempfile
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from functools import cache
from importlib import metadata
from pathlib import Path

from ..lifetime import die_with_parent

PACKAGES = ("numpy", "scipy", "pybullet", "pymunk")
ROOT = Path(__file__).resolve().parents[1]  # the dimrig package
# What does not change what a run computes, by its first part below ROOT: the figures
# (drawing, the command line, this module), viewing, the exercises and grading, the teacher's
# edition, the site, the chapters' switch and the helpers' lifetime.
NOT_COMPUTING = (
    "figures",
    "__main__.py",
    "viz",
    "exercises",
    "grading.py",
    "submission.py",
    "edition.py",
    "site.py",
    "notebook.py",
    "lifetime.py",
    "sandbox.py",
    "gradescope.py",
    "answers.py",
)
# The process pool's start method, chosen rather than left to the platform: fork() in a
# parent with threads may deadlock (Python 3.13 warns, 3.14 no longer defaults to it). Spawn:
# each worker starts a fresh interpreter and imports the run's function by name (`_call` and
# `Run` are module-level, so they pickle by reference). Measured on `--quick --only fig3` (6
# runs, 2 workers, 3 times each): fork 3.8-4.1 s, spawn 4.9-5.3 s, forkserver 3.5-5.3 s; about
# a second once per pool (one pool per `make figures`), the same on every platform.
START = "spawn"


@dataclass(frozen=True, eq=False)
class Run:
    """One call, `function(**kwargs)`, with `function` given as "module:name"."""

    function: str
    kwargs: dict = field(default_factory=dict)

    def __post_init__(self):
        if ":" not in self.function:
            raise ValueError(f"function must be 'module:name', got {self.function!r}")
        try:
            json.dumps(self.kwargs, sort_keys=True)  # plain data, so that it can be hashed
        except TypeError as error:
            raise ValueError(
                f"kwargs must be plain data (numbers, strings, lists): {error}"
            ) from None

    def __hash__(self):
        return hash(self.key())

    def __eq__(self, other):  # the same run is the same key, as the cache sees it
        return isinstance(other, Run) and self.key() == other.key()

    def key(self):
        """The hash of everything that determines this run's result."""
        what = {
            "function": self.function,
            "kwargs": self.kwargs,
            "code": code_version(),
            "packages": {name: _version(name) for name in PACKAGES},
        }
        return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()[:24]

    def __call__(self):
        module, name = self.function.split(":")
        return getattr(importlib.import_module(module), name)(**self.kwargs)


def _version(package):
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


@cache
def code_version():
    """A hash of the source of every dimrig module that computes results."""
    return source_version(ROOT)


def source_version(root):
    """A hash of the source of every module below the folder `root` (a copy of dimrig) but
    those in `NOT_COMPUTING`, which is matched against each path's first part below `root`:
    a module name ("__main__.py") or a subpackage ("figures", "viz")."""
    root = Path(root)
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        relative = path.relative_to(root)
        if relative.parts[0] in NOT_COMPUTING:
            continue
        digest.update(str(relative).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


class Cache:
    """Results on disk, one pickle per run key, each written atomically."""

    def __init__(self, folder):
        self.folder = Path(folder)

    def path(self, run):
        return self.folder / f"{run.function.split(':')[1]}-{run.key()}.pkl"

    def get(self, run):
        """The cached result, or None."""
        try:
            with open(self.path(run), "rb") as file:
                return pickle.load(file)
        except FileNotFoundError:
            return None
        except Exception:  # a damaged file (unpickling can fail many ways) is a miss
            return None

    def has(self, run):
        """Whether a result is kept for `run` (without reading it)."""
        return self.path(run).exists()

    def put(self, run, result):
        self.folder.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=self.folder, suffix=".part")
        try:
            with os.fdopen(handle, "wb") as file:
                pickle.dump(result, file, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(temporary, self.path(run))  # atomic: all of it, or nothing
        except BaseException:
            os.unlink(temporary)
            raise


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


def _call(run):
    return run()


class RunsFailed(RuntimeError):
    """Some runs of a sweep raised; the others were computed (and cached) all the same."""


def _as_finished(executor, runs):
    """(run, result) pairs as the runs finish. A run that raises does not stop the others
    (hours of paper-scale runs are not lost to one blow-up): once they are done, RunsFailed
    names the failures. An interruption (KeyboardInterrupt) cancels the rest."""
    failed = []
    if isinstance(executor, SerialExecutor):  # one at a time, each result kept as it comes
        for run in runs:
            try:
                result = run()
            except Exception as error:
                failed.append((run, error))
                continue
            yield run, result
    else:
        futures = {executor.submit(_call, run): run for run in runs}
        try:
            for future in as_completed(futures):
                try:
                    result = future.result()
                except Exception as error:
                    failed.append((futures[future], error))
                    continue
                yield futures[future], result
        finally:
            for future in futures:
                future.cancel()
    if failed:
        run, error = failed[0]
        raise RunsFailed(
            f"{len(failed)} of {len(runs)} runs failed; the first, {run.function} with "
            f"{run.kwargs}: {type(error).__name__}: {error}"
        ) from error


def compute(
    runs,
    *,
    executor=None,
    cache=None,
    force=False,
    fresh=None,
    progress=None,
    log=print,
    keep=True,
):
    """The results of `runs`, in order: from the cache where they are, computed on
    `executor` (default: in this process) where they are not or when `force`. Each result
    is cached as it arrives. `fresh`, a set, collects the runs computed, and `force` spares
    the runs already in it (a run shared by two figures is recomputed once). `progress`: a
    label for a tqdm bar over the computed runs and a line of how many came from the cache.
    `keep=False` (with a cache) only fills the cache and returns None: nothing is held in
    memory."""
    runs = list(runs)
    fresh = set() if fresh is None else fresh
    results = {}
    pending = []
    if not keep and cache is None:
        raise ValueError("keep=False needs a cache to keep the results in")
    for run in dict.fromkeys(runs):  # each distinct run once
        recompute = force and run not in fresh
        if not keep and not recompute:
            if not cache.has(run):
                pending.append(run)
            continue
        hit = None if (recompute or cache is None) else cache.get(run)
        if hit is None:
            pending.append(run)
        else:
            results[run] = hit
    if pending:
        bar = _bar(len(pending), progress)
        try:
            for run, result in _as_finished(executor or SerialExecutor(), pending):
                if keep:
                    results[run] = result
                fresh.add(run)
                if cache is not None:
                    cache.put(run, result)  # at once: an interruption keeps what is done
                bar.update()
        finally:
            bar.close()
    if log is not None and progress:
        hits = len(dict.fromkeys(runs)) - len(pending)  # distinct runs: a repeated one once
        log(f"{progress}: {hits} runs from the cache, {len(pending)} computed")
    return [results[run] for run in runs] if keep else None


class _NoBar:
    def update(self):
        pass

    def close(self):
        pass


def _bar(total, label):
    from ..notebook import unattended

    if not label or unattended():
        return _NoBar()  # nobody watches a page being built: the line of counts stays
    try:
        from tqdm.auto import tqdm
    except ImportError:  # tqdm comes with the book's extra; without it, no bar
        return _NoBar()
    return tqdm(total=total, desc=label, unit="run", leave=False)


PROJECT_CACHE = ROOT.parent / ".cache" / "runs"  # where `make figures` keeps its runs, by default


def cached(runs, cache=None):
    """Whether every run of `runs` has a result in `cache` (default: the project's,
    `.cache/runs`, which `make figures` fills): a chapter then reads them in seconds."""
    cache = Cache(PROJECT_CACHE) if cache is None else cache
    return all(cache.has(run) for run in runs)


def for_chapter(runs, progress, short_iterations):
    """The results of `runs` (the figures' own Runs) as a chapter needs them. When a person
    reads, from the cache that `make figures` and `make site` fill (`.cache/runs` in the
    project), the missing ones computed on a process pool, one job per core, with a progress
    bar. In the tests, each run shortened to `short_iterations` and computed here, uncached."""
    from ..notebook import test_mode

    if test_mode():
        short = [Run(run.function, {**run.kwargs, "iterations": short_iterations}) for run in runs]
        return compute(short)
    with make_executor("process", min(len(runs), os.cpu_count() or 1)) as executor:
        return compute(runs, executor=executor, cache=Cache(PROJECT_CACHE), progress=progress)
