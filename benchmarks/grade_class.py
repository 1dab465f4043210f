"""How long `python -m dimrig grade` takes for a class: 30 right chapter-1 submissions on
2 jobs, timed over several repeats (median), beside one submission alone in the same run.

    python benchmarks/grade_class.py [--repeats 3] [--students 30] [--jobs 2]
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_grading import RIGHT, notebook_with  # noqa: E402  (the tests' synthetic class)


def grade(folder, jobs):
    paths = sorted(map(str, Path(folder).glob("*.ipynb")))
    command = [sys.executable, "-m", "dimrig", "grade", "--out", f"{folder}/grades.csv"]
    start = time.perf_counter()
    subprocess.run([*command, "--jobs", str(jobs), *paths], check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--students", type=int, default=30)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as one, tempfile.TemporaryDirectory() as many:
        Path(one, "01-alone.ipynb").write_text(notebook_with(RIGHT))
        for n in range(args.students):
            Path(many, f"01-student{n:02d}.ipynb").write_text(notebook_with(RIGHT))
        alone = [grade(one, 1) for _ in range(args.repeats)]
        class_ = [grade(many, args.jobs) for _ in range(args.repeats)]
    print(f"one submission:          median {statistics.median(alone):6.1f} s over {args.repeats}")
    print(
        f"{args.students} submissions, {args.jobs} jobs: median "
        f"{statistics.median(class_):6.1f} s over {args.repeats}"
    )


if __name__ == "__main__":
    main()
