"""The teacher's edition: every checked exercise answered, and the checker agrees."""

import ast
import json
import subprocess
import sys

import numpy as np

from dimrig import edition, exercises
from dimrig.grading import REGISTRY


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
        [sys.executable, "-m", "dimrig", "edition", "teacher", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    )
    assert "12 chapters" in result.stdout
    for path in sorted(edition.BOOK.glob("[0-9][0-9]-*.ipynb")):
        student = json.loads(path.read_text())
        teacher = json.loads((tmp_path / path.name).read_text())
        assert "Teacher's edition" in "".join(teacher["cells"][0]["source"])
        assert len(teacher["cells"]) == len(student["cells"]) + 1
        for _, name, checker, points in REGISTRY[int(path.name[:2])]:
            # the stub fails in the student's edition; the answer passes in the teacher's
            assert not getattr(exercises, checker)(_defined(student, name)).passed
            verdict = getattr(exercises, checker)(_defined(teacher, name))
            assert verdict.passed and verdict.points == points, (path.name, verdict)
        changed = [a for a, b in zip(student["cells"], teacher["cells"][1:], strict=True) if a != b]
        assert len(changed) == len(REGISTRY[int(path.name[:2])])  # only the exercise cells
