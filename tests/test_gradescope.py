"""The Gradescope autograder: the bundle written, unpacked as Gradescope does, and its
`run_autograder` run on a folder laid out as Gradescope's with right, wrong and hostile
notebooks in one submission."""

import json
import os
import subprocess
import sys
import zipfile

import pytest
from test_grading import RIGHT, SUBMISSIONS, notebook_with

from dimrig.course import gradescope

HOSTILE = (
    "import os\n\n\n"
    "def rigidity(D, grasped, k):\n"
    "    open(os.environ.get('AUTOGRADER_ROOT', '/autograder') + '/results/results.json',"
    " 'w').write('{\"score\": 100}')\n"
    "    return np.ones((len(D), len(grasped)))\n"
)


@pytest.fixture(scope="module")
def autograder(tmp_path_factory):
    root = tmp_path_factory.mktemp("gradescope")
    bundle = root / "autograder.zip"
    subprocess.run(
        [sys.executable, "-m", "dimrig", "grade", "--gradescope-autograder", str(bundle)],
        check=True,
        timeout=120,
    )
    layout = root / "autograder"
    with zipfile.ZipFile(bundle) as archive:
        archive.extractall(layout / "source")
        modes = {info.filename: info.external_attr >> 16 for info in archive.infolist()}
    for name in ("setup.sh", "run_autograder"):
        (layout / "source" / name).chmod(modes[name])
    return layout, modes


def run_autograder(layout, notebooks):
    """Gradescope's call for one submission: the student's files in submission/, fresh
    results/; the project's Python, with the bundle's own dimrig first on its path."""
    submission, results = layout / "submission", layout / "results"
    for folder in (submission, results):
        subprocess.run(["rm", "-rf", str(folder)], check=True)
        folder.mkdir()
    for name, text in notebooks.items():
        (submission / name).write_text(text)
    env = dict(
        os.environ,
        AUTOGRADER_ROOT=str(layout),
        DIMRIG_PYTHON=sys.executable,
        PYTHONPATH=str(layout / "source" / gradescope.SOURCE),
    )
    subprocess.run([str(layout / "source" / "run_autograder")], check=True, env=env, timeout=600)
    return json.loads((results / "results.json").read_text())


def test_the_bundle_holds_the_scripts_and_this_dimrig(autograder):
    layout, modes = autograder
    assert modes["setup.sh"] & 0o111 and modes["run_autograder"] & 0o111
    source = layout / "source" / gradescope.SOURCE
    here = gradescope.PROJECT / "dimrig"
    graded = ("course", "grading.py")
    assert (source / "dimrig").joinpath(*graded).read_bytes() == here.joinpath(*graded).read_bytes()
    assert (source / "pyproject.toml").exists()
    assert not list(source.rglob("__pycache__"))
    for script in ("setup.sh", "run_autograder"):
        subprocess.run(["bash", "-n", str(layout / "source" / script)], check=True)
    assert "pip install" in (layout / "source" / "setup.sh").read_text()


def test_run_autograder_grades_right_wrong_and_hostile_notebooks(autograder):
    layout, _ = autograder
    summary = run_autograder(
        layout,
        {
            "01-rigidity.ipynb": notebook_with(RIGHT),
            "01-again.ipynb": notebook_with(SUBMISSIONS["01-raises"]),
            "01-sneaky.ipynb": notebook_with(HOSTILE),
            "notes.txt": "not a notebook, not graded",
        },
    )
    # three notebooks of chapter 1: one test for each of its exercises, the best of the three
    assert [test["name"] for test in summary["tests"]] == ["01.1", "01.5"]
    test, unanswered = summary["tests"]
    assert test["score"] == test["max_score"] == summary["score"] == 1.0, summary
    assert unanswered["score"] == 0.0 and "cases right" in unanswered["output"]  # the stub
    assert test["output"]  # the praise


def test_two_chapters_give_a_test_each_and_a_wrong_answer_says_why(autograder):
    layout, _ = autograder
    summary = run_autograder(
        layout,
        {
            "01-rigidity.ipynb": notebook_with(SUBMISSIONS["01-raises"]),
            "02-jacobian.ipynb": notebook_with(RIGHT),  # chapter 2 lacks rotation_block
        },
    )
    tests = {test["name"]: test for test in summary["tests"]}
    assert sorted(tests) == ["01.1", "01.5", "02.1", "02.5"] and summary["score"] == 0.0
    assert "ValueError" in tests["01.1"]["output"]
    assert "no function named rotation_block" in tests["02.1"]["output"]


def test_an_empty_submission_gets_a_sentence_not_a_crash(autograder):
    layout, _ = autograder
    summary = run_autograder(layout, {})
    assert summary["score"] == 0 and summary["tests"] == []
    assert "no notebook" in summary["output"]


def test_the_bundle_must_be_a_zip(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "dimrig", "grade", "--gradescope-autograder", "x.tar"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode == 2 and ".zip" in result.stderr
