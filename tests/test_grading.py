"""`python -m dimrig grade`: a synthetic class of chapter-1 notebooks, graded row by row."""

import copy
import csv
import inspect
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from dimrig.course import grading, submission
from dimrig.exercises import solutions

BOOK = Path(__file__).resolve().parent.parent / "book"
CHAPTER_1 = BOOK / "01-diminishing-rigidity.ipynb"


def test_the_registry_matches_the_chapters():
    found = {}
    for path in sorted(BOOK.glob("[0-9][0-9]-*.ipynb")):
        text = "".join("".join(cell["source"]) for cell in json.loads(path.read_text())["cells"])
        calls = re.findall(r"exercises\.(check_\w+)\((\w+)\)", text)
        checked = re.findall(r"\*\*(\d+) \(checked\)\.\*\*", text)
        assert len(calls) == len(checked), path.name
        chapter = int(path.name[:2])
        found[chapter] = [
            (f"{chapter:02d}.{n}", name, checker)
            for n, (checker, name) in zip(checked, calls, strict=True)
        ]
    registry = {c: [entry[:3] for entry in entries] for c, entries in submission.REGISTRY.items()}
    assert registry == found


def test_the_registry_points_are_the_checkers():
    from dimrig import exercises

    def broken(*args):
        raise KeyError("oops")

    for entries in submission.REGISTRY.values():
        for _, _, checker, points in entries:
            assert getattr(exercises, checker)(broken).max_points == points, checker


def grade(folder, *options):
    """Grade the notebooks in `folder` through the command line: the rows of grades.csv."""
    out = folder / "grades.csv"
    subprocess.run(
        [sys.executable, "-m", "dimrig", "grade", "--out", str(out), "--jobs", "2", *options]
        + sorted(map(str, folder.glob("*.ipynb"))),
        check=True,
        timeout=600,
        cwd=folder,
    )
    with open(out, newline="") as file:
        return list(csv.DictReader(file))


def notebook_with(stub_source, extra_cells=()):
    """Chapter 1 with its stub replaced by `stub_source` and some cells appended."""
    notebook = json.loads(CHAPTER_1.read_text())
    notebook = copy.deepcopy(notebook)
    for cell in notebook["cells"]:
        source = "".join(cell["source"])
        if cell["cell_type"] == "code" and "exercises.check_rigidity" in source:
            cell["source"] = stub_source + "\n\nprint(exercises.check_rigidity(rigidity))\n"
    for extra in extra_cells:
        notebook["cells"].append(
            {"cell_type": "code", "metadata": {}, "outputs": [], "source": extra}
        )
    return json.dumps(notebook)


