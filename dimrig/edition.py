"""`python -m dimrig edition teacher OUT/`: the teacher's edition of the chapters.

The chapters as shipped are the student's edition: each checked exercise is a stub that the
checker calls. The teacher's edition is the same chapters with every checked exercise's stub
replaced by the teacher's answer (`dimrig.exercises.solutions`), under the stub's own name, so
that the checker's cell prints "correct" when the chapter runs. Nothing else changes: the
notebooks stay without outputs. (Worked model answers for the open exercises are not written
yet.)
"""

import argparse
import ast
import inspect
import json
from pathlib import Path

from .exercises import solutions
from .grading import REGISTRY

BOOK = Path(__file__).resolve().parent.parent / "book"
NOTICE = (
    "**Teacher's edition.** The checked exercises' answers are filled in below, from "
    "`dimrig.exercises.solutions`; do not hand this copy out."
)


def answer_source(checker, name):
    """The teacher's answer to the exercise that `checker` grades, as source defining `name`."""
    solution = getattr(solutions, checker.removeprefix("check_"))
    tree = ast.parse(inspect.getsource(solution))
    tree.body[0].name = name
    return ast.unparse(tree)


def fill(notebook, entries):
    """The notebook (a dict) with each checked exercise's stub replaced by its answer."""
    filled = json.loads(json.dumps(notebook))
    for _, name, checker, _ in entries:
        for cell in filled["cells"]:
            source = "".join(cell["source"])
            if cell["cell_type"] != "code" or f"exercises.{checker}({name})" not in source:
                continue
            tree = ast.parse(source)
            stub = next(
                node
                for node in tree.body
                if isinstance(node, ast.FunctionDef) and node.name == name
            )
            lines = source.split("\n")
            start = stub.lineno - 1 - len(stub.decorator_list)
            new = (
                lines[:start] + answer_source(checker, name).split("\n") + lines[stub.end_lineno :]
            )
            text = "\n".join(new)
            cell["source"] = [line + "\n" for line in text.split("\n")[:-1]] + [
                text.split("\n")[-1]
            ]
    filled["cells"].insert(0, {"cell_type": "markdown", "metadata": {}, "source": [NOTICE]})
    return filled


def build(out, book=BOOK):
    """Write the teacher's edition of every chapter in `book` into the folder `out`."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for path in sorted(Path(book).glob("[0-9][0-9]-*.ipynb")):
        notebook = json.loads(path.read_text())
        edition = fill(notebook, REGISTRY.get(int(path.name[:2]), []))
        target = out / path.name
        target.write_text(json.dumps(edition, indent=1, ensure_ascii=False) + "\n")
        written.append(target)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m dimrig edition", description="Write an edition of the chapters."
    )
    parser.add_argument("which", choices=["teacher"], help="the edition (teacher)")
    parser.add_argument("out", help="the folder to write the chapters into")
    args = parser.parse_args(argv)
    written = build(args.out)
    print(f"the teacher's edition: {len(written)} chapters in {args.out}")
    return 0
