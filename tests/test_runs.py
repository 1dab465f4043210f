"""Runs: the cache, the resume after an interruption, the three executors, bad arguments."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dimrig.figures import main
from dimrig.infra import executors, runs
from tests.helpers import CALLS

ROOT = Path(__file__).resolve().parents[1]


def _squares(xs, **kwargs):
    return [runs.Run("tests.helpers:square", {"x": x, **kwargs}) for x in xs]


def test_a_key_changes_with_what_determines_the_run():
    a, b = _squares([1, 2])
    assert a.key() == _squares([1])[0].key() and a.key() != b.key()
    assert a.key() != runs.Run("tests.helpers:other", {"x": 1}).key()
    assert len(a.key()) == 24


def test_bad_runs_are_refused():
    with pytest.raises(ValueError, match="module:name"):
        runs.Run("square")
    with pytest.raises(ValueError, match="kwargs"):
        runs.Run("tests.helpers:square", {"x": object()})


def test_the_cache_serves_a_second_sweep(tmp_path):
    cache = runs.Cache(tmp_path)
    CALLS.clear()
    first = runs.compute(_squares([1, 2, 2, 3]), cache=cache, log=None)
    assert CALLS == [1, 2, 3]  # the repeated run once
    assert [r[0] for r in first] == [1, 4, 4, 9]
    second = runs.compute(_squares([1, 2, 3]), cache=cache, log=None)
    assert CALLS == [1, 2, 3]  # nothing recomputed
    np.testing.assert_array_equal(second[2], first[3])
    runs.compute(_squares([1]), cache=cache, force=True, log=None)
    assert CALLS == [1, 2, 3, 1]


def test_an_interrupted_sweep_resumes_with_what_was_missing(tmp_path):
    cache = runs.Cache(tmp_path / "cache")
    marker = tmp_path / "interrupt"
    marker.touch()
    batch = _squares([1, 2]) + [runs.Run("tests.helpers:square", {"x": 3, "fail_if": str(marker)})]
    CALLS.clear()
    with pytest.raises(KeyboardInterrupt):
        runs.compute(batch, cache=cache, log=None)
    assert CALLS == [1, 2]
    (tmp_path / "cache" / "square-leftover.part").write_bytes(b"half a pickle")
    marker.unlink()
    results = runs.compute(batch, cache=cache, log=None)
    assert CALLS == [1, 2, 3]  # only the run that had not finished
    assert [r[0] for r in results] == [1, 4, 9]


def test_a_damaged_cache_file_is_recomputed(tmp_path):
    cache = runs.Cache(tmp_path)
    (run,) = _squares([5])
    cache.put(run, "fine")
    cache.path(run).write_bytes(b"\x80\x05 truncated")
    assert cache.get(run) is None


def test_a_runs_key_follows_the_code_it_runs_and_nothing_else(tmp_path):
    copy = tmp_path / "dimrig"
    shutil.copytree(runs.PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    experiment = "dimrig.experiments.rope"  # where rope_winding is defined

    def version():
        runs.code_version.cache_clear()
        return runs.code_version(experiment, copy)

    assert version() == runs.code_version(experiment)  # the copy is the same code
    assert runs.Run("dimrig.experiments:rope_winding").defined_in() == experiment
    before = version()
    # what the run does not import: drawing, viewing, grading, the chapters' switch
    for module in ("figures/rope.py", "viz/curves.py", "course/grading.py", "__main__.py"):
        with open(copy / module, "a") as file:
            file.write("x = 1\n")
    (copy / "figures" / "new_group.py").write_text("x = 1\n")
    # a comment and a docstring of what it does import
    tasks = (copy / "tasks.py").read_text()
    (copy / "tasks.py").write_text(tasks.replace('"""', '"""Reworded. ', 1) + "# a comment\n")
    assert version() == before
    # code that the run imports, directly (the world) or through a package's __init__ (solve)
    for module in ("worlds/bullet/rope.py", "worlds/mujoco/cloth.py", "solve.py"):
        edited = (copy / module).read_text()
        with open(copy / module, "a") as file:
            file.write("x = 1\n")
        assert version() != before, module
        (copy / module).write_text(edited)
        assert version() == before
    # a module imported inside a function counts too
    (copy / "lazily.py").write_text("x = 1\n")
    (copy / "experiments" / "rope.py").write_text(
        (copy / "experiments" / "rope.py").read_text() + "\ndef f():\n    from .. import lazily\n"
    )
    with_lazy = version()
    (copy / "lazily.py").write_text("x = 2\n")
    assert version() != with_lazy


def _rope_runs():
    return [
        runs.Run(
            "dimrig.experiments:rope_winding",
            {"iterations": 4, "seed": seed, "noise": 0.005, "jitter": 0.005},
        )
        for seed in (0, 1, 2)
    ]


def test_serial_process_pool_and_dask_give_identical_results():
    pytest.importorskip("distributed")
    results = {}
    for spec in ("serial", "process", "dask-local"):
        with executors.make_executor(spec, jobs=2) as executor:
            results[spec] = runs.compute(_rope_runs(), executor=executor, log=None)
    for spec in ("process", "dask-local"):
        for a, b in zip(results["serial"], results[spec], strict=True):
            np.testing.assert_array_equal(a.points, b.points)
            np.testing.assert_array_equal(a.errors, b.errors)
    seeds = results["serial"]
    assert not np.array_equal(seeds[0].points, seeds[1].points)  # the seeds do differ


def test_a_second_make_figures_comes_from_the_cache(tmp_path, capsys):
    arguments = [
        "--quick",
        "--only",
        "fig1",
        "--out",
        str(tmp_path),
        "--cache",
        str(tmp_path / "c"),
    ]
    assert main(arguments + ["--jobs", "1"]) == 0
    assert "0 runs from the cache, 2 computed" in capsys.readouterr().out
    assert main(arguments) == 0
    assert "2 runs from the cache, 0 computed" in capsys.readouterr().out


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["--jobs", "-2"], "--jobs: must be a positive integer, got -2"),
        (["--jobs", "many"], "--jobs: must be a positive integer, got 'many'"),
        (["--executor", "cloud"], "executor must be serial, process, dask-local"),
        (["--executor", "dask://127.0.0.1:9"], "cannot reach the scheduler"),
        (["--only", "fig9"], "unknown figure fig9"),
    ],
)
def test_bad_arguments_get_one_line_and_a_nonzero_exit(tmp_path, arguments, message):
    if "dask://" in arguments[-1]:
        pytest.importorskip("distributed")
    result = subprocess.run(
        [sys.executable, "-m", "dimrig", "figures", "--out", str(tmp_path), *arguments],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if "pybullet build" not in line]
    assert len(lines) == 1 and message in lines[0], result.stderr


def test_a_failing_run_does_not_stop_the_others(tmp_path):
    cache = runs.Cache(tmp_path / "cache")
    marker = tmp_path / "fail"
    marker.touch()
    failing = runs.Run("tests.helpers:square", {"x": 7, "fail_if": str(marker), "error": True})
    batch = [failing] + _squares([2, 3])
    CALLS.clear()
    with pytest.raises(runs.RunsFailed, match=r"1 of 3 runs failed.*'x': 7"):
        runs.compute(batch, cache=cache, log=None)
    assert CALLS == [2, 3]  # the runs after the failure went on, and were cached
    assert cache.get(batch[1]) is not None and cache.get(batch[2]) is not None


def test_cached_says_whether_a_chapter_can_read_every_run(tmp_path):
    cache = runs.Cache(tmp_path)
    batch = _squares([2, 3])
    assert not runs.cached(batch, cache)
    runs.compute(batch[:1], cache=cache, log=None)
    assert not runs.cached(batch, cache) and runs.cached(batch[:1], cache)
    runs.compute(batch, cache=cache, log=None)
    assert runs.cached(batch, cache)


def test_editing_a_measurement_or_the_arm_recomputes_no_run_of_the_paper(tmp_path):
    copy = tmp_path / "dimrig"
    shutil.copytree(runs.PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    experiments = [
        "dimrig.experiments.rope",
        "dimrig.experiments.cloth",
        "dimrig.experiments.planar",
        "dimrig.experiments.engines",
    ]

    def versions():
        runs.code_version.cache_clear()
        return [runs.code_version(module, copy) for module in experiments]

    before = versions()
    # the analysis package measures finished runs, and the arm's controller is chapter 12's
    edited = sorted((copy / "analysis").glob("*.py")) + [copy / "arm.py"]
    for path in edited:
        with open(path, "a") as file:
            file.write("x = 1\n")
    assert versions() == before
    # and the check sees an edit of what they do run
    with open(copy / "tasks.py", "a") as file:
        file.write("x = 1\n")
    assert all(a != b for a, b in zip(versions(), before, strict=True))
