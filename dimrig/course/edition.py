"""`python -m dimrig edition teacher OUT/`: the teacher's edition of the chapters.

The chapters as shipped are the student's edition: each checked exercise is a stub that the
checker calls. The teacher's edition is the same chapters with every checked exercise's stub
replaced by the teacher's answer (`dimrig.exercises.solutions`), under the stub's own name, so
that the checker's cell prints "correct" when the chapter runs, and a worked model answer
under each open exercise (`dimrig/exercises/answers/NN.md`: prose, and the code that answers
it). The edition is then executed, so that what each answer shows is computed when the
edition is built, in reading mode (or short, with DIMRIG_TEST set, as the tests build it).
"""

import argparse
import ast
import inspect
import json
import os
import re
import sys
import time
from pathlib import Path

from ..exercises import solutions
from ..infra.executors import make_executor
from .submission import REGISTRY

BOOK = Path(__file__).resolve().parents[2] / "book"
ANSWERS = Path(__file__).resolve().parents[1] / "exercises" / "answers"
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


def _cell(kind, text, cell_id):
    lines = text.strip("\n").split("\n")
    source = [line + "\n" for line in lines[:-1]] + lines[-1:]
    cell = {"cell_type": kind, "id": cell_id, "metadata": {}, "source": source}
    if kind == "code":
        cell.update(execution_count=None, outputs=[])
    return cell


def model_answers(chapter, folder=ANSWERS):
    """{exercise number: [cells]}: the model answers to chapter `chapter`'s open exercises,
    read from `NN.md`, where each `## N` section alternates prose and ```python blocks."""
    path = Path(folder) / f"{chapter:02d}.md"
    if not path.exists():
        return {}
    text = re.sub(r"<!--.*?-->", "", path.read_text(), flags=re.S)
    answers = {}
    for section in re.split(r"^## ", text, flags=re.M)[1:]:
        head, _, body = section.partition("\n")
        number = int(head.strip())
        name = f"answer-{chapter:02d}-{number}"
        cells = [_cell("markdown", f"**Model answer to exercise {number}.**", name)]
        for i, part in enumerate(re.split(r"^```python\n(.*?)^```\n?", body, flags=re.S | re.M)):
            if part.strip():
                kind = "code" if i % 2 else "markdown"
                cells.append(_cell(kind, part, f"{name}-{len(cells)}"))
        answers[number] = cells
    return answers


def open_exercises(notebook):
    """[(cell index, exercise number)] of the open exercises, in the order the chapter asks them."""
    found, asking = [], False
    for index, cell in enumerate(notebook["cells"]):
        source = "".join(cell["source"])
        if cell["cell_type"] != "markdown":
            continue
        asking = asking or source.startswith("## Exercises")
        if asking:
            found += [(index, int(n)) for n in re.findall(r"(?:^|\n)\*\*(\d+)\.\*\*", source)]
    return found


def fill(notebook, entries, answers=None):
    """The notebook (a dict) with each checked exercise's stub replaced by its answer, and
    the model answers (`answers`, as `model_answers` reads them) after the open exercises."""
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
    asked = open_exercises(filled)
    for index in sorted({index for index, _ in asked}, reverse=True):
        after = [cell for i, n in asked if i == index for cell in (answers or {}).get(n, [])]
        filled["cells"][index + 1 : index + 1] = after
    filled["cells"].insert(0, _cell("markdown", NOTICE, "teachers-edition-notice"))
    return filled


def execute(path, timeout=3600):
    """Run the notebook at `path` in its folder and store it with its outputs."""
    import nbclient
    import nbformat

    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        notebook,
        timeout=timeout,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    )
    before = os.environ.get("DIMRIG_UNATTENDED")
    os.environ["DIMRIG_UNATTENDED"] = "1"  # the kernel inherits it: nobody at the keys
    try:
        client.execute()
    finally:
        if before is None:
            del os.environ["DIMRIG_UNATTENDED"]
        else:
            os.environ["DIMRIG_UNATTENDED"] = before
    nbformat.write(notebook, path)


def build(out, book=BOOK, chapters=None, run=False, log=print, jobs=1):
    """Write the teacher's edition of every chapter in `book` (or of the chapter numbers in
    `chapters`) into the folder `out`; with `run`, execute each one there too, `jobs` of them
    at a time (each in a process of its own, its kernel beside it)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for path in sorted(Path(book).glob("[0-9][0-9]-*.ipynb")):
        chapter = int(path.name[:2])
        if chapters is not None and chapter not in chapters:
            continue
        notebook = json.loads(path.read_text())
        edition = fill(notebook, REGISTRY.get(chapter, []), model_answers(chapter))
        target = out / path.name
        target.write_text(json.dumps(edition, indent=1, ensure_ascii=False) + "\n")
        written.append(target)
    if run:
        failed = {}
        with make_executor("process", max(1, min(jobs, len(written)))) as executor:
            for target, (seconds, error) in zip(
                written, executor.map(_timed, written), strict=True
            ):
                if error:
                    failed[target.name] = error
                elif log:
                    log(f"{target.name}: executed in {seconds:.0f} s")
        if failed:
            raise EditionFailed(failed)
    return written


class EditionFailed(RuntimeError):
    """Some chapters of the edition failed to execute (the others were executed and
    written): `failed` maps each one's file name to its error."""

    def __init__(self, failed):
        self.failed = failed
        first = next(iter(failed))
        super().__init__(f"{len(failed)} chapters failed, the first {first}: {failed[first]}")


def _timed(path):
    """(seconds, None) once `path` has executed, or (seconds, the error's text)."""
    start = time.perf_counter()
    try:
        execute(path)
    except Exception as error:  # a chapter's cell failed: said with its name, the rest go on
        return time.perf_counter() - start, f"{type(error).__name__}: {str(error)[-2000:]}"
    return time.perf_counter() - start, None


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m dimrig edition", description="Write an edition of the chapters."
    )
    parser.add_argument("which", choices=["teacher"], help="the edition (teacher)")
    parser.add_argument("out", help="the folder to write the chapters into")
    parser.add_argument(
        "--chapters", type=int, nargs="+", metavar="N", help="only these chapters (all)"
    )
    parser.add_argument(
        "--jobs", type=int, default=1, help="chapters executed at a time (default 1)"
    )
    parser.add_argument(
        "--no-run",
        action="store_true",
        help="write the notebooks without executing them (the answers' numbers are then absent)",
    )
    args = parser.parse_args(argv)
    written = build(
        args.out,
        chapters=args.chapters,
        run=not args.no_run,
        log=lambda line: print(line, file=sys.stderr),
        jobs=args.jobs,
    )
    print(f"the teacher's edition: {len(written)} chapters in {args.out}")
    return 0
