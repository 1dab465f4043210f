"""The one switch between a chapter's reading mode and its short test mode: the one place
that reads DIMRIG_TEST (and DIMRIG_UNATTENDED, set while `make site` or the teacher's edition
executes the chapters with nobody at the keys). The
library's experiments default to the paper's full lengths; only the chapters shorten them,
through `full_or_short`."""

import os
import tempfile
from pathlib import Path

# the clone's root, which holds figures/ and .cache/: the chapters read the figures' data there
# wherever they run (book/, the site's build folder, a teacher's edition)
PROJECT = Path(__file__).resolve().parents[2]


def test_mode():
    """True when DIMRIG_TEST is set (to anything but "" or "0"): the tests are running."""
    return os.environ.get("DIMRIG_TEST", "") not in ("", "0")


def unattended():
    """True while `make site` or the teacher's edition executes the chapters (DIMRIG_UNATTENDED
    set): nobody watches a live view or a progress bar, or presses a button."""
    return os.environ.get("DIMRIG_UNATTENDED", "") not in ("", "0")


def interactive():
    """True when a person runs the chapter: not in the tests, and not unattended. With
    DIMRIG_TEST=browser the chapter runs short and still shows its panels and bars, for a
    test that drives them in a real browser (tests/test_jupyterlab.py)."""
    driven = os.environ.get("DIMRIG_TEST") == "browser"
    return (driven or not test_mode()) and not unattended()


def progress_bar(label):
    """A `progress` for `dimrig.run` and the experiments: a bar labelled `label` while a
    person reads, None (no bar) in the tests and in unattended builds."""
    if not interactive():
        return None
    from tqdm.auto import tqdm

    bar = None

    def progress(done, total):
        nonlocal bar
        if bar is None:
            bar = tqdm(total=total, desc=label, unit="iteration", leave=False)
        if total != bar.total:  # a run that ended early: its bound was only a bound
            bar.total = total
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return progress


def full_or_short(full, short):
    """`full` when a person is reading, `short` when the tests run the chapter:
    `full_or_short(800, 40)` iterations."""
    return short if test_mode() else full


def as_stated(what, measured, said, within=0.0):
    """Check, in reading mode, that the number a chapter's prose states for `what` (`said`) is
    the one its run measured, to within `within`: a chapter whose results moved stops with an
    AssertionError naming the sentence to rewrite, whenever the book is built (`make site`, the
    teacher's edition) or read. In the tests' short runs it checks nothing: their numbers are
    not the prose's. Returns `measured`.

    >>> as_stated("the best k", 10.0, 10)
    10.0
    """
    if not test_mode() and not abs(measured - said) <= within:
        raise AssertionError(
            f"the chapter says {what} is {said}, and this run measured {measured:.6g}: "
            "the prose is out of date"
        )
    return measured


def replay_path(name):
    """Where a chapter writes its replay page `name`: beside the notebook when a person reads
    it (to open again later), in a fresh scratch folder when the tests run it."""
    return Path(tempfile.mkdtemp()) / name if test_mode() else Path(name)


def needs(engine, cell, namespace):
    """Run the code `cell` in `namespace` when `engine` ("bullet" or "mujoco") is installed;
    otherwise print one line saying that the cell needs it, and run nothing. The cell magic
    `%%needs ENGINE` of `%load_ext dimrig.notebook`, for a chapter whose cells need one engine
    (chapter 12's arm is pybullet's). Returns whether the cell ran.

    >>> needs("mujoco", "ran = True", space := {}), space["ran"]
    (True, True)
    """
    from ..worlds import ENGINES, installed

    if not installed(engine):
        print(
            f"(not run: this cell needs {ENGINES[engine].title}, which is not installed here; "
            f"pip install 'dimrig[{ENGINES[engine].extra}]')"
        )
        return False
    exec(compile(cell, f"<cell needing {engine}>", "exec"), namespace)
    return True


def load_ipython_extension(ipython):
    """`%load_ext dimrig.notebook`: the cell magic `%%needs ENGINE` (`needs`)."""

    def needs_magic(line, cell):
        needs(line.strip(), cell, ipython.user_ns)

    ipython.register_magic_function(needs_magic, "cell", "needs")
