"""How long each chapter takes to run as a reader runs it: every cell, in reading mode (the full
lengths, DIMRIG_TEST unset), nobody at the keys (DIMRIG_UNATTENDED, as `make site` runs them),
on each engine, one chapter at a time.

    python benchmarks/chapter_times.py --cold              # every chapter, both engines
    python benchmarks/chapter_times.py --chapters 1 6 7 --engines mujoco --cold

`--cold` empties this clone's run cache (.cache/runs) before each chapter, so that each starts
as on a fresh clone, before `make figures`: run it in a clone or worktree of its own. Without
it the chapters read what the cache holds (after `make figures`: "warm"). Prints a markdown
table, seconds a chapter. `--write` also keeps the seconds in book/running-times.json (as
"cold" or "warm") and writes each chapter's running-time sentence from that file
(`dimrig.course.running_times`); run it cold in a fresh clone and warm after `make figures`,
then commit the file and the chapters.

    python benchmarks/chapter_times.py --cold --write      # in a fresh clone
    python benchmarks/chapter_times.py --write             # after make figures
"""

import argparse
import os
import platform
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"


def chapter_seconds(path, engine, timeout):
    """Wall seconds to execute the notebook at `path` in its folder, on `engine`."""
    import nbclient
    import nbformat

    notebook = nbformat.read(path, as_version=4)
    environment = {key: value for key, value in os.environ.items() if key not in ("DIMRIG_TEST",)}
    os.environ.pop("DIMRIG_TEST", None)
    os.environ.update(DIMRIG_UNATTENDED="1", DIMRIG_ENGINE=engine)
    start = time.perf_counter()
    try:
        nbclient.NotebookClient(
            notebook, timeout=timeout, kernel_name="python3", resources={"metadata": {"path": BOOK}}
        ).execute()
    finally:
        os.environ.clear()
        os.environ.update(environment)
    return time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--chapters", type=int, nargs="*", default=None)
    parser.add_argument("--engines", nargs="*", default=["bullet", "mujoco"])
    parser.add_argument("--cold", action="store_true", help="empty .cache/runs before each")
    parser.add_argument("--timeout", type=int, default=1800, help="seconds a cell")
    parser.add_argument(
        "--write", action="store_true", help="keep the times in book/running-times.json"
    )
    args = parser.parse_args(argv)
    from dimrig.worlds import ENGINES, installed

    engines = [e for e in args.engines if installed(e)]
    for engine in sorted(set(args.engines) - set(engines)):
        print(f"# {engine}: not installed here, not measured", file=sys.stderr)
    paths = sorted(BOOK.glob("[0-9][0-9]-*.ipynb"))
    if args.chapters:
        paths = [p for p in paths if int(p.name[:2]) in args.chapters]
    print(
        f"# Python {platform.python_version()}, {os.cpu_count()} cores, "
        f"{'cold (an empty run cache before each chapter)' if args.cold else 'with the cache'}"
    )
    print("| chapter | " + " | ".join(f"{ENGINES[e].title} (s)" for e in engines) + " |")
    print("| --- | " + " | ".join("---" for _ in engines) + " |")
    measured = {}
    for path in paths:
        cells = []
        for engine in engines:
            if args.cold:
                shutil.rmtree(ROOT / ".cache" / "runs", ignore_errors=True)
            try:
                seconds = chapter_seconds(path, engine, args.timeout)
            except Exception as error:  # a chapter that fails is reported, not timed
                cells.append(f"failed: {type(error).__name__}")
                continue
            measured.setdefault(path.name, {})[engine] = seconds
            cells.append(f"{seconds:.0f}")
        print(f"| {path.stem} | " + " | ".join(cells) + " |", flush=True)
    if args.write:
        write(measured, "cold" if args.cold else "warm")


def write(measured, kind):
    """Keep `measured` ({chapter file: {engine: seconds}}) in book/running-times.json as
    `kind` ("cold" or "warm"), then write every recorded chapter's running-time sentence."""
    import datetime
    import json

    from dimrig.course import running_times

    record = running_times.recorded()
    chapters = record["chapters"]
    for name, engines in measured.items():
        for engine, seconds in engines.items():
            chapters.setdefault(name, {}).setdefault(engine, {})[kind] = round(seconds, 1)
    record["machine"] = f"a {os.cpu_count()}-core {platform.system()} machine"
    record["measured"] = datetime.date.today().isoformat()
    running_times.TIMES.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")
    for name, entry in sorted(chapters.items()):
        line = running_times.sentence(entry, record["machine"], record["measured"])
        running_times.stamp(BOOK / name, line)
    print(f"wrote {running_times.TIMES.relative_to(ROOT)} and {len(chapters)} chapters' lines")


if __name__ == "__main__":
    main()
