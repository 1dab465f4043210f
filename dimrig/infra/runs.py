"""Runs: one call of an experiment, cached by what determines it, run on any Executor.

A `Run` names a function by its import path ("dimrig.experiments:rope_winding") and the
keywords to call it with. Its result is cached under a hash of everything that determines
it: the function, the keywords (seed included), the code the function runs (its module and
every dimrig module that one imports, as syntax without comments or docstrings) and the
versions of the numerical packages. A result is written to a temporary file and renamed
into place, so an interrupted sweep leaves only whole results behind, and the next one
computes only what is missing. Runs go through any `concurrent.futures.Executor`
(`dimrig.executors`: in this process, a pool of processes, Dask).
The figures (`make figures`), the chapters and the grader use it.
"""

import ast
import hashlib
import importlib
import inspect
import json
import os
import pickle
import sys
import tempfile
from concurrent.futures import as_completed
from dataclasses import dataclass, field
from functools import cache
from importlib import metadata
from pathlib import Path

from ..params import ControllerParams
from .executors import SerialExecutor, make_executor

PACKAGES = ("numpy", "scipy", "pybullet", "pymunk", "mujoco")
PACKAGE = Path(__file__).resolve().parents[1]  # dimrig


@dataclass(frozen=True, eq=False)
class Run:
    """One call, `function(**kwargs)`, with `function` given as "module:name". A run of a
    function that takes `engine` (the experiments that build a 3D world) and is not given one
    runs on the book's engine (`worlds.book_engine`), spelled out in its keywords when the Run
    is made, so that its key says which engine computed it. Controller parameters
    (`params.ControllerParams`) among the keywords are kept as the dict of their fields."""

    function: str
    kwargs: dict = field(default_factory=dict)

    def __post_init__(self):
        if ":" not in self.function:
            raise ValueError(f"function must be 'module:name', got {self.function!r}")
        # the controller's parameters as the plain dict of their fields, which the cache hashes
        # and the experiment reads back (`params.as_params`)
        plain = {
            name: value.options() if isinstance(value, ControllerParams) else value
            for name, value in self.kwargs.items()
        }
        object.__setattr__(self, "kwargs", plain)
        if self.kwargs.get("engine") is None and "engine" in self._parameters():
            from ..worlds import book_engine

            object.__setattr__(self, "kwargs", {**self.kwargs, "engine": book_engine()})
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
            "code": code_version(self.defined_in()),
            "packages": {name: package_version(name) for name in PACKAGES},
        }
        return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()[:24]

    def _parameters(self):
        """The names of the function's parameters (none for a function that cannot be found:
        the run then fails when it is called)."""
        module, name = self.function.split(":")
        try:
            return inspect.signature(getattr(importlib.import_module(module), name)).parameters
        except (ImportError, AttributeError, TypeError, ValueError):
            return {}

    def defined_in(self):
        """The dotted name of the module that defines the function (a package may only
        re-export it: "dimrig.experiments:rope_winding" is defined in dimrig.experiments.rope)."""
        module, name = self.function.split(":")
        function = getattr(importlib.import_module(module), name, None)  # None: fails when run
        return getattr(function, "__module__", None) or module

    def __call__(self):
        module, name = self.function.split(":")
        return getattr(importlib.import_module(module), name)(**self.kwargs)


@cache  # asked for every key, and a package's metadata is read from disk each time
def package_version(package):
    """The installed version of `package`, or None where it is not installed."""
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


@cache
def code_version(module, root=PACKAGE):
    """A hash of the code that `module` (a dotted name) runs: its own source and that of every
    module of dimrig it takes something from, in an import at the top or inside a function,
    and theirs in turn (`from .. import run` takes from dimrig's __init__, and so from what
    that imports). `root` is the dimrig package (a copy of it, in the tests). Each module
    counts as its syntax tree without docstrings, so that editing a comment or a docstring,
    or a module that no run imports (a figure's drawing, the grader), changes no key.

    >>> code_version("dimrig.solve") == code_version("dimrig.solve")
    True
    >>> code_version("dimrig.solve") != code_version("dimrig.controller")
    True
    """
    digest = hashlib.sha256()
    for name, path in sorted(_imported_closure(module, Path(root)).items()):
        digest.update(name.encode())
        digest.update(_code_of(path).encode())
    return digest.hexdigest()[:16]


