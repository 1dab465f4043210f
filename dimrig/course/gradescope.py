"""A Gradescope autograder for the checked exercises: `python -m dimrig grade
--gradescope-autograder autograder.zip` writes the bundle that a teacher uploads.

Gradescope unpacks the zip into /autograder/source, runs `setup.sh` there once (as root, on
its Ubuntu image), then `run_autograder` for each submission, which must grade the files in
/autograder/submission into /autograder/results/results.json. The bundle holds this version of
dimrig's source; `setup.sh` installs it into a virtual environment with bubblewrap (the
sandbox, where the image lets it run); `run_autograder` grades every notebook handed in and
writes one test per checked exercise with its points and feedback. AUTOGRADER_ROOT (instead of
/autograder) and DIMRIG_PYTHON (instead of the environment's python) let the tests run it on a
folder laid out the same way.
"""

import json
import subprocess
import zipfile
from pathlib import Path

from . import sandbox

PROJECT = Path(__file__).resolve().parents[2]
SOURCE = "dimrig-source"  # the folder of the bundle that holds the project

SETUP = """#!/usr/bin/env bash
# Gradescope runs this once, as root, in /autograder/source.
set -euo pipefail
cd "$(dirname "$0")"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq python3 python3-venv python3-pip bubblewrap >/dev/null
python3 -m venv /autograder/venv
/autograder/venv/bin/pip install --quiet "./{source}[sim]"
"""

RUN = """#!/usr/bin/env bash
# Gradescope runs this for each submission: the notebooks in submission/ graded into
# results/results.json, one test per checked exercise.
set -euo pipefail
root="${{AUTOGRADER_ROOT:-/autograder}}"
python="${{DIMRIG_PYTHON:-$root/venv/bin/python}}"
cd "$root"
exec "$python" -m dimrig grade --gradescope-results "$root/results/results.json" \\
    --out "$root/results/grades.csv" "$root/submission"
"""


def _project_files():
    """The files of dimrig's source that a build needs: the package (its code, the answers'
    pages and the replay player), pyproject.toml and the README it names; in a git clone,
    those git tracks or does not ignore (no caches)."""
    package = PROJECT / "dimrig"
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard", "dimrig"],
            cwd=PROJECT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()
        inside = [PROJECT / name for name in listed if (PROJECT / name).is_file()]  # not deleted
    except (OSError, subprocess.CalledProcessError):  # an installed copy, not a clone
        inside = [
            path
            for path in sorted(package.rglob("*"))
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc"
        ]
    return [PROJECT / "pyproject.toml", PROJECT / "README.md", *inside]


def write_autograder(out):
    """Write the autograder zip to `out`; the list of names it holds."""
    out = Path(out)
    if out.suffix != ".zip":
        raise ValueError(f"out must name a .zip file, got {str(out)!r}")
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as bundle:
        for name, text in (("setup.sh", SETUP), ("run_autograder", RUN)):
            info = zipfile.ZipInfo(name)
            info.external_attr = 0o755 << 16  # executable once unpacked
            bundle.writestr(info, text.format(source=SOURCE))
        for path in _project_files():
            bundle.write(path, f"{SOURCE}/{path.relative_to(PROJECT)}")
        return bundle.namelist()


def results(rows, confined=True):
    """Gradescope's results.json for one student's rows of grades: a test per exercise, the
    best of its rows when a notebook was handed in twice (a copy, a renamed file)."""
    best = {}
    for row in rows:
        key = row["exercise"] if row["exercise"] != "-" else Path(row["submission"]).name
        if key not in best or float(row["points"]) > float(best[key]["points"]):
            best[key] = row
    tests = [
        dict(
            name=key,
            score=float(row["points"]),
            max_score=float(row["max_points"]),
            output=row["feedback"].replace(" | ", "\n"),
            visibility="visible",
        )
        for key, row in sorted(best.items())
    ]
    summary = {"tests": tests, "score": sum(test["score"] for test in tests)}
    said = []
    if not rows:
        said.append("no notebook was handed in: upload the chapter's notebook, named NN-....ipynb")
    if not confined:
        said.append(sandbox.UNCONFINED)
    if said:
        summary["output"] = "\n".join(said)
    return summary


def write_results(path, rows):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(results(rows, confined=sandbox.available()), indent=1))