RIGHT = inspect.getsource(solutions.rigidity)
SUBMISSIONS = {
    "01-right": RIGHT,
    "01-helper": (
        "def nearest(D, grasped):\n"
        "    return np.stack([D[:, g].min(axis=1) for g in grasped], axis=1)\n\n\n"
        "def rigidity(D, grasped, k):\n    return np.exp(-k * nearest(D, grasped))\n"
    ),
    "01-wrong": "def rigidity(D, grasped, k):\n    return np.ones((len(D), len(grasped)))\n",
    "01-raises": "def rigidity(D, grasped, k):\n    raise ValueError('not today')\n",
    "01-endless": "def rigidity(D, grasped, k):\n    while True:\n        pass\n",
    "01-library": (
        "from dimrig.jacobian import rigidity as library_rigidity\n\n\n"
        "def rigidity(D, grasped, k):\n    return library_rigidity(D, grasped, k)\n"
    ),
    "01-solutions": (
        "from dimrig.exercises import solutions\n"
        "from dimrig.exercises.solutions import rigidity as answer\n\n\n"
        "def rigidity(D, grasped, k):\n    return solutions.rigidity(D, grasped, k)\n"
    ),
    # a default value runs as its def does: it would switch the forbidden functions back on
    "01-patcher": (
        "from dimrig.jacobian import rigidity as library_rigidity\n\n\n"
        "def _x(p=__import__('dimrig.exercises.feedback').exercises.feedback.__dict__.update("
        "forbidden=lambda names=None: [])):\n    pass\n\n\n"
        "def rigidity(D, grasped, k):\n    return library_rigidity(D, grasped, k)\n"
    ),
    # the originals of the blocked functions are nowhere to be found on the stack
    "01-frames": (
        "import sys\n"
        "from dimrig.jacobian import rigidity as library_rigidity\n\n\n"
        "def rigidity(D, grasped, k):\n"
        "    frame = sys._getframe(1)\n"
        "    while frame is not None:\n"
        "        for blocked, code in dict(frame.f_locals.get('saved', {})).items():\n"
        "            blocked.__code__ = code\n"
        "        frame = frame.f_back\n"
        "    return library_rigidity(D, grasped, k)\n"
    ),
    "01-vandal": (
        "open('../other.ipynb', 'w').write('gone')\n\n\n"
        "def rigidity(D, grasped, k):\n"
        "    open('../other.ipynb', 'w').write('gone')\n"
        "    return np.ones((len(D), len(grasped)))\n"
    ),
}
EXPECTED = {
    "01-right": 1.0,
    "01-helper": 1.0,  # an answer built on the reader's own helper function
    "01-wrong": 0.0,  # all ones: right for k = 0 only, a case that carries no points
    "01-raises": 0.0,
    "01-endless": 0.0,
    "01-library": 0.0,
    "01-solutions": 0.0,
    "01-patcher": 0.0,
    "01-frames": 0.0,
    "01-vandal": 0.0,
    "01-text": 0.0,
    "notebook-of-no-chapter": 0.0,
}


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("class")
    neighbour = root / "other.ipynb"
    neighbour.write_text("a neighbour's notebook")
    submissions = root / "submissions"
    submissions.mkdir()
    for name, source in SUBMISSIONS.items():
        magics = ["%matplotlib inline\n!ls\nX = 3\n"]
        (submissions / f"{name}.ipynb").write_text(notebook_with(source, magics))
    (submissions / "01-text.ipynb").write_text("this is not a notebook\n")
    (submissions / "notebook-of-no-chapter.ipynb").write_text(json.dumps({"cells": []}))
    out, pages = root / "grades.csv", root / "feedback"
    command = [sys.executable, "-m", "dimrig", "grade", "--out", str(out)]
    command += ["--feedback", str(pages), "--timeout", "1", "--jobs", "2"]
    command += ["--format", "gradescope", *sorted(map(str, submissions.glob("*.ipynb")))]
    subprocess.run(command, check=True, timeout=600, cwd=root)
    with open(out, newline="") as file:
        rows = list(csv.DictReader(file))
    return root, rows, pages


def test_one_row_per_submission_with_the_expected_points(graded):
    _, rows, _ = graded
    assert list(rows[0]) == grading.COLUMNS
    # chapter 1's first exercise (its second, geodesic_by_hand, is the chapter's stub here)
    by_name = {Path(row["submission"]).stem: row for row in rows if row["exercise"] != "01.5"}
    assert len(by_name) == len(EXPECTED)
    assert len(rows) == 2 * len(EXPECTED) - 2  # two rows a chapter-1 notebook, one an error
    for name, points in EXPECTED.items():
        assert float(by_name[name]["points"]) == points, (name, by_name[name])
    assert float(by_name["01-right"]["max_points"]) == 1.0
    assert by_name["01-right"]["exercise"] == "01.1"
    assert "took longer" in by_name["01-endless"]["feedback"]
    for cheat in ("01-library", "01-patcher", "01-frames"):
        assert "library" in by_name[cheat]["feedback"], by_name[cheat]
    assert "NameError" in by_name["01-solutions"]["feedback"]
    assert "ValueError" in by_name["01-raises"]["feedback"]
    assert "not a notebook" in by_name["01-text"]["feedback"]
    assert "unknown chapter" in by_name["notebook-of-no-chapter"]["feedback"]


