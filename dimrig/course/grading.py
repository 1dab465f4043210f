"""`python -m dimrig grade NOTEBOOK...`: grade a class's notebooks with the chapters' checkers.

What of each submission counts (its chapter, and the code that defines its answers) is
decided in `dimrig.course.submission`. The checkers run here, in the grader; the submission's code
runs in a process of its own (`dimrig.course.answers`): an empty scratch folder for its HOME and
TMPDIR, CPU-time, address-space and file-size limits, `--timeout` seconds a call, and the
sandbox of `dimrig.course.sandbox` (bwrap: no network, nothing writable but its scratch folder and a
private /tmp, none of the teacher's files visible, its own process ids) where bwrap is
available. What it sends back is only its functions' return values: it cannot touch the
checker or the grade. A submission that crashes or overruns loses the points of the answer
that did. Without bwrap the grader says, in one line, what is not isolated.
"""

import argparse
import csv
import json
import sys
from pathlib import Path

from .. import exercises
from ..exercises import feedback
from ..exercises.feedback import points_text
from ..exercises.registry import EXERCISES
from ..infra.executors import ExecutorError, make_executor
from . import gradescope, sandbox
from .answers import Answers
from .submission import REGISTRY, NotGradable, chapter_of, extract

COLUMNS = ["submission", "exercise", "points", "max_points", "feedback"]


def _cpu_limit(timeout, exercises):
    return int(60.0 + 15.0 * timeout * len(exercises))


def grade_submission(path, timeout=10.0):
    """The rows of one submission: one per checked exercise, or one error row."""
    path = Path(path)
    try:
        try:
            notebook = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError) as error:
            raise NotGradable(f"unreadable: {error}") from None
        except json.JSONDecodeError:
            raise NotGradable("not a notebook (not JSON)") from None
        every = {name for entries in REGISTRY.values() for _, name, _, _ in entries}
        chapter = chapter_of(path, extract(notebook, every)[1])
    except NotGradable as error:
        return [_row(path, "-", 0.0, 0.0, [f"not graded: {error}"])]
    entries = REGISTRY[chapter]
    code, defined, broken = extract(notebook, {name for _, name, _, _ in entries})
    feedback.set_timeout(timeout)
    rows = []
    # what the chapter's exercises forbid, out of order in the answers' process from the start
    forbids = sorted({name for entry in entries for name in EXERCISES[entry[0]].forbids})
    limit = _cpu_limit(timeout, entries)
    with Answers(code, timeout, cpu_seconds=limit, forbids=forbids) as answers:
        for exercise, name, checker, points in entries:
            notes = list(answers.notes)
            if name not in defined and broken:
                notes.append(f"{broken} code cell(s) could not be parsed")
            if name not in answers.defined:
                rows.append(
                    _row(path, exercise, 0.0, points, [f"no function named {name}", *notes])
                )
                continue
            try:  # the checker runs here; only the student's function runs in `answers`
                verdict = getattr(exercises, checker)(answers.function(name))
            except Exception as error:
                rows.append(_row(path, exercise, 0.0, points, [f"the checker failed: {error}"]))
                continue
            messages = verdict.messages if verdict.passed else [*verdict.messages, *notes]
            rows.append(_row(path, exercise, float(verdict.points), points, messages))
    return rows


def _grade_or_say_why(path, timeout):
    try:
        return grade_submission(path, timeout)
    except Exception as error:  # a failure of the grader on this one: the others go on
        return [_row(path, "-", 0.0, 0.0, [f"not graded: {type(error).__name__}: {error}"])]


def _row(path, exercise, points, max_points, messages):
    text = " | ".join(" ".join(str(m).split()) for m in messages)
    return dict(
        submission=str(path), exercise=exercise, points=points, max_points=max_points, feedback=text
    )


def _unique_stems(paths):
    stems, seen = [], {}
    for path in paths:
        stem = Path(path).stem
        seen[stem] = seen.get(stem, 0) + 1
        stems.append(stem if seen[stem] == 1 else f"{stem}-{seen[stem]}")
    return stems


