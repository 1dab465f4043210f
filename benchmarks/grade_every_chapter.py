"""A class at scale: `python -m dimrig grade` on STUDENTS students who each hand in every
chapter with every checked exercise answered (the teacher's edition's answers, as the
students' own code), on JOBS jobs: the wall time and the peak memory of the grader with
everything it started, sampled from /proc.

    python benchmarks/grade_every_chapter.py [--students 100] [--jobs 2]
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dimrig.course.edition import BOOK, fill  # noqa: E402
from dimrig.course.submission import REGISTRY  # noqa: E402

PAGE = os.sysconf("SC_PAGE_SIZE")


def tree_memory(root):
    """Bytes resident in process `root` and all its descendants now."""
    children = {}
    resident = {}
    for folder in Path("/proc").glob("[0-9]*"):
        try:
            stat = (folder / "stat").read_text()
            pages = int((folder / "statm").read_text().split()[1])
        except (OSError, ValueError, IndexError):
            continue
        parent = int(stat.rsplit(")", 1)[1].split()[1])
        children.setdefault(parent, []).append(int(folder.name))
        resident[int(folder.name)] = pages * PAGE
    total, stack = 0, [root]
    while stack:
        pid = stack.pop()
        total += resident.get(pid, 0)
        stack += children.get(pid, [])
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=100)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        answered = {}
        for path in sorted(BOOK.glob("[0-9][0-9]-*.ipynb")):
            chapter = int(path.name[:2])
            answered[chapter] = json.dumps(fill(json.loads(path.read_text()), REGISTRY[chapter]))
        for student in range(args.students):
            for chapter, text in answered.items():
                Path(folder, f"{chapter:02d}-student{student:03d}.ipynb").write_text(text)
        notebooks = sorted(map(str, Path(folder).glob("*.ipynb")))
        out = Path(folder, "grades.csv")
        command = [sys.executable, "-m", "dimrig", "grade", "--out", str(out)]
        start = time.perf_counter()
        grader = subprocess.Popen([*command, "--jobs", str(args.jobs), *notebooks])
        peak = 0

        def sample():
            nonlocal peak
            while grader.poll() is None:
                peak = max(peak, tree_memory(grader.pid))
                time.sleep(0.2)

        sampler = threading.Thread(target=sample)
        sampler.start()
        grader.wait()
        wall = time.perf_counter() - start
        sampler.join()
        with open(out, newline="") as file:
            rows = list(csv.DictReader(file))
    full = sum(float(row["points"]) == float(row["max_points"]) for row in rows)
    print(
        f"{args.students} students x {len(answered)} chapters = {len(notebooks)} notebooks, "
        f"{len(rows)} exercises graded ({full} with every point), {args.jobs} jobs: "
        f"wall {wall:.0f} s ({wall / len(notebooks):.2f} s a notebook), "
        f"peak memory {peak / 2**20:.0f} MiB"
    )


if __name__ == "__main__":
    main()
