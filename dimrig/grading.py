"""`python -m dimrig grade NOTEBOOK...`: grade a class's notebooks with the chapters' checkers.

What of each submission counts (its chapter, and the code that defines its answers) is
decided in `dimrig.submission`. Each submission runs in a worker process of its own: cwd a
scratch copy of its folder (other notebooks and files over 10 MB left out) inside a fresh
temporary directory, HOME and TMPDIR in there, CPU-time and address-space limits, a wall
limit that scales with `--timeout`, and inside the sandbox of `dimrig.sandbox` (bwrap: no
network, nothing of the file system writable but the scratch folder and a private /tmp, none of
the teacher's files visible, its own process ids) where bwrap is available. A worker that
crashes or overruns gives 0 points to that submission only. Without bwrap the grader says, in
one line, what is not isolated: the limits then stop accidents, not a determined cheat.
"""

import argparse
import ast
import csv
import json
import os
import resource
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

from . import gradescope, sandbox
from .exercises.feedback import points_text
from .figures import sweeps
from .lifetime import child_environment
from .submission import REGISTRY, NotGradable, chapter_of, extract

COLUMNS = ["submission", "exercise", "points", "max_points", "feedback"]
MEMORY_LIMIT = 4 * 2**30  # bytes of address space a worker may map
BIG_FILE = 10 * 2**20  # files of the submission's folder larger than this are not copied
ROOT = str(Path(__file__).resolve().parent.parent)  # the folder that holds `dimrig`


def _limits(cpu_seconds):
    def apply():
        resource.setrlimit(resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 5))
        try:
            resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
        except (ValueError, OSError):
            pass  # a system that cannot lower it

    return apply


def _scratch_copy(folder, submission, into):
    """A copy of the submission's folder: the submission, its data files (no other notebook,
    nothing larger than BIG_FILE), its subfolders left out."""
    work = Path(into) / "work"
    work.mkdir()
    for item in Path(folder).iterdir():
        if item.is_file() and not item.is_symlink():
            if item.suffix == ".ipynb" and item.name != submission.name:
                continue
            if item.stat().st_size <= BIG_FILE:
                shutil.copy(item, work / item.name)
    return work


def _wall_limit(timeout, exercises):
    return 60.0 + 15.0 * timeout * len(exercises)


def _run_worker(path, code, entries, timeout):
    """The worker's results: {exercise id: (points, max_points, messages)}, or a reason."""
    with tempfile.TemporaryDirectory(prefix="dimrig-grade-") as scratch:
        work = _scratch_copy(path.parent, path, scratch)
        (Path(scratch) / "tmp").mkdir()
        spec = {"code": code, "entries": entries, "timeout": timeout}
        spec_file = Path(scratch) / "spec.json"
        spec_file.write_text(json.dumps(spec))
        token = secrets.token_hex(16)
        env = {
            "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
            "HOME": scratch,
            "TMPDIR": str(Path(scratch) / "tmp"),
            "MPLBACKEND": "Agg",
            "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
        }
        if not sandbox.available():  # in the sandbox, bwrap ends it with the grader
            env = child_environment(env)  # the worker's PID to watch (lifetime.die_with_parent)
        wall = _wall_limit(timeout, entries)
        boot = (
            "import os, sys; sys.path[:] = [p for p in sys.path if p not in ('', os.getcwd())];"
            f" sys.path.insert(0, {ROOT!r}); from dimrig.grading import worker;"
            " sys.exit(worker(sys.argv[1]))"
        )
        python = [sys.executable, "-I", "-c", boot, str(spec_file)]
        process = subprocess.Popen(
            sandbox.command(python, scratch, work),
            cwd=work,
            env=env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            preexec_fn=_limits(int(wall) + 1),
            start_new_session=True,
        )
        try:
            out, err = process.communicate((token + "\n").encode(), timeout=wall)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.communicate()
            return f"the grading took longer than {wall:g} s and was stopped"
        finally:
            try:
                os.killpg(process.pid, signal.SIGKILL)  # the checker's children, if any
            except (ProcessLookupError, PermissionError):
                pass
        for line in reversed(out.decode(errors="replace").splitlines()):
            if line.startswith(token + " "):
                return json.loads(line[len(token) + 1 :])
        last = err.decode(errors="replace").strip().splitlines()
        reason = last[-1] if last else f"exit code {process.returncode}"
        return f"the grading process ended without results ({reason[:200]})"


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
    results = _run_worker(path, code, entries, timeout)
    rows = []
    for exercise, name, _, points in entries:
        if isinstance(results, str):
            rows.append(_row(path, exercise, 0.0, points, [results]))
            continue
        got, max_points, messages = results[exercise]
        if name not in defined and broken:
            messages = [*messages, f"{broken} code cell(s) could not be parsed"]
        rows.append(_row(path, exercise, got, max_points, messages))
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


def worker(spec_file):
    """In the worker process: run the kept code, check each function, print the results."""
    from dimrig.lifetime import PARENT, die_with_parent

    die_with_parent(os.environ.get(PARENT))  # in a session of its own: it would outlive a grader
    token = sys.stdin.readline().strip()
    private = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)  # whatever the submission prints goes to stderr
    sys.stdout = sys.stderr
    spec = json.loads(Path(spec_file).read_text())
    from dimrig import exercises
    from dimrig.exercises import feedback

    feedback.set_timeout(spec["timeout"])
    namespace = {"__name__": "__submission__"}
    notes = []
    for node in ast.parse(spec["code"]).body:
        try:
            exec(compile(ast.Module([node], []), "<submission>", "exec"), namespace)
        except BaseException as error:  # the submission's code: a failed import is a note
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                notes.append(f"`{ast.unparse(node)[:60]}` failed: {type(error).__name__}: {error}")
    results = {}
    for exercise, name, checker, points in spec["entries"]:
        function = namespace.get(name)
        if not callable(function):
            results[exercise] = (0.0, points, [f"no function named {name}", *notes])
            continue
        try:
            verdict = getattr(exercises, checker)(function)
            messages = [*verdict.messages, *notes] if not verdict.passed else verdict.messages
            results[exercise] = (float(verdict.points), float(verdict.max_points), messages)
        except Exception as error:
            results[exercise] = (0.0, points, [f"the checker failed: {error}"])
    private.write(token + " " + json.dumps(results) + "\n")
    private.flush()
    return 0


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
        executor = sweeps.make_executor(args.executor, args.jobs)
    except sweeps.ExecutorError as error:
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
