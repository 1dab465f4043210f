"""Sweeps: the cache, the resume after an interruption, the three executors, bad arguments."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dimrig.figures import main, sweeps
from tests.helpers import CALLS

ROOT = Path(__file__).resolve().parents[1]


def _squares(xs, **kwargs):
    return [sweeps.Run("tests.helpers:square", {"x": x, **kwargs}) for x in xs]


def test_a_key_changes_with_what_determines_the_run():
    a, b = _squares([1, 2])
    assert a.key() == _squares([1])[0].key() and a.key() != b.key()
    assert a.key() != sweeps.Run("tests.helpers:other", {"x": 1}).key()
    assert len(a.key()) == 24


def test_bad_runs_are_refused():
    with pytest.raises(ValueError, match="module:name"):
        sweeps.Run("square")
    with pytest.raises(ValueError, match="kwargs"):
        sweeps.Run("tests.helpers:square", {"x": object()})


def test_the_cache_serves_a_second_sweep(tmp_path):
    cache = sweeps.Cache(tmp_path)
    CALLS.clear()
    first = sweeps.compute(_squares([1, 2, 2, 3]), cache=cache, log=None)
    assert CALLS == [1, 2, 3]  # the repeated run once
    assert [r[0] for r in first] == [1, 4, 4, 9]
    second = sweeps.compute(_squares([1, 2, 3]), cache=cache, log=None)
    assert CALLS == [1, 2, 3]  # nothing recomputed
    np.testing.assert_array_equal(second[2], first[3])
    sweeps.compute(_squares([1]), cache=cache, force=True, log=None)
    assert CALLS == [1, 2, 3, 1]


def test_an_interrupted_sweep_resumes_with_what_was_missing(tmp_path):
    cache = sweeps.Cache(tmp_path / "cache")
    marker = tmp_path / "interrupt"
    marker.touch()
    runs = _squares([1, 2]) + [sweeps.Run("tests.helpers:square", {"x": 3, "fail_if": str(marker)})]
    CALLS.clear()
    with pytest.raises(KeyboardInterrupt):
        sweeps.compute(runs, cache=cache, log=None)
    assert CALLS == [1, 2]
    (tmp_path / "cache" / "square-leftover.part").write_bytes(b"half a pickle")
    marker.unlink()
    results = sweeps.compute(runs, cache=cache, log=None)
    assert CALLS == [1, 2, 3]  # only the run that had not finished
    assert [r[0] for r in results] == [1, 4, 9]


def test_a_damaged_cache_file_is_recomputed(tmp_path):
    cache = sweeps.Cache(tmp_path)
    (run,) = _squares([5])
    cache.put(run, "fine")
    cache.path(run).write_bytes(b"\x80\x05 truncated")
    assert cache.get(run) is None


def test_the_code_version_follows_what_computes_and_not_what_draws(tmp_path):
    copy = tmp_path / "dimrig"
    shutil.copytree(sweeps.ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert sweeps.source_version(copy) == sweeps.code_version()
    before = sweeps.source_version(copy)
    drawing_and_reading = ("figures/rope.py", "figures/sweeps.py", "viz/curves.py", "__main__.py")
    for drawing in (*drawing_and_reading, "site.py", "grading.py", "notebook.py"):
        with open(copy / drawing, "a") as file:
            file.write("# a drawing change\n")
    (copy / "figures" / "new_group.py").write_text("x = 1\n")
    assert sweeps.source_version(copy) == before
    with open(copy / "jacobian.py", "a") as file:
        file.write("# a change to what computes\n")
    assert sweeps.source_version(copy) != before


def _rope_runs():
    return [
        sweeps.Run(
            "dimrig.experiments:rope_winding",
            {"iterations": 4, "seed": seed, "noise": 0.005, "jitter": 0.005},
        )
        for seed in (0, 1, 2)
    ]


def test_serial_process_pool_and_dask_give_identical_results():
    pytest.importorskip("distributed")
    results = {}
    for spec in ("serial", "process", "dask-local"):
        with sweeps.make_executor(spec, jobs=2) as executor:
            results[spec] = sweeps.compute(_rope_runs(), executor=executor, log=None)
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
    cache = sweeps.Cache(tmp_path / "cache")
    marker = tmp_path / "fail"
    marker.touch()
    failing = sweeps.Run("tests.helpers:square", {"x": 7, "fail_if": str(marker), "error": True})
    runs = [failing] + _squares([2, 3])
    CALLS.clear()
    with pytest.raises(sweeps.RunsFailed, match=r"1 of 3 runs failed.*'x': 7"):
        sweeps.compute(runs, cache=cache, log=None)
    assert CALLS == [2, 3]  # the runs after the failure went on, and were cached
    assert cache.get(runs[1]) is not None and cache.get(runs[2]) is not None


def test_cached_says_whether_a_chapter_can_read_every_run(tmp_path):
    cache = sweeps.Cache(tmp_path)
    runs = _squares([2, 3])
    assert not sweeps.cached(runs, cache)
    sweeps.compute(runs[:1], cache=cache, log=None)
    assert not sweeps.cached(runs, cache) and sweeps.cached(runs[:1], cache)
    sweeps.compute(runs, cache=cache, log=None)
    assert sweeps.cached(runs, cache)
