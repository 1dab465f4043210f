"""The teacher's edition: every checked exercise answered (and the checker agrees), a model
answer under every open one, and the whole edition runs."""

import ast
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from dimrig import exercises
from dimrig.course import edition
from dimrig.course.submission import REGISTRY


def _defined(notebook, name):
    """The function `name` as the notebook's cells define it, run with numpy as np."""
    for cell in notebook["cells"]:
        if cell["cell_type"] != "code":
            continue
        lines = "".join(cell["source"]).split("\n")
        code = "\n".join(line for line in lines if not line.lstrip().startswith(("%", "!")))
        for node in ast.parse(code).body:
            if isinstance(node, ast.FunctionDef) and node.name == name:
                namespace = {"np": np}
                exec(ast.unparse(node), namespace)
                return namespace[name]
    raise AssertionError(f"no function {name}")


def test_the_teachers_edition_answers_every_checked_exercise(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "dimrig", "edition", "teacher", str(tmp_path), "--no-run"],
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    )
    assert f"{len(REGISTRY)} chapters" in result.stdout
    for path in sorted(edition.BOOK.glob("[0-9][0-9]-*.ipynb")):
        student = json.loads(path.read_text())
        teacher = json.loads((tmp_path / path.name).read_text())
        assert "Teacher's edition" in "".join(teacher["cells"][0]["source"])
        answers = [c for c in teacher["cells"] if c.get("id", "").startswith("answer-")]
        teacher["cells"] = [c for c in teacher["cells"] if c not in answers]
        assert len(teacher["cells"]) == len(student["cells"]) + 1
        for _, name, checker, points in REGISTRY[int(path.name[:2])]:
            # the stub earns nothing in the student's edition; the answer all in the teacher's
            stub = getattr(exercises, checker)(_defined(student, name))
            assert not stub.passed and stub.points == 0, (path.name, stub)
            verdict = getattr(exercises, checker)(_defined(teacher, name))
            assert verdict.passed and verdict.points == points, (path.name, verdict)
        changed = [a for a, b in zip(student["cells"], teacher["cells"][1:], strict=True) if a != b]
        assert len(changed) == len(REGISTRY[int(path.name[:2])])  # only the exercise cells


CHAPTERS = sorted(edition.BOOK.glob("[0-9][0-9]-*.ipynb"))


def test_every_open_exercise_has_a_model_answer_and_only_those():
    for path in CHAPTERS:
        chapter = int(path.name[:2])
        asked = [n for _, n in edition.open_exercises(json.loads(path.read_text()))]
        answers = edition.model_answers(chapter)
        assert sorted(answers) == sorted(asked), path.name
        for number, cells in answers.items():
            assert any(c["cell_type"] == "code" for c in cells), (path.name, number)


def test_the_answers_sit_under_their_exercises():
    notebook = json.loads(CHAPTERS[0].read_text())
    filled = edition.fill(notebook, [], edition.model_answers(1))
    sources = ["".join(c["source"]) for c in filled["cells"]]
    headings = [i for i, s in enumerate(sources) if s.startswith("**Model answer to exercise")]
    asked = [i for i, s in enumerate(sources) if "**2.** Build" in s]
    assert [sources[i].split()[-1] for i in headings] == ["2.**", "3.**", "4.**"]
    assert headings[0] == asked[0] + 1  # right after the cell that asks them
    assert headings == sorted(headings)


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """Every chapter's teacher's edition, executed (short, as DIMRIG_TEST is set) two at a
    time: the machine's two cores, where one test at a time would leave one idle."""
    out = tmp_path_factory.mktemp("edition")
    try:
        edition.build(out, run=True, log=None, jobs=2)
        failed = {}
    except edition.EditionFailed as error:  # each chapter's test says its own
        failed = error.failed
    return out, failed


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name[:2])
def test_the_teachers_edition_runs_with_its_answers(executed, path):
    """Each chapter of the edition executes: every checked answer prints "correct", and
    every model answer's code runs and shows something."""
    out, failed = executed
    assert path.name not in failed, failed.get(path.name)
    cells = json.loads((out / path.name).read_text())["cells"]
    text = "\n".join(
        "".join(o.get("text", "")) for c in cells if c["cell_type"] == "code" for o in c["outputs"]
    )
    assert "not yet (" not in text and text.count("correct (") == len(REGISTRY[int(path.name[:2])])
    shown = {}
    for cell in cells:
        if cell.get("id", "").startswith("answer-") and cell["cell_type"] == "code":
            number = cell["id"].split("-")[2]
            shown[number] = shown.get(number, False) or bool(cell["outputs"])
    assert all(shown.values()), (path.name, shown)


RUBRIC = re.compile(
    r"\A\s*\*\*Points: (\d+)\.\*\* Rubric:\n\n((?:- \d+ points?: .+\n(?:  .+\n)*)+)"
)


def test_every_open_exercise_has_points_and_a_rubric_that_adds_up():
    """The teacher's edition grades each open exercise by its rubric: at the top of its
    model answer, the total, then one line a criterion with its points, summing to it."""
    for path in sorted(edition.BOOK.glob("[0-9][0-9]-*.ipynb")):
        chapter = int(path.name[:2])
        asked = [n for _, n in edition.open_exercises(json.loads(path.read_text()))]
        text = (edition.ANSWERS / f"{chapter:02d}.md").read_text()
        sections = dict(
            (int(head), body)
            for head, body in re.findall(r"^## (\d+)\n(.*?)(?=^## |\Z)", text, re.S | re.M)
        )
        assert sorted(sections) == sorted(asked), path.name
        for number, body in sections.items():
            rubric = RUBRIC.match(body)
            assert rubric, f"{path.name}, open exercise {number}: no points and rubric on top"
            items = re.findall(r"^- (\d+) points?: ", rubric[2], re.M)
            assert items and sum(map(int, items)) == int(rubric[1]), (path.name, number)