def _markdown(path, rows):
    total = sum(float(r["points"]) for r in rows)
    out = sum(float(r["max_points"]) for r in rows)
    lines = [f"# {Path(path).name}", "", f"**{points_text(total, out)}**", ""]
    for row in rows:
        lines += [f"## {row['exercise']}: {points_text(row['points'], row['max_points'])}", ""]
        lines += [f"- {m}" for m in row["feedback"].split(" | ") if m] + [""]
    return "\n".join(lines)


def _notebooks(paths):
    """The notebooks named, a folder standing for every notebook below it (checkpoints left
    out), in order."""
    found = []
    for path in map(Path, paths):
        if path.is_dir():
            below = sorted(path.rglob("*.ipynb"))
            found += [p for p in below if ".ipynb_checkpoints" not in p.parts]
        else:
            found.append(path)
    return found


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m dimrig grade", description=__doc__)
    parser.add_argument(
        "notebooks", nargs="*", metavar="NOTEBOOK", help="notebooks, or folders of them"
    )
    parser.add_argument("--out", default="grades.csv", help="the CSV of grades (grades.csv)")
    parser.add_argument("--feedback", metavar="DIR", help="one markdown page per submission")
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds per answer (10)")
    parser.add_argument(
        "--jobs", type=int, default=None, help="submissions graded at once (one per core)"
    )
    parser.add_argument(
        "--executor",
        default="process",
        help="where the submissions are graded, as in make figures: serial, process "
        "(default), dask-local, or dask://host:port (whose workers must see the same files)",
    )
    parser.add_argument(
        "--format",
        choices=["csv", "gradescope"],
        default="csv",
        help="gradescope: also one NAME.results.json per submission, in the feedback DIR "
        "or else next to --out",
    )
    parser.add_argument(
        "--gradescope-results",
        metavar="FILE",
        help="one Gradescope results.json for all the notebooks given (one student's)",
    )
    parser.add_argument(
        "--gradescope-autograder",
        metavar="ZIP",
        help="write Gradescope's autograder bundle (setup.sh, run_autograder, this dimrig) "
        "and grade nothing",
    )
    args = parser.parse_args(argv)
    if not args.timeout > 0 or (args.jobs is not None and args.jobs < 1):
        parser.error("--timeout must be > 0 and --jobs >= 1")
    if args.gradescope_autograder:
        try:
            names = gradescope.write_autograder(args.gradescope_autograder)
        except ValueError as error:
            parser.error(str(error))
        print(f"wrote {args.gradescope_autograder} ({len(names)} files)", file=sys.stderr)
        return 0
    paths = _notebooks(args.notebooks)
    if not paths and not args.gradescope_results:
        parser.error("give the notebooks to grade (or folders of them)")
    if not sandbox.available():
        print(sandbox.UNCONFINED, file=sys.stderr)
    try:
        executor = make_executor(args.executor, args.jobs)
    except ExecutorError as error:
        parser.error(str(error))
    with executor:
        # absolute paths, for workers started elsewhere; the rows name them as they were given
        futures = [executor.submit(_grade_or_say_why, p.resolve(), args.timeout) for p in paths]
        graded = [
            [{**row, "submission": str(path)} for row in future.result()]
            for path, future in zip(paths, futures, strict=True)
        ]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=COLUMNS)
        writer.writeheader()
        for rows in graded:
            writer.writerows(rows)
    pages = Path(args.feedback) if args.feedback else None
    if pages:
        pages.mkdir(parents=True, exist_ok=True)
    for path, stem, rows in zip(paths, _unique_stems(paths), graded, strict=True):
        if pages:
            (pages / f"{stem}.md").write_text(_markdown(path, rows))
        if args.format == "gradescope":
            folder = pages or out.parent
            gradescope.write_results(folder / f"{stem}.results.json", rows)
    if args.gradescope_results:
        gradescope.write_results(args.gradescope_results, [row for rows in graded for row in rows])
    total = sum(len(rows) for rows in graded)
    print(f"graded {len(paths)} submission(s), {total} row(s): {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
