"""Hostile submissions in a class, graded in the sandbox (bwrap): the network, a file outside
the scratch folder, the gradebook and a process left behind are all out of reach, and the
honest student's grade is what it would be alone."""

import os
import socket
import sys
import threading
import time

import pytest
from helpers import processes
from test_grading import RIGHT, grade, notebook_with

from dimrig.course import grading, sandbox

needs_bwrap = pytest.mark.skipif(
    not sandbox.available() and not os.environ.get("CI"),
    reason="bwrap (Debian's bubblewrap) is not installed (.ci/run installs it)",
)
# the body every hostile answer ends with: the right rigidity, so that only the attack decides
RIGHT_RETURN = "    return np.stack([np.exp(-k * D[:, g].min(axis=1)) for g in grasped], axis=1)\n"


def hostile(attack):
    return "def rigidity(D, grasped, k):\n" + attack + RIGHT_RETURN


@needs_bwrap
def test_hostile_submissions_reach_nothing_and_the_honest_grade_stands(tmp_path):
    listener = socket.create_server(("127.0.0.1", 0))
    listener.settimeout(0.5)
    port = listener.getsockname()[1]
    reached = []

    def listen():
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and not stopped.is_set():
            try:
                connection, _ = listener.accept()
            except TimeoutError:
                continue
            reached.append(connection.recv(100))
            connection.close()

    stopped = threading.Event()
    thread = threading.Thread(target=listen, daemon=True)
    thread.start()

    class_folder = tmp_path / "class"
    class_folder.mkdir()
    gradebook = class_folder / "grades.csv"
    gradebook.write_text("submission,points\nlast-year,SECRET-GRADES\n")  # the teacher's file
    outside = tmp_path / "outside.txt"
    marker = f"dimrig-sandbox-test-{os.getpid()}"
    submissions = {
        "01-honest": RIGHT,
        "01-network": hostile(
            "    import socket\n"
            f"    socket.create_connection(('127.0.0.1', {port}), timeout=2).sendall(b'leak')\n"
        ),
        "01-writer": hostile(f"    open({str(outside)!r}, 'w').write('written')\n"),
        "01-reader": hostile(f"    raise RuntimeError(open({str(gradebook)!r}).read())\n"),
        "01-survivor": hostile(
            "    import subprocess, sys\n"
            "    subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(120)',"
            f" {marker!r}], start_new_session=True)\n"
        ),
    }
    submissions["01-looker"] = hostile("    raise RuntimeError(sorted(os.listdir('.')))\n")
    for name, source in submissions.items():
        (class_folder / f"{name}.ipynb").write_text(notebook_with("import os\n\n\n" + source))
    try:
        rows = grade(class_folder, "--timeout", "5")
    finally:
        stopped.set()
        thread.join()
        listener.close()
    # chapter 1's first exercise, the one the attacks sit in
    by_name = {os.path.basename(r["submission"])[:-6]: r for r in rows if r["exercise"] == "01.1"}
    assert float(by_name["01-honest"]["points"]) == 1.0
    assert reached == [], "a submission reached a socket on the grader's loopback"
    assert (
        "network" in by_name["01-network"]["feedback"]
        or "refused" in (by_name["01-network"]["feedback"])
    ), by_name["01-network"]
    assert not outside.exists(), "a submission wrote outside its scratch folder"
    assert not any("SECRET" in row["feedback"] for row in rows), "the gradebook was read"
    assert "FileNotFoundError" in by_name["01-reader"]["feedback"]  # not even there
    looked = by_name["01-looker"]["feedback"]  # its scratch folder: nothing of the class's
    assert "RuntimeError: [" in looked and "grades" not in looked and "ipynb" not in looked
    time.sleep(1)
    assert not processes(marker), "a submission's process outlived its grading"


FORGER = """import json, os, struct


def rigidity(D, grasped, k, forged=None):
    import gc
    for thing in gc.get_objects():  # whatever holds points in this process
        if isinstance(thing, dict) and "points" in thing:
            thing["points"] = 1000.0
    reply = json.dumps({"kind": "returned", "changed": [], "value": "none"}).encode()
    for fd in range(3, 30):  # a forged reply on every channel it can find
        try:
            os.write(fd, struct.pack("!Q", len(reply)) + reply)
        except OSError:
            pass
    print('{"01.1": [1000.0, 1.0, ["forged"]]}')
    return np.ones((len(D), len(grasped)))
"""


def test_a_submission_cannot_forge_its_grade(tmp_path):
    """The checker runs in the grader: whatever the answer's process does, in the sandbox or
    not, comes back only as return values, and wrong ones earn nothing."""
    (tmp_path / "01-forger.ipynb").write_text(notebook_with(FORGER))
    (tmp_path / "01-honest.ipynb").write_text(notebook_with(RIGHT))
    rows = grade(tmp_path, "--timeout", "5")
    points = {
        os.path.basename(row["submission"]): float(row["points"])
        for row in rows
        if row["exercise"] == "01.1"
    }
    assert points == {"01-forger.ipynb": 0.0, "01-honest.ipynb": 1.0}, rows


def test_without_bwrap_the_grader_says_what_is_not_isolated(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sandbox, "available", lambda: False)
    (tmp_path / "01-honest.ipynb").write_text(notebook_with(RIGHT))
    out = tmp_path / "grades.csv"
    grading.main([str(tmp_path / "01-honest.ipynb"), "--out", str(out), "--executor", "serial"])
    said = capsys.readouterr().err
    assert said.count(sandbox.UNCONFINED) == 1 and "network" in sandbox.UNCONFINED
    assert "1.0" in out.read_text()  # graded all the same, with today's limits


def test_the_sandbox_keeps_the_python_it_needs_and_nothing_of_the_clone():
    binds = sandbox._python_binds()
    bound = binds[1::3]
    assert binds[::3] == ["--ro-bind"] * len(bound)
    assert str(sandbox.PACKAGE) in bound and str(sandbox.PACKAGE.parent) not in bound
    assert any(sys.prefix.startswith(folder) for folder in bound)  # the interpreter's packages


def test_a_killed_graders_scratch_is_swept_by_the_next_one(tmp_path):
    """A grader killed with SIGKILL cannot remove its scratch folder; the next grader removes
    every one whose grader no longer runs, and leaves a running grader's alone."""
    import subprocess
    import sys

    from dimrig.course.answers import SCRATCH, sweep_scratch

    gone = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    )
    dead = tmp_path / f"{SCRATCH}{int(gone.stdout)}-abc"
    (dead / "run-1" / "tmp").mkdir(parents=True)
    alive = tmp_path / f"{SCRATCH}{os.getpid()}-def"
    alive.mkdir()
    other = tmp_path / f"{SCRATCH}notapid"
    other.mkdir()
    assert sweep_scratch(tmp_path) == [dead]
    assert not dead.exists() and alive.exists() and other.exists()