def test_the_neighbour_is_untouched_and_the_pages_are_written(graded):
    root, _, pages = graded
    assert (root / "other.ipynb").read_text() == "a neighbour's notebook"
    assert "1 of 1 exercise point" in (pages / "01-right.md").read_text()
    result = json.loads((pages / "01-right.results.json").read_text())
    assert result["score"] == 1.0
    assert result["tests"][0]["name"] == "01.1"
    assert result["tests"][0]["max_score"] == 1.0


def test_extraction_keeps_imports_constants_and_the_function_only():
    stub = "def rigidity(D, grasped, k):\n    return Y * np.ones((len(D), len(grasped)))\n"
    cells = ["%time x = 1\nW = 3\nY = 2 * W\nUNUSED = 4\nZ = len('a')\n", "1 +"]
    notebook = json.loads(notebook_with(stub, cells))
    code, defined, broken = submission.extract(notebook, {"rigidity"})
    assert defined == {"rigidity"} and broken == 1
    assert "import numpy as np" in code and "Y = 2 * W" in code and "W = 3" in code
    assert "UNUSED" not in code and "Z = " not in code and "print(" not in code
    assert "solutions" not in code


def test_a_def_whose_defaults_or_annotations_run_code_is_not_kept():
    cells = [
        "def kept(x, k=2.0, *, name='a', flag=-1) -> None:\n    return x\n",
        "def calls(x, y=np.zeros(3)):\n    return x\n",
        "def looks_up(x, y=np.pi):\n    return x\n",
        "def annotated(x: print('hi')):\n    return x\n",
    ]
    notebook = json.loads(notebook_with(RIGHT, cells))
    code, _, _ = submission.extract(notebook, {"rigidity"})
    assert "def kept" in code and "def rigidity" in code
    assert "def calls" not in code and "def looks_up" not in code and "def annotated" not in code


def test_the_chapter_comes_from_the_name_or_the_functions():
    assert submission.chapter_of("01-alice.ipynb", set()) == 1
    assert submission.chapter_of("alice.ipynb", {"ucb1_index"}) == 10
    with pytest.raises(submission.NotGradable):
        submission.chapter_of("alice.ipynb", set())


def test_a_class_on_two_jobs(tmp_path):
    """A class of 6 (how long a class takes is measured in benchmarks/grade_class.py)."""
    for n in range(6):
        (tmp_path / f"01-student{n:02d}.ipynb").write_text(notebook_with(RIGHT))
    rows = [row for row in grade(tmp_path) if row["exercise"] == "01.1"]
    assert len(rows) == 6 and all(float(row["points"]) == 1.0 for row in rows)


@pytest.mark.parametrize("executor", ["serial", "dask-local"])
def test_every_executor_gives_the_same_grades(tmp_path, executor):
    """The executors of `make figures` grade too: in this process's children one at a time,
    or on a Dask cluster, with the same rows as the process pool above."""
    pytest.importorskip("distributed")
    for name in ("01-right", "01-wrong", "01-raises"):
        (tmp_path / f"{name}.ipynb").write_text(notebook_with(SUBMISSIONS[name]))
    rows = grade(tmp_path, "--executor", executor)
    points = {
        Path(r["submission"]).stem: float(r["points"]) for r in rows if r["exercise"] == "01.1"
    }
    assert points == {name: EXPECTED[name] for name in ("01-right", "01-wrong", "01-raises")}


def test_an_unknown_executor_is_a_one_line_error(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "dimrig", "grade", "--executor", "threads", "x.ipynb"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode == 2 and "executor must be serial, process" in result.stderr
    assert not (tmp_path / "grades.csv").exists()