def _source_file(name, root):
    """The file of dimrig's module `name` below `root`, or None for a name that is no module
    (an imported function)."""
    folder = root.joinpath(*name.split(".")[1:])
    for path in (folder.with_suffix(".py"), folder / "__init__.py"):
        if path.is_file():
            return path
    return None


def _imported_closure(module, root):
    """{module name: file} of `module` and every dimrig module it imports, transitively. A
    module outside dimrig (a test's helper) counts itself and the dimrig it imports."""
    loaded = sys.modules.get(module)
    if module.split(".")[0] == "dimrig":
        start = _source_file(module, root)
    else:
        start = Path(loaded.__file__) if getattr(loaded, "__file__", None) else None
    if start is None:
        raise ValueError(f"module must name a module with a source file, got {module!r}")
    found, waiting = {module: start}, []
    waiting.extend(_imports(start, module, start.name == "__init__.py", root))
    while waiting:
        name = waiting.pop()
        if name in found or name.split(".")[0] != "dimrig":
            continue
        path = _source_file(name, root)
        if path is None:
            continue
        found[name] = path
        waiting.extend(_imports(path, name, path.name == "__init__.py", root))
    return found


def _imports(path, name, is_package, root):
    """The dotted names of the modules that the module at `path` (named `name`) takes
    something from, relative imports resolved: for `from x import y`, x.y where y is a module
    of dimrig, else x (y is then a name defined in x)."""
    package = name if is_package else name.rpartition(".")[0]
    names = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.extend(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                stem = ".".join(parts[: len(parts) - node.level + 1] + [node.module or ""][:1])
                stem = stem.rstrip(".")
            else:
                stem = node.module
            for alias in node.names:
                submodule = f"{stem}.{alias.name}"
                is_module = stem.split(".")[0] == "dimrig" and _source_file(submodule, root)
                names.append(submodule if is_module else stem)
    return names


def _code_of(path):
    """The module at `path` as its syntax tree without docstrings (comments are not in it)."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                if isinstance(body[0].value.value, str):
                    node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, include_attributes=False)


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
    from .notebook import unattended

    if not label or unattended():
        return _NoBar()  # nobody watches a page being built: the line of counts stays
    try:
        from tqdm.auto import tqdm
    except ImportError:  # tqdm comes with the book's extra; without it, no bar
        return _NoBar()
    return tqdm(total=total, desc=label, unit="run", leave=False)


PROJECT_CACHE = (
    PACKAGE.parent / ".cache" / "runs"
)  # where `make figures` keeps its runs, by default


def cached(runs, cache=None):
    """Whether every run of `runs` has a result in `cache` (default: the project's,
    `.cache/runs`, which `make figures` fills): a chapter then reads them in seconds."""
    cache = Cache(PROJECT_CACHE) if cache is None else cache
    return all(cache.has(run) for run in runs)


def for_chapter(runs, progress, short_iterations):
    """The results of `runs` (the figures' own Runs) as a chapter needs them. When a person
    reads, from the cache that `make figures` and `make site` fill (`.cache/runs` in the
    project), the missing ones computed on a process pool, one job per core, with a progress
    bar. In the tests, each run shortened to `short_iterations` and computed here, uncached
    (`short_iterations` None: runs without a length, computed as they are)."""
    from .notebook import test_mode

    if test_mode():
        if short_iterations is None:
            return compute(runs)
        short = [Run(run.function, {**run.kwargs, "iterations": short_iterations}) for run in runs]
        return compute(short)
    with make_executor("process", min(len(runs), os.cpu_count() or 1)) as executor:
        return compute(runs, executor=executor, cache=Cache(PROJECT_CACHE), progress=progress)
